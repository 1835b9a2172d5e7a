#include "service/mpc/stance_riccati_ipm.h"

#include <stdexcept>

#include "service/qp/ocp_to_sparse.h"

namespace quadmpc::mpc {

void StanceRiccatiIpm::Setup(const MpcSettings& settings) {
  const int N = settings.horizon_steps;
  ocp_.Setup(N);
  stage_inputs_.assign(N + 1, -1);
  ipm_settings_ = qp::RiccatiIpmSettings{};
  ipm_settings_.common = CommonQpSettings(settings, ipm_settings_.common.max_iterations);
  ipm_settings_.warm_start_shift = settings.warm_start_shift;
  solver_set_up_ = false;
  built_ = false;
}

bool StanceRiccatiIpm::StageInputsUnchanged(int N) const {
  if (!solver_set_up_ || static_cast<int>(stage_inputs_.size()) != N + 1) return false;
  const qp::OcpQp& ocp = ocp_.qp();
  for (int k = 0; k <= N; ++k) {
    if (stage_inputs_[k] != ocp.stages[k].num_inputs()) return false;
  }
  return true;
}

BackendSolve StanceRiccatiIpm::Solve(const MpcProblem& problem, TrajectoryMatrix* force_plan,
                                     TrajectoryMatrix* predicted_states) {
  BackendSolve out;
  const int N = problem.horizon_steps;
  const auto t0 = BackendClock::now();
  ocp_.Build(problem);
  built_ = true;
  const auto t1 = BackendClock::now();
  out.num_variables = ocp_.num_variables();
  out.num_constraints = ocp_.num_constraints();
  const qp::OcpQp& ocp = ocp_.qp();
  if (!StageInputsUnchanged(N)) {  // new stage sizes: set up once for them
    solver_.Setup(ocp, ipm_settings_);
    stage_inputs_.resize(N + 1);
    for (int k = 0; k <= N; ++k) stage_inputs_[k] = ocp.stages[k].num_inputs();
    solver_set_up_ = true;
  }
  out.status = solver_.Solve(ocp);
  out.iterations = solver_.info().iterations;
  if (qp::IsSolved(out.status)) {
    ocp_.ExtractSolution(problem, solver_.solution(), force_plan, predicted_states);
  }
  out.build_time_s = SecondsBetween(t0, t1);
  out.solve_time_s = SecondsBetween(t1, BackendClock::now());
  return out;
}

qp::SparseQp StanceRiccatiIpm::BuiltQpInOsqpForm(double* constant) const {
  if (!built_) throw std::logic_error("BuiltQpInOsqpForm: no QP built yet");
  if (constant) *constant = ocp_.constant();
  return qp::OcpToSparse(ocp_.qp());
}

}  // namespace quadmpc::mpc
