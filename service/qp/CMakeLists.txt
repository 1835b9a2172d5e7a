# QP problem types and solvers (plain C++ + Eigen); the command-line tool lives in tool/.
add_library(quadmpc_qp STATIC
  admm.cc
  dense_cholesky.cc
  dense_qp.cc
  dual_active_set.cc
  ocp_qp.cc
  ocp_to_sparse.cc
  problem_io.cc
  riccati_ipm.cc            # the algorithm (kernels: riccati_kernels.h)
  riccati_ipm_load.cc       # its data loading
  settings_check.cc
  solver_registry.cc
  sparse_ldl.cc
  sparse_qp.cc)
target_include_directories(quadmpc_qp PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(quadmpc_qp PUBLIC Eigen3::Eigen)
add_subdirectory(tool)
