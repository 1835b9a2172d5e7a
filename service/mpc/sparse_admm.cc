#include "service/mpc/sparse_admm.h"

#include <stdexcept>

namespace quadmpc::mpc {

void SparseAdmm::Setup(const MpcSettings& settings) {
  sparse_.Setup(settings.horizon_steps, include_swing_legs_);
  admm_settings_ = qp::AdmmSettings{};
  admm_settings_.common = CommonQpSettings(settings, admm_settings_.common.max_iterations);
  solver_set_up_ = false;
  built_ = false;
}

BackendSolve SparseAdmm::Solve(const MpcProblem& problem, TrajectoryMatrix* force_plan,
                               TrajectoryMatrix* predicted_states) {
  BackendSolve out;
  const auto t0 = BackendClock::now();
  sparse_.Build(problem);
  built_ = true;
  const auto t1 = BackendClock::now();
  out.num_variables = sparse_.num_variables();
  out.num_constraints = sparse_.num_constraints();
  const bool same_pattern = solver_set_up_ && solver_.num_variables() == out.num_variables &&
                            solver_.num_constraints() == out.num_constraints &&
                            solver_.Update(sparse_.qp()) == qp::SolveStatus::kSolved;
  if (!same_pattern) {  // first solve or a new sparsity pattern
    solver_.Setup(sparse_.qp(), admm_settings_);
    solver_set_up_ = true;
  }
  out.status = solver_.Solve();
  out.iterations = solver_.info().iterations;
  if (qp::IsSolved(out.status)) {
    sparse_.ExtractSolution(problem, solver_.x(), force_plan, predicted_states);
  }
  out.build_time_s = SecondsBetween(t0, t1);
  out.solve_time_s = SecondsBetween(t1, BackendClock::now());
  return out;
}

qp::SparseQp SparseAdmm::BuiltQpInOsqpForm(double* constant) const {
  if (!built_) throw std::logic_error("BuiltQpInOsqpForm: no QP built yet");
  if (constant) *constant = sparse_.constant();
  return sparse_.qp();
}

}  // namespace quadmpc::mpc
