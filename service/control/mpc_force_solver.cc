#include "service/control/mpc_force_solver.h"

#include <stdexcept>

namespace quadmpc::control {
namespace {

mpc::Formulation ParseFormulationName(const std::string& name) {
  mpc::Formulation formulation;
  if (!mpc::ParseFormulation(name, &formulation)) {
    throw std::invalid_argument(
        "mpc.formulation must be one of condensed, sparse_all_legs, sparse_stance, got '" + name + "'");
  }
  return formulation;
}

PlanStatus ToPlanStatus(mpc::MpcStatus status) {
  switch (status) {
    case mpc::MpcStatus::kSolved: return PlanStatus::kSolved;
    case mpc::MpcStatus::kSolvedInaccurate: return PlanStatus::kSolvedInaccurate;
    case mpc::MpcStatus::kInvalidProblem: return PlanStatus::kInvalidInput;
    case mpc::MpcStatus::kNonFiniteInput: return PlanStatus::kNonFiniteInput;
    case mpc::MpcStatus::kSolverFailed:
    case mpc::MpcStatus::kNotSetUp: return PlanStatus::kFailed;
  }
  return PlanStatus::kFailed;
}

}  // namespace

MpcForceSolver::MpcForceSolver(const ControllerSettings& settings) {
  mpc::MpcSettings mpc_settings;
  mpc_settings.horizon_steps = settings.mpc.horizon_steps;
  mpc_settings.dt = settings.mpc.dt;
  mpc_settings.formulation = ParseFormulationName(settings.mpc.formulation);
  mpc_settings.solver = settings.mpc.solver;
  mpc_.Setup(mpc_settings);  // throws listing every bad field (e.g. a solver/formulation mismatch)
  name_ = settings.mpc.formulation + "/" + settings.mpc.solver;
}

ForceSolveInfo MpcForceSolver::Solve(const mpc::MpcProblem& problem,
                                     mpc::TrajectoryMatrix* forces) {
  const mpc::MpcStatus status = mpc_.Solve(problem);
  const mpc::MpcSolution& solution = mpc_.solution();
  ForceSolveInfo info;
  info.status = ToPlanStatus(status);
  info.iterations = solution.info.iterations;
  info.solve_time_s = solution.info.build_time_s + solution.info.solve_time_s;
  const int rows = std::min<int>(static_cast<int>(solution.force_plan.rows()),
                                 static_cast<int>(forces->rows()));
  if (IsUsable(info.status)) {
    forces->topRows(rows) = solution.force_plan.topRows(rows);
  } else {
    forces->topRows(rows).setZero();
  }
  return info;
}

std::unique_ptr<ForceSolver> MakeMpcForceSolver(const ControllerSettings& settings) {
  return std::make_unique<MpcForceSolver>(settings);
}

}  // namespace quadmpc::control
