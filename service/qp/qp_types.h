// Types shared by every QP solver in quadmpc: the status enum, common settings and the
// result. Each solver (dense dual active-set, ADMM, Riccati interior point) has its own
// problem type and settings struct that embeds `CommonSettings`.
//
// Sign convention for multipliers (as OSQP): for a row lo <= a'x <= hi, y > 0 when the
// upper bound is active, y < 0 when the lower bound is active, so that at the optimum
//   H x + g + A' y (+ bound multipliers) = 0.
#pragma once

#include <cstdint>
#include <string_view>

#include <Eigen/Core>

namespace quadmpc::qp {

/// Outcome of a solve. Only kSolved and kSolvedInaccurate carry a usable x.
enum class SolveStatus : std::uint8_t {
  kSolved,             ///< KKT residuals below tolerance.
  kSolvedInaccurate,   ///< Stopped at the iteration cap with residuals below 10x tolerance.
  kMaxIterations,      ///< Iteration cap reached; x is the last iterate, not trustworthy.
  kPrimalInfeasible,   ///< A certificate of primal infeasibility was found.
  kDualInfeasible,     ///< A certificate of dual infeasibility (unbounded problem) was found.
  kNonFiniteInput,     ///< The problem data held NaN or Inf where not allowed; nothing solved.
  kNonFiniteSolution,  ///< The iterates became non-finite (numerical breakdown); x is zeroed.
  kInvalidInput,       ///< Sizes or bounds inconsistent (lo > hi, wrong dimensions, not set up).
  kUnsupported,        ///< This solver cannot take this problem (e.g. no stage structure).
};

/// Lower-case snake name ("solved", "max_iterations", ...), as in quadmpc-qp --json.
constexpr std::string_view ToString(SolveStatus s) {
  switch (s) {
    case SolveStatus::kSolved:
      return "solved";
    case SolveStatus::kSolvedInaccurate:
      return "solved_inaccurate";
    case SolveStatus::kMaxIterations:
      return "max_iterations";
    case SolveStatus::kPrimalInfeasible:
      return "primal_infeasible";
    case SolveStatus::kDualInfeasible:
      return "dual_infeasible";
    case SolveStatus::kNonFiniteInput:
      return "non_finite_input";
    case SolveStatus::kNonFiniteSolution:
      return "non_finite_solution";
    case SolveStatus::kInvalidInput:
      return "invalid_input";
    case SolveStatus::kUnsupported:
      return "unsupported";
  }
  return "unknown";
}

/// True when x may be applied.
constexpr bool IsSolved(SolveStatus s) {
  return s == SolveStatus::kSolved || s == SolveStatus::kSolvedInaccurate;
}

/// Bounds with magnitude >= kInfinity are treated as absent (±∞), as in OSQP's files.
inline constexpr double kInfinity = 1e20;

/// Settings every solver understands. Solvers embed this and add their own fields.
struct CommonSettings {
  double eps_abs = 1e-6;      ///< Absolute KKT tolerance, > 0.
  double eps_rel = 1e-6;      ///< Relative KKT tolerance, >= 0.
  int max_iterations = 1000;  ///< Iteration cap, >= 1.
  bool warm_start = true;     ///< Start from the previous solution / active set.
};

/// What a solve returns besides x and y. Vectors are sized at Setup() and live in the
/// solver's workspace; a result struct references them, it never allocates.
struct SolveInfo {
  SolveStatus status = SolveStatus::kInvalidInput;
  int iterations = 0;
  double objective = 0.0;        ///< ½x'Hx + g'x at the returned x.
  double primal_residual = 0.0;  ///< max-norm violation of the constraints.
  double dual_residual = 0.0;    ///< max-norm of the stationarity residual.
  double solve_time_s = 0.0;     ///< Wall time of Solve() (steady clock).
};

/// True if every entry of `m` is finite: x·0 is 0 for a finite x and NaN for ±Inf or NaN,
/// and the sum vectorises (DenseBase::allFinite() does not: about 1 ns an entry, which
/// dominated the input checks of small solves).
template <typename Derived>
bool AllFinite(const Eigen::DenseBase<Derived>& m) {
  return (m.derived().array() * 0.0).sum() == 0.0;
}

}  // namespace quadmpc::qp
