# Clients of the DDS contract: teleop, mission runner, recorder, the C client on Cyclone DDS.
if(QUADMPC_WITH_DDS)
  quadmpc_add_subdirectory_if_present(common)
  quadmpc_add_subdirectory_if_present(teleop)
  quadmpc_add_subdirectory_if_present(mission)
  quadmpc_add_subdirectory_if_present(c)
endif()
