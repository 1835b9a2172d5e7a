# quadmpc-sim: the plant as a DDS participant.
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)

add_library(quadmpc_sim_node STATIC sim_node.cc sim_config.cc messages.cc dds_robot_port.cc a1_udp_robot_port.cc
  unitree_dds_robot_port.cc)
target_include_directories(quadmpc_sim_node PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(quadmpc_sim_node PUBLIC quadmpc_sim_plant quadmpc_sim_sensors quadmpc_dds quadmpc_robot quadmpc_robot_udp quadmpc_robot_dds
  PRIVATE yaml-cpp CLI11::CLI11)
target_compile_definitions(quadmpc_sim_node PRIVATE QUADMPC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(quadmpc-sim main.cc)
target_link_libraries(quadmpc-sim PRIVATE quadmpc_sim_node)
install(TARGETS quadmpc-sim RUNTIME DESTINATION bin)
