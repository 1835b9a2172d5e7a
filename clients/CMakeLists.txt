# Clients of the DDS contract: teleop, mission runner, recorder, the C client on Cyclone DDS.
if(QUADMPC_WITH_DDS)
  add_subdirectory(common)
  add_subdirectory(teleop)
  add_subdirectory(mission)
  add_subdirectory(c)
endif()
