// The QP solvers by name, each behind one function taking an OSQP-form SparseQp
// (sparse_qp.h): what the quadmpc-qp tool and the cross-solver tests use.
//
// Adding a solver: append an entry to the table in solver_registry.cc (name, one-line
// description, adapter). An adapter converts the problem to its solver's form, applies
// the options that are set, solves, and returns x, y in OSQP's convention (y > 0 at an
// active upper bound). A solver that cannot take the problem returns kUnsupported.
// ADMM answers kInvalidInput for an indefinite P (FindIndefiniteHessian, problem_io.h).
//
// Allocates (conversion and set-up on every call): tools and tests, not control loops.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "service/qp/qp_types.h"
#include "service/qp/sparse_qp.h"

namespace quadmpc::qp {

/// Options a caller may override; unset fields keep the solver's own defaults.
struct SolveOptions {
  std::optional<double> eps;          ///< Sets both eps_abs and eps_rel, > 0.
  std::optional<int> max_iterations;  ///< >= 1.
  /// Bytes a solver may allocate (default kDefaultMemoryBudgetBytes, problem_io.h): the
  /// dense dual active set answers kUnsupported, with the size in `message`, for a
  /// problem whose dense form would need more.
  std::optional<double> memory_budget_bytes;
};

/// Result of a registered solver, in the OSQP form of the problem.
struct SparseSolveResult {
  SolveInfo info;     ///< info.status is the outcome.
  Eigen::VectorXd x;  ///< n (zeros when nothing was solved).
  Eigen::VectorXd y;  ///< m, multipliers of l <= Ax <= u.
  /// Why the input is invalid (status kInvalidInput), e.g. "P is not positive definite
  /// ...", or why the solver cannot take it (kUnsupported, when it says); empty otherwise.
  std::string message;
};

struct RegisteredSolver {
  std::string name;         ///< Command-line name, e.g. "dual_active_set" (as MpcSettings).
  std::string description;  ///< One line for `quadmpc-qp list-solvers`.
  std::function<SparseSolveResult(const SparseQp&, const SolveOptions&)> solve;
};

/// Every solver, in a fixed order (the first is the default).
const std::vector<RegisteredSolver>& RegisteredSolvers();

/// The solver called `name`, or nullptr.
const RegisteredSolver* FindSolver(std::string_view name);

}  // namespace quadmpc::qp
