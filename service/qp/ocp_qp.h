// OCP-structured QP (HPIPM form). Stages k = 0..N with state x_k (nx_k) and input u_k
// (nu_k; may differ per stage, may be 0 — e.g. only stance-leg forces are inputs):
//
//   minimise  Σ_{k=0}^{N}  ½ [x_k; u_k]' [Q_k S_k'; S_k R_k] [x_k; u_k] + q_k'x_k + r_k'u_k
//   subject to  x_{k+1} = A_k x_k + B_k u_k + b_k           k = 0..N-1
//               lg_k <= C_k x_k + D_k u_k <= ug_k            (ng_k general rows)
//               lbx_k <= x_k <= ubx_k,  lbu_k <= u_k <= ubu_k (box bounds)
//               x_0 = x0                                     if fix_initial_state.
//
// Bounds with |value| >= kInfinity (1e20) are absent; l == u gives an equality. The last
// stage's A, B, b are unused (sized 0). When x_0 is fixed it is not a variable: terms in
// x_0 alone are constants, S_0 x0 adds to the u_0 gradient, C_0 x0 shifts the stage-0
// rows and stage 0's x bounds are ignored.
//
// Multiplier conventions (solution struct below): with the Lagrangian
//   L = cost + Σ pi_k'(A_k x_k + B_k u_k + b_k − x_{k+1}) + Σ y'(row − bound),
// pi_k multiplies the dynamics (the same as the multiplier of the row
// "A_k x_k + B_k u_k − x_{k+1} ∈ [−b_k, −b_k]" in OSQP form), and the multipliers of
// constraint rows and bounds follow OSQP: y > 0 at an active upper bound, y < 0 at an
// active lower bound.
//
// A plain aggregate of dynamic Eigen objects: Resize() allocates; a solver copies nothing
// at Solve() and reads the values in place, so the MPC may overwrite values (same sizes)
// between solves without allocating.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "service/qp/qp_types.h"

namespace quadmpc::qp {

/// One stage of an OcpQp. Sizes: nx = Q.rows(), nu = R.rows(), ng = C.rows(),
/// nx_next = A.rows() (0 on the last stage).
struct OcpStage {
  Eigen::MatrixXd A;    ///< nx_next×nx dynamics.
  Eigen::MatrixXd B;    ///< nx_next×nu input matrix.
  Eigen::VectorXd b;    ///< nx_next affine term.
  Eigen::MatrixXd Q;    ///< nx×nx state Hessian (symmetric).
  Eigen::MatrixXd S;    ///< nu×nx cross Hessian.
  Eigen::MatrixXd R;    ///< nu×nu input Hessian (symmetric).
  Eigen::VectorXd q;    ///< nx state gradient.
  Eigen::VectorXd r;    ///< nu input gradient.
  Eigen::MatrixXd C;    ///< ng×nx constraint matrix on x.
  Eigen::MatrixXd D;    ///< ng×nu constraint matrix on u.
  Eigen::VectorXd lg;   ///< ng lower bounds of C x + D u.
  Eigen::VectorXd ug;   ///< ng upper bounds of C x + D u.
  Eigen::VectorXd lbx;  ///< nx lower bounds on x (-kInfinity: none).
  Eigen::VectorXd ubx;  ///< nx upper bounds on x (kInfinity: none).
  Eigen::VectorXd lbu;  ///< nu lower bounds on u.
  Eigen::VectorXd ubu;  ///< nu upper bounds on u.

  int num_states() const { return static_cast<int>(Q.rows()); }
  int num_inputs() const { return static_cast<int>(R.rows()); }
  int num_constraints() const { return static_cast<int>(C.rows()); }
  int num_next_states() const { return static_cast<int>(A.rows()); }
};

struct OcpQp {
  std::vector<OcpStage> stages;   ///< N+1 stages, k = 0..N.
  bool fix_initial_state = true;  ///< If true, x_0 = x0 (an equality); else x_0 is free.
  Eigen::VectorXd x0;             ///< nx_0 initial state (used if fix_initial_state).

  /// N (number of dynamics steps); stages.size() - 1.
  int horizon() const { return static_cast<int>(stages.size()) - 1; }

  /// Sizes every stage: nx[k], nu[k], ng[k] for k = 0..N (vectors of length N+1), all
  /// matrices zero, bounds ±kInfinity, x0 zero. The last stage gets no dynamics.
  /// Throws std::invalid_argument on inconsistent lengths or negative sizes.
  void Resize(const std::vector<int>& nx, const std::vector<int>& nu, const std::vector<int>& ng);
};

/// Empty string if every matrix has the size its stage implies (and A_k.rows() equals
/// nx_{k+1}, the last stage has no dynamics, x0 has nx_0 entries when fixed, lower
/// bounds <= upper bounds); otherwise one message naming the first bad field, e.g.
/// "stages[3].B is 12x5, expected 12x6". Allocates.
[[nodiscard]] std::string CheckOcpQp(const OcpQp& qp);

/// True if any matrix/vector holds NaN/Inf (bounds may be ±Inf but not NaN).
[[nodiscard]] bool HasNonFiniteData(const OcpQp& qp);

/// Primal–dual solution of an OcpQp, sized by Resize(qp) (allocates) and then written in
/// place by solvers.
struct OcpSolution {
  std::vector<Eigen::VectorXd> x;     ///< N+1 states.
  std::vector<Eigen::VectorXd> u;     ///< N+1 inputs (nu_k entries each).
  std::vector<Eigen::VectorXd> pi;    ///< N dynamics multipliers (nx_{k+1} each).
  std::vector<Eigen::VectorXd> y_g;   ///< N+1 multipliers of C x + D u rows (ng_k).
  std::vector<Eigen::VectorXd> y_bx;  ///< N+1 multipliers of x bounds (nx_k); for a
                                      ///< fixed x_0, y_bx[0] is the x_0 = x0 multiplier.
  std::vector<Eigen::VectorXd> y_bu;  ///< N+1 multipliers of u bounds (nu_k).

  void Resize(const OcpQp& qp);
};

/// Objective of (x, u) for `qp` (the full sum, including the x_0 terms). For tests and
/// tools (evaluates products into temporaries).
[[nodiscard]] double OcpObjective(const OcpQp& qp, const OcpSolution& sol);

}  // namespace quadmpc::qp
