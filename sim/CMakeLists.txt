# The Simbody A1 plant (no DDS) and the simulator participant quadmpc-sim (DDS).
add_subdirectory(plant)
if(QUADMPC_WITH_DDS)
  quadmpc_add_subdirectory_if_present(node)
endif()
