// Sparse QP in OSQP form:
//
//   minimise ½ x'P x + q'x   subject to   l <= A x <= u,
//
// x ∈ R^n, A ∈ R^{m×n}. P is symmetric positive semidefinite and stored as its UPPER
// triangle (entries with row <= col), column-major, compressed (makeCompressed()); A is
// column-major. Bounds with |value| >= kInfinity (1e20) are ±∞; l == u marks an equality
// row; m may be 0 (A is then 0×n and l, u are empty). Multipliers y of the rows of A
// follow OSQP's sign: y > 0 at an active upper bound, y < 0 at an active lower bound, and
// at the optimum P x + q + A'y = 0.
//
// A plain aggregate: no allocation contract of its own. Solvers copy what they need at
// Setup() and accept new values with the same sparsity pattern through their Update*.
#pragma once

#include <string>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "service/qp/dense_qp.h"  // KktResiduals
#include "service/qp/qp_types.h"

namespace quadmpc::qp {

struct SparseQp {
  Eigen::SparseMatrix<double> P;  ///< n×n, upper triangle only, column-major.
  Eigen::VectorXd q;              ///< n.
  Eigen::SparseMatrix<double> A;  ///< m×n, column-major.
  Eigen::VectorXd l;              ///< m, lower bounds (<= -kInfinity: none).
  Eigen::VectorXd u;              ///< m, upper bounds (>= kInfinity: none).

  int num_variables() const { return static_cast<int>(q.size()); }
  int num_constraints() const { return static_cast<int>(l.size()); }
};

/// Empty string if the sizes are consistent (P n×n with no entry below the diagonal,
/// q n, A m×n, l and u m, l <= u elementwise, no NaN in l or u); otherwise one message
/// naming the first inconsistent field, e.g. "A has 3 columns, expected n = 4". Does not
/// check finiteness of P, q, A (see HasNonFiniteData). Allocates (returns a string).
[[nodiscard]] std::string CheckSparseQp(const SparseQp& qp);

/// True if P, q or A hold a NaN or ±Inf, or l or u hold a NaN (infinite bounds are fine).
[[nodiscard]] bool HasNonFiniteData(const SparseQp& qp);

/// ½ x'P x + q'x, with P given as its upper triangle. Does not allocate.
[[nodiscard]] double SparseObjective(const SparseQp& qp,
                                     const Eigen::Ref<const Eigen::VectorXd>& x);

/// KKT residuals of (x, y) for `qp`, in the max-norm (KktResiduals from dense_qp.h):
///   primal = max_i dist(A_i x, [l_i, u_i]),  dual = ‖P x + q + A'y‖_∞,
///   complementarity = max_i min(|y_i|, distance of A_i x to the bound y_i's sign selects),
///   a multiplier whose bound is infinite counting in full.
/// Allocates (temporaries); for tests and tools, not hot loops.
[[nodiscard]] KktResiduals ComputeKktResiduals(const SparseQp& qp,
                                               const Eigen::Ref<const Eigen::VectorXd>& x,
                                               const Eigen::Ref<const Eigen::VectorXd>& y);

}  // namespace quadmpc::qp
