# The Simbody A1 plant (unit) and the quadmpc-sim participant over DDS loopback.
find_package(urdfdom REQUIRED)
quadmpc_add_test(sim_plant_test SOURCES a1_plant_test.cc
  LIBS quadmpc_sim_plant urdfdom::urdfdom_model LABELS unit sim TIMEOUT 300)
target_compile_definitions(sim_plant_test PRIVATE QUADMPC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
