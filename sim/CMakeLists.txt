# The Simbody A1 plant and the sensor model (no DDS) and the simulator participant
# quadmpc-sim (DDS).
add_subdirectory(plant)
add_subdirectory(sensors)
if(QUADMPC_WITH_DDS)
  add_subdirectory(node)
endif()
