// QpBackend: one QP formulation paired with one QP solver — what ConvexMpc solves an
// MpcProblem with. Each implementation owns its formulation, its solver and its
// warm-start rule; ConvexMpc keeps the validation, the choice of backend
// (qp_backend_registry.h) and the checks every solution must pass.
//
// Adding a solver: one file pair with a final QpBackend, one entry in
// qp_backend_registry.cc.
//
// Allocation: Setup() allocates; Solve() does not once each problem size has been met,
// except where an implementation's header says otherwise. Not thread-safe.
#pragma once

#include <chrono>
#include <string_view>

#include "service/mpc/mpc_problem.h"
#include "service/mpc/mpc_settings.h"
#include "service/qp/qp_types.h"

namespace quadmpc::qp {
struct DenseQp;
struct SparseQp;
struct OcpQp;
}  // namespace quadmpc::qp

namespace quadmpc::mpc {

/// The clock of BackendSolve's times, and seconds between two of its points.
using BackendClock = std::chrono::steady_clock;
inline double SecondsBetween(BackendClock::time_point a, BackendClock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

/// What one backend solve reports besides the plan.
struct BackendSolve {
  qp::SolveStatus status = qp::SolveStatus::kInvalidInput;  ///< The solver's own outcome.
  int iterations = 0;
  int num_variables = 0;      ///< QP variables.
  int num_constraints = 0;    ///< QP rows (see MpcInfo).
  double build_time_s = 0.0;  ///< Building the QP (steady clock).
  double solve_time_s = 0.0;  ///< The QP solve (steady clock).
};

class QpBackend {
 public:
  virtual ~QpBackend() = default;

  /// "<formulation>+<solver>", e.g. "condensed+dual_active_set".
  virtual std::string_view name() const = 0;

  /// Sizes formulation and solver for horizons up to settings.horizon_steps and takes the
  /// solver options (tolerances, iteration cap, warm start). Allocates. The settings are
  /// valid (MpcSettings::Validate) and name this backend.
  virtual void Setup(const MpcSettings& settings) = 0;

  /// Builds the QP of a valid problem (horizon ≤ the Setup horizon) and solves it. When
  /// the status is solved, writes the N×12 force plan u_0..u_{N-1} (zeros for swing legs)
  /// and the predicted states x_1..x_N into the N-row matrices; otherwise leaves them.
  [[nodiscard]] virtual BackendSolve Solve(const MpcProblem& problem, TrajectoryMatrix* force_plan,
                                           TrajectoryMatrix* predicted_states) = 0;

  /// The last built QP in OSQP form (l ≤ Ax ≤ u, P upper triangle); objective + constant
  /// = MPC cost. Allocates. Throws std::logic_error before the first build.
  virtual qp::SparseQp BuiltQpInOsqpForm(double* constant) const = 0;

  /// The formulation's own QP of the last build; nullptr for the other kinds or before it.
  virtual const qp::DenseQp* condensed_qp() const { return nullptr; }
  virtual const qp::SparseQp* sparse_qp() const { return nullptr; }
  virtual const qp::OcpQp* ocp_qp() const { return nullptr; }
};

}  // namespace quadmpc::mpc
