# quadmpc-bridge: the robot bridge (issue 18). core/ is plain C++ (no DDS, no sockets):
# the safety layer and the conversions between robot messages and our plain structs;
# node/ is the DDS participant with its transports on top.
add_library(quadmpc_bridge_core STATIC
  core/safety_settings.cc
  core/safety_layer.cc
  core/a1_conversion.cc
  core/unitree_conversion.cc
  core/robot_clock.cc)
target_include_directories(quadmpc_bridge_core PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(quadmpc_bridge_core PUBLIC quadmpc_robot quadmpc_model)

if(QUADMPC_WITH_DDS)
  find_package(CLI11 REQUIRED)
  add_library(quadmpc_bridge_node STATIC node/messages.cc node/bridge_options.cc node/bridge_node.cc
    node/a1_udp_link.cc node/unitree_dds_link.cc)
  target_link_libraries(quadmpc_bridge_node PUBLIC quadmpc_bridge_core quadmpc_robot_udp quadmpc_robot_dds quadmpc_dds
    PRIVATE CLI11::CLI11)
  add_executable(quadmpc-bridge node/main.cc)
  target_link_libraries(quadmpc-bridge PRIVATE quadmpc_bridge_node)
  target_compile_definitions(quadmpc-bridge PRIVATE QUADMPC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  install(TARGETS quadmpc-bridge RUNTIME DESTINATION bin)
endif()
