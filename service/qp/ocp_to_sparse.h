// Converts an OCP-structured QP (ocp_qp.h) into the OSQP-form SparseQp (sparse_qp.h), so
// the generic sparse solvers (ADMM, the dense solver via its converter, files for other
// solvers) can take what the MPC builds, and maps a SparseQp solution back.
//
// Variables, stage by stage: v = [x_0; u_0; x_1; u_1; ...; x_N; u_N] (x_0 included even
// when fixed, then pinned by equality rows, so the objective equals OcpObjective).
// Rows, in this order:
//   1. x_0 = x0 (nx_0 equality rows) if fix_initial_state;
//   2. for each stage k = 0..N: the ng_k rows lg <= C x + D u <= ug, then one row per
//      state with a finite bound (skipped on stage 0 when x_0 is fixed), then one row per
//      input with a finite bound, then (k < N) the nx_{k+1} dynamics rows
//      A x_k + B u_k − x_{k+1} = −b_k.
// Multipliers map one to one (same OSQP sign convention as OcpSolution).
//
// By default every entry of the dense stage blocks is kept as a structural non-zero, so
// the pattern depends only on the sizes and on which bounds are finite, and
// AdmmSolver::Update() can take the next tick's problem; drop_zeros removes exact zeros
// (smaller KKT, pattern then depends on the values). Allocates.
#pragma once

#include <vector>

#include <Eigen/Core>

#include "service/qp/ocp_qp.h"
#include "service/qp/sparse_qp.h"

namespace quadmpc::qp {

/// Where each OCP quantity lives in the SparseQp.
struct OcpSparseLayout {
  std::vector<int> x_offset;             ///< N+1: first variable of x_k.
  std::vector<int> u_offset;             ///< N+1: first variable of u_k.
  int x0_row = -1;                       ///< First x_0 = x0 row, -1 if x_0 is free.
  std::vector<int> g_row;                ///< N+1: first C x + D u row of stage k.
  std::vector<std::vector<int>> bx_row;  ///< [k][i]: row of the bound on x_k[i], or -1.
  std::vector<std::vector<int>> bu_row;  ///< [k][i]: row of the bound on u_k[i], or -1.
  std::vector<int> dynamics_row;         ///< N: first dynamics row of step k.
  int num_variables = 0;
  int num_constraints = 0;
};

struct OcpToSparseOptions {
  bool drop_zeros = false;  ///< Drop exact zeros of the stage blocks from the pattern.
};

/// Builds the SparseQp of `ocp` (which must pass CheckOcpQp; throws std::invalid_argument
/// otherwise) and, if `layout` is given, the index map.
SparseQp OcpToSparse(const OcpQp& ocp, OcpSparseLayout* layout = nullptr,
                     const OcpToSparseOptions& options = {});

/// Fills `solution` (resized to `ocp` if needed) from a SparseQp primal x and multipliers
/// y (OSQP sign) laid out by `layout`. Bound multipliers of absent bounds are zero; for a
/// fixed x_0, y_bx[0] takes the multipliers of the x_0 = x0 rows.
void SparseToOcpSolution(const OcpQp& ocp, const OcpSparseLayout& layout,
                         const Eigen::Ref<const Eigen::VectorXd>& x,
                         const Eigen::Ref<const Eigen::VectorXd>& y, OcpSolution* solution);

}  // namespace quadmpc::qp
