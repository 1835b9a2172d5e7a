# One gtest binary for the MPC module.
quadmpc_add_test(mpc_test
  SOURCES convex_mpc_test.cc formulation_test.cc mpc_problem_test.cc test_problems.cc
  LIBS quadmpc_mpc quadmpc_test_support)
