# One gtest binary for the QP module; qp_cli_test.cc runs the quadmpc-qp binary
# (service/qp/tool) on tests/data/qp.
find_package(nlohmann_json 3 CONFIG REQUIRED)
quadmpc_add_test(qp_test
  SOURCES admm_test.cc dense_cholesky_test.cc dense_qp_test.cc dual_active_set_test.cc
          ocp_qp_test.cc problem_io_test.cc qp_cli_test.cc riccati_ipm_test.cc
          solver_agreement_test.cc sparse_ldl_test.cc
  LIBS quadmpc_qp quadmpc_test_support)
target_compile_definitions(qp_test PRIVATE QUADMPC_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           QUADMPC_QP_CLI="$<TARGET_FILE:quadmpc-qp>")
add_dependencies(qp_test quadmpc-qp)
target_link_libraries(qp_test PRIVATE nlohmann_json::nlohmann_json)
