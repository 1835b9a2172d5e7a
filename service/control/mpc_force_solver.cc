#include "service/control/mpc_force_solver.h"

#include <algorithm>
#include <stdexcept>

#include "service/mpc/convex_mpc.h"

namespace quadmpc::control {

namespace {

class ConvexMpcForceSolver final : public ForceSolver {
 public:
  explicit ConvexMpcForceSolver(const MpcSettings& s) {
    mpc_.Setup(s);  // its mpc::MpcSettings part; throws std::invalid_argument with the messages
  }

  ForceSolveInfo Solve(const mpc::MpcProblem& problem, mpc::TrajectoryMatrix* forces) override {
    ForceSolveInfo info;
    const mpc::MpcStatus st = mpc_.Solve(problem);
    const mpc::MpcSolution& sol = mpc_.solution();
    info.iterations = sol.info.iterations;
    info.qp_ran = st == mpc::MpcStatus::kSolved || st == mpc::MpcStatus::kSolvedInaccurate ||
                  st == mpc::MpcStatus::kSolverFailed;
    info.qp_status = sol.info.qp_status;
    info.solve_time_s = sol.info.build_time_s + sol.info.solve_time_s;
    switch (st) {
      case mpc::MpcStatus::kSolved:
        info.status = PlanStatus::kSolved;
        break;
      case mpc::MpcStatus::kSolvedInaccurate:
        info.status = PlanStatus::kSolvedInaccurate;
        break;
      case mpc::MpcStatus::kNonFiniteInput:
        info.status = PlanStatus::kNonFiniteInput;
        break;
      case mpc::MpcStatus::kSolverFailed:
        info.status = PlanStatus::kFailed;
        break;
      case mpc::MpcStatus::kInvalidProblem:
      case mpc::MpcStatus::kNotSetUp:
        info.status = PlanStatus::kInvalidInput;
        break;
    }
    if (IsUsable(info.status)) {
      const int n = std::min<int>(problem.horizon_steps, static_cast<int>(forces->rows()));
      const int m = std::min<int>(n, static_cast<int>(sol.force_plan.rows()));
      forces->topRows(m) = sol.force_plan.topRows(m);
      for (int k = m; k < n; ++k) forces->row(k) = forces->row(m - 1);
    }
    return info;
  }
  std::string_view name() const override { return "convex_mpc"; }

 private:
  mpc::ConvexMpc mpc_;
};

}  // namespace

std::unique_ptr<ForceSolver> MakeMpcForceSolver(const MpcSettings& settings) {
  return std::make_unique<ConvexMpcForceSolver>(settings);
}

}  // namespace quadmpc::control
