# Single-rigid-body MPC: problem, dynamics, reference, the three QP formulations, the
# formulation × solver backends and the ConvexMpc entry point (plain C++ + Eigen, no DDS).
add_library(quadmpc_mpc STATIC
  condensed_dual_active_set.cc   # backend: condensed QP + dual active set
  condensed_formulation.cc
  convex_mpc.cc
  horizon_layout.cc
  mpc_problem.cc
  mpc_settings.cc
  ocp_formulation.cc
  qp_backend_registry.cc         # which solver suits which formulation
  reference_trajectory.cc
  sparse_admm.cc                 # backend: sparse QP (all legs or stance) + ADMM
  sparse_formulation.cc
  srb_dynamics.cc
  stance_riccati_ipm.cc)         # backend: stance OCP + Riccati interior point
target_include_directories(quadmpc_mpc PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(quadmpc_mpc PUBLIC quadmpc_qp Eigen3::Eigen)
