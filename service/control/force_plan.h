// Stance-force plans: what an MPC solve produces and the leg loop applies.
//
// ForceSolver is the seam between the controller and an MPC implementation (the
// ConvexMpc adapter, or BalanceForceSolver as a stand-in and fallback). A PlanResult
// holds the forces of every horizon step, so a plan can be applied *shifted*: at time t
// the leg loop uses row floor((t − start_time)/dt) (clamped to the last row).
#pragma once

#include <cstdint>
#include <string_view>

#include "service/mpc/mpc_problem.h"
#include "service/qp/qp_types.h"

namespace quadmpc::control {

/// Outcome of a force solve.
enum class PlanStatus : std::uint8_t {
  kNone,              ///< No solve has happened yet.
  kSolved,            ///< Optimal (to tolerance); forces usable.
  kSolvedInaccurate,  ///< Stopped early but usable.
  kFailed,            ///< Solver failed (iteration cap, infeasible ...); forces not usable.
  kInvalidInput,      ///< The problem was malformed (sizes, bounds).
  kNonFiniteInput,    ///< The problem held NaN/Inf.
  kNonFiniteOutput,   ///< The solver returned NaN/Inf forces.
};
std::string_view ToString(PlanStatus status);
inline bool IsUsable(PlanStatus s) {
  return s == PlanStatus::kSolved || s == PlanStatus::kSolvedInaccurate;
}

struct ForceSolveInfo {
  PlanStatus status = PlanStatus::kNone;
  /// The QP solver's own outcome (qp_ran: a QP was solved; false for a problem refused
  /// before the solver and for solvers that are not QPs). A failed status with a solved
  /// qp_status means the solution broke the constraints and was not used.
  bool qp_ran = false;
  qp::SolveStatus qp_status = qp::SolveStatus::kInvalidInput;
  int iterations = 0;
  double solve_time_s = 0.0;  ///< Wall time of the solve (steady clock).
};

/// One MPC solve's result.
struct PlanResult {
  std::uint64_t seq = 0;         ///< Of the request it answers (0 = none).
  double start_time = 0.0;       ///< Time of the state it was solved from, s.
  double dt = 0.03;              ///< Step length, s.
  int steps = 0;                 ///< Valid rows of `forces`.
  mpc::TrajectoryMatrix forces;  ///< N×12 ground-reaction forces on the robot, world, N.
  ForceSolveInfo info;

  /// Sizes `forces` (allocates). Call at setup.
  void Resize(int max_steps) { forces.setZero(max_steps, mpc::kNumInputs); }
  /// The row in force at time t (shifted plan), or -1 with no rows.
  int RowAt(double t) const;
};

/// An MPC problem posted for solving.
struct PlanRequest {
  std::uint64_t seq = 0;
  double time = 0.0;  ///< State time, s.
  mpc::MpcProblem problem;
};

/// Solves an MpcProblem into forces. Implementations allocate only at construction or
/// on their first solve of a given horizon; Solve() is not thread-safe (one per thread).
class ForceSolver {
 public:
  virtual ~ForceSolver() = default;
  /// Writes the N×12 forces (problem.horizon_steps rows; rows the solver does not
  /// compute repeat its last one, masked by the contact table) into *forces, which has
  /// at least horizon_steps rows.
  [[nodiscard]] virtual ForceSolveInfo Solve(const mpc::MpcProblem& problem,
                                             mpc::TrajectoryMatrix* forces) = 0;
  virtual std::string_view name() const = 0;
};

/// Solves `request` with `solver` into *result (seq, start time, forces, info; checks
/// the forces are finite). No allocation when result was Resize()d to the horizon.
void SolvePlan(ForceSolver& solver, const PlanRequest& request, PlanResult* result);

}  // namespace quadmpc::control
