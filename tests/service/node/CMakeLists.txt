# The service's DDS node: answer timing, the command queue, message conversions.
quadmpc_add_test(node_test SOURCES answer_timing_test.cc command_queue_test.cc message_conversion_test.cc
  LIBS quadmpc_node)

# The service as a process over DDS loopback, this test playing the lock-step sim.
quadmpc_add_test(service_loopback_test SOURCES service_loopback_test.cc
  LIBS quadmpc_dds quadmpc_test_support LABELS loopback TIMEOUT 120)
target_compile_definitions(service_loopback_test PRIVATE
  QUADMPC_SERVICE_BINARY="$<TARGET_FILE:quadmpc-service>")
add_dependencies(service_loopback_test quadmpc-service)
