// Formulation 3, the thesis' final one: condensed, swing legs eliminated.
//
// Variables z = [u_0^s; …; u_{N-1}^s], only the stance legs' forces (Σ 3·n_i). The states
// are substituted, x_k = Φ_k x0 + Σ_{i<k} Γ_{k,i} u_i^s + G_k, which gives the dense QP
//   min ½ zᵀH z + gᵀz (+ c)  s.t.  friction pyramid rows,  f_min ≤ f_z ≤ f_max  (bounds)
// with H = 2(Γᵀ Q̄ Γ + W̄), g = 2 Γᵀ Q̄ e, c = eᵀ Q̄ e, e = free response − reference.
// ½zᵀHz + gᵀz + c is exactly the MPC cost J of mpc_problem.h.
//
// How it is computed (never forming Γ, Φ or Q̄): with P_N = Q, P_k = Q + A_kᵀ P_{k+1} A_k,
//   H_ij = 2 B_iᵀ (A_{i+1}ᵀ ⋯ A_jᵀ) P_{j+1} B_j   (i ≤ j; column block j is built once,
//          K = P_{j+1} B_j, then swept backwards K ← A_{i+1}ᵀ K — O(N²) small blocks),
//   g_i  = 2 B_iᵀ λ_{i+1},  λ_N = Q e_N,  λ_k = Q e_k + A_kᵀ λ_{k+1},
// using the structure of A (identity + two 3×3 blocks) and B (rows ω and v only).
// Rows of A: four per stance leg, [±1, 0, −μ]·f ≤ 0 and [0, ±1, −μ]·f ≤ 0, in variable
// order (leg a of the z vector → rows 4a..4a+3), so A is block diagonal.
//
// Allocation: Setup() sizes everything for `max_horizon` steps. Build() does not
// allocate, except the first time a number of variables occurs (one DenseQp per size,
// kept: a trot alternates between a few sizes, and resizing one QP back and forth
// allocated on every change).
// Not thread-safe.
#pragma once

#include <vector>

#include "service/mpc/horizon_layout.h"
#include "service/mpc/mpc_problem.h"
#include "service/mpc/srb_dynamics.h"
#include "service/qp/dense_qp.h"

namespace quadmpc::mpc {

class CondensedFormulation {
 public:
  /// Sizes the workspace for horizons up to max_horizon (allocates). Throws
  /// std::invalid_argument when max_horizon < 1.
  void Setup(int max_horizon);

  /// Builds the QP of a valid problem with horizon_steps ≤ max_horizon into qp().
  void Build(const MpcProblem& problem);

  const qp::DenseQp& qp() const { return *qp_; }
  /// c of the header: MPC cost = QP objective + constant().
  double constant() const { return constant_; }
  int num_variables() const { return num_variables_; }
  int num_constraints() const { return 4 * num_variables_ / 3; }
  /// Rows of step i (four friction-pyramid rows per stance leg; f_z bounds are bounds).
  int constraint_rows_of_step(int i) const { return 4 * layout_[i].count; }
  const std::vector<StepLegs>& layout() const { return layout_; }

  /// Writes the N×12 forces (zeros for swing legs) for the QP solution z and the
  /// predicted states x_1..x_N (N×12, the rollout x = Φx0 + Γu + G). Allocation-free
  /// when u and x have N rows.
  void ExtractSolution(const MpcProblem& problem, const Eigen::Ref<const Eigen::VectorXd>& z,
                       TrajectoryMatrix* u, TrajectoryMatrix* x) const;

 private:
  int max_horizon_ = 0;
  int num_variables_ = 0;
  double constant_ = 0.0;
  std::vector<StepLegs> layout_;
  std::vector<int> offset_;          // first variable of step i
  std::vector<StepDynamics> steps_;  // A_i, B_i
  std::vector<Matrix12d> P_;         // P_k, k = 0..N
  std::vector<Vector12d> lambda_;    // λ_k, k = 0..N
  std::vector<Vector12d> error_;     // e_k, k = 0..N
  std::vector<qp::DenseQp> qps_;     // by number of variables / 3 (stance legs × steps)
  qp::DenseQp* qp_ = nullptr;        // the one Build() filled last
};

}  // namespace quadmpc::mpc
