// The dense QP (the condensed MPC problem):
//
//   minimise   ½ xᵀH x + gᵀx
//   subject to lbA ≤ A x ≤ ubA      (m general rows; lbA_i == ubA_i is an equality)
//              lb  ≤ x   ≤ ub       (n simple bounds)
//
// Sizes: x ∈ ℝⁿ, H n×n symmetric, stored in full (both triangles filled; solvers may read
// only the lower triangle, the exporter and the KKT check use the full matrix), g ∈ ℝⁿ,
// A m×n (m may be 0), lbA/ubA ∈ ℝᵐ, lb/ub ∈ ℝⁿ. A bound of magnitude ≥ kInfinity (1e20,
// and ±inf) is absent. No units: the MPC decides what x is.
//
// Multipliers follow OSQP's sign convention (see qp_types.h): y ∈ ℝᵐ for the rows of A,
// z ∈ ℝⁿ for the bounds, > 0 at an active upper bound, < 0 at an active lower bound, and
//   H x + g + Aᵀ y + z = 0  at the optimum.
//
// Allocation: Resize() allocates; every free function below is allocation-free.
#pragma once

#include <optional>

#include <Eigen/Core>

#include "service/qp/qp_types.h"

namespace quadmpc::qp {

struct DenseQp {
  Eigen::MatrixXd H;    ///< n×n symmetric Hessian, full storage.
  Eigen::VectorXd g;    ///< n linear cost.
  Eigen::MatrixXd A;    ///< m×n constraint matrix (m may be 0).
  Eigen::VectorXd lbA;  ///< m row lower bounds (≤ -kInfinity: none).
  Eigen::VectorXd ubA;  ///< m row upper bounds (≥ kInfinity: none).
  Eigen::VectorXd lb;   ///< n variable lower bounds (≤ -kInfinity: none).
  Eigen::VectorXd ub;   ///< n variable upper bounds (≥ kInfinity: none).

  DenseQp() = default;
  DenseQp(int num_variables, int num_constraints) { Resize(num_variables, num_constraints); }

  /// Sizes every member (allocates) and resets it: H, g, A zero; all bounds infinite.
  void Resize(int num_variables, int num_constraints) {
    H.setZero(num_variables, num_variables);
    g.setZero(num_variables);
    A.setZero(num_constraints, num_variables);
    lbA.setConstant(num_constraints, -kInfinity);
    ubA.setConstant(num_constraints, kInfinity);
    lb.setConstant(num_variables, -kInfinity);
    ub.setConstant(num_variables, kInfinity);
  }

  int num_variables() const { return static_cast<int>(g.size()); }
  int num_constraints() const { return static_cast<int>(lbA.size()); }
};

/// Checks a problem before solving; allocation-free. Returns nullopt when it is
/// well-formed, else the status a solver answers:
///  - kInvalidInput: inconsistent sizes, or a lower bound above its upper bound, or a
///    lower bound of +∞ / an upper bound of −∞;
///  - kNonFiniteInput: NaN or ±inf in H, g or A, or NaN in a bound.
/// H's symmetry and definiteness are not checked here (the solver's factorisation does).
[[nodiscard]] std::optional<SolveStatus> CheckDenseQp(const DenseQp& qp);

/// ½ xᵀH x + gᵀx. Allocation-free.
[[nodiscard]] double DenseQpObjective(const DenseQp& qp,
                                      const Eigen::Ref<const Eigen::VectorXd>& x);

/// KKT residuals of a candidate primal-dual point, all in the max-norm.
struct KktResiduals {
  double primal = 0.0;           ///< Largest bound or row violation.
  double dual = 0.0;             ///< ‖Hx + g + Aᵀy + z‖∞.
  double complementarity = 0.0;  ///< Largest min(|multiplier|, distance to the bound its
                                 ///< sign selects); a multiplier whose bound is infinite
                                 ///< counts in full (e.g. y > 0 with ubA = +∞).
};

/// Computes the residuals of (x, y, z) for `qp` (sizes n, m, n). Allocation-free.
[[nodiscard]] KktResiduals ComputeKktResiduals(const DenseQp& qp,
                                               const Eigen::Ref<const Eigen::VectorXd>& x,
                                               const Eigen::Ref<const Eigen::VectorXd>& y,
                                               const Eigen::Ref<const Eigen::VectorXd>& z);

}  // namespace quadmpc::qp
