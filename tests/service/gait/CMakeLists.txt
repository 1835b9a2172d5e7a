# One gtest binary for the gait module.
quadmpc_add_test(gait_test
  SOURCES foothold_planner_test.cc gait_pattern_test.cc gait_scheduler_test.cc
          swing_trajectory_test.cc
  LIBS quadmpc_gait quadmpc_test_support)
