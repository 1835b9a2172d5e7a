# The bridge core (bridge/core): safety layer and A1 message conversion, no DDS, no sockets.
quadmpc_add_test(bridge_test
  SOURCES safety_layer_test.cc a1_conversion_test.cc robot_clock_test.cc
  LIBS quadmpc_bridge_core quadmpc_test_support)
target_compile_definitions(bridge_test PRIVATE QUADMPC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

if(QUADMPC_WITH_DDS)
  add_executable(bridge_command_injector command_injector.cc)
  target_link_libraries(bridge_command_injector PRIVATE quadmpc_dds)
  add_executable(bridge_estop_publisher estop_publisher.cc)
  target_link_libraries(bridge_estop_publisher PRIVATE quadmpc_dds)
  # Reads quadmpc/bridge_status for closed_loop.bridge_faults.
  add_executable(bridge_status_listener bridge_status_listener.cc)
  target_link_libraries(bridge_status_listener PRIVATE quadmpc_dds)
endif()
