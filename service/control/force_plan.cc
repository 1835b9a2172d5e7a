#include "service/control/force_plan.h"

#include <algorithm>
#include <cmath>

namespace quadmpc::control {

std::string_view ToString(PlanStatus status) {
  switch (status) {
    case PlanStatus::kNone:
      return "none";
    case PlanStatus::kSolved:
      return "solved";
    case PlanStatus::kSolvedInaccurate:
      return "solved_inaccurate";
    case PlanStatus::kFailed:
      return "failed";
    case PlanStatus::kInvalidInput:
      return "invalid_input";
    case PlanStatus::kNonFiniteInput:
      return "non_finite_input";
    case PlanStatus::kNonFiniteOutput:
      return "non_finite_output";
  }
  return "unknown";
}

int PlanResult::RowAt(double t) const {
  if (steps <= 0) return -1;
  const double k = std::floor((t - start_time) / dt + 1e-9);
  if (!(k >= 0.0)) return 0;
  return static_cast<int>(std::min<double>(k, steps - 1));
}

void SolvePlan(ForceSolver& solver, const PlanRequest& request, PlanResult* result) {
  const mpc::MpcProblem& p = request.problem;
  result->seq = request.seq;
  result->start_time = request.time;
  result->dt = p.dt;
  const int n = std::min<int>(p.horizon_steps, static_cast<int>(result->forces.rows()));
  result->steps = 0;
  result->info = solver.Solve(p, &result->forces);
  if (IsUsable(result->info.status) && !result->forces.topRows(n).allFinite()) {
    result->info.status = PlanStatus::kNonFiniteOutput;
  }
  if (IsUsable(result->info.status)) result->steps = n;
}

}  // namespace quadmpc::control
