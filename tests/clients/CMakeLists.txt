# Clients: unit tests of the mission file/metrics and the teleop logic; loopback tests
# that run the real quadmpc-mission and quadmpc-teleop against test-side DDS peers.
quadmpc_add_test(clients_test
  SOURCES mission_file_test.cc mission_metrics_test.cc teleop_keys_test.cc
  LIBS quadmpc_mission quadmpc_teleop)
target_compile_definitions(clients_test PRIVATE QUADMPC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
