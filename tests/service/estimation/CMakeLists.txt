# The state estimator on synthetic trajectories with known truth.
quadmpc_add_test(estimation_test
  SOURCES state_estimator_test.cc invariant_ekf_test.cc contact_estimator_test.cc
          synthetic_robot.cc
  LIBS quadmpc_estimation quadmpc_test_support)
target_include_directories(estimation_test PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(estimation_test PRIVATE QUADMPC_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
