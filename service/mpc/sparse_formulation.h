// Formulations 1 and 2 in OSQP form (qp::SparseQp): states kept as variables.
//
// Variables z = [u_0, x_1, u_1, x_2, …, u_{N-1}, x_N]. u_i holds the forces of the legs
// with variables: all four legs (formulation 1, "sparse all legs", the thesis' previous
// formulation: N·(12 + 12) variables) or the stance legs only (formulation 2, "sparse
// stance"). Rows, step by step: 12 dynamics equalities x_{i+1} − A_i x_i − B_i u_i = b
// (the x0 terms moved to the right-hand side for i = 0), then five rows per leg with
// variables: f_x − μf_z ≤ 0, f_x + μf_z ≥ 0, f_y − μf_z ≤ 0, f_y + μf_z ≥ 0,
// f_min ≤ f_z ≤ f_max. A swing leg (formulation 1 only) gets f_z ∈ [0, 0] and the first
// and third rows ∈ [0, 0], i.e. f = 0 by three independent equalities.
// Cost: P = 2·diag(W, Q, W, Q, …) (swing legs weighted like stance legs; their forces are
// 0), q = −2 Q x_ref,k on x_k; MPC cost J = ½zᵀPz + qᵀz + constant().
//
// Allocation: Setup() sizes the matrices for the largest problem (all legs, max_horizon).
// Build() writes the compressed arrays in place: no allocation while the number of
// variables and constraints stays the same (always for formulation 1 at a given N; for
// formulation 2 while the per-step stance counts repeat). Not thread-safe.
#pragma once

#include <vector>

#include "service/mpc/horizon_layout.h"
#include "service/mpc/mpc_problem.h"
#include "service/mpc/srb_dynamics.h"
#include "service/qp/sparse_qp.h"

namespace quadmpc::mpc {

class SparseFormulation {
 public:
  /// include_swing_legs: true for formulation 1, false for formulation 2. Allocates.
  /// Throws std::invalid_argument when max_horizon < 1.
  void Setup(int max_horizon, bool include_swing_legs);

  /// Builds the QP of a valid problem with horizon_steps ≤ max_horizon into qp().
  void Build(const MpcProblem& problem);

  const qp::SparseQp& qp() const { return qp_; }
  double constant() const { return constant_; }
  int num_variables() const { return static_cast<int>(qp_.q.size()); }
  int num_constraints() const { return static_cast<int>(qp_.l.size()); }
  bool include_swing_legs() const { return include_swing_legs_; }
  const std::vector<StepLegs>& layout() const { return layout_; }
  /// Index of u_i's first entry and of x_{i+1}'s first entry in z.
  int input_offset(int i) const { return input_offset_[i]; }
  int state_offset(int i) const { return input_offset_[i] + layout_[i].num_inputs(); }

  /// Forces (N×12, zeros for legs without variables) and states x_1..x_N (N×12) from z.
  void ExtractSolution(const MpcProblem& problem, const Eigen::Ref<const Eigen::VectorXd>& z,
                       TrajectoryMatrix* u, TrajectoryMatrix* x) const;

 private:
  bool include_swing_legs_ = true;
  int max_horizon_ = 0;
  double constant_ = 0.0;
  std::vector<StepLegs> layout_;
  std::vector<int> input_offset_;
  std::vector<StepDynamics> steps_;
  qp::SparseQp qp_;
};

}  // namespace quadmpc::mpc
