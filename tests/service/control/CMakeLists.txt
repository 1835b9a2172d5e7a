# One gtest binary for the control module.
quadmpc_add_test(control_test
  SOURCES command_authority_test.cc command_test.cc locomotion_controller_test.cc
          mpc_force_solver_test.cc settings_test.cc srb_closed_loop_test.cc state_gate_test.cc
          touchdown_detection_test.cc mode_machine_test.cc
  LIBS quadmpc_control quadmpc_test_support TIMEOUT 300)
target_compile_definitions(control_test PRIVATE QUADMPC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
