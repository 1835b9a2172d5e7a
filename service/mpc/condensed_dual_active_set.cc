#include "service/mpc/condensed_dual_active_set.h"

#include <stdexcept>

#include "service/qp/sparse_qp.h"

namespace quadmpc::mpc {
namespace {

// OSQP form of a dense QP: P = upper triangle of H, rows = A's rows then one identity row
// per variable with a finite bound.
qp::SparseQp DenseToSparse(const qp::DenseQp& d) {
  const int n = d.num_variables(), m = d.num_constraints();
  std::vector<Eigen::Triplet<double>> p, a;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i <= j; ++i)
      if (d.H(i, j) != 0.0) p.emplace_back(i, j, d.H(i, j));
  std::vector<double> lo, hi;
  for (int i = 0; i < m; ++i) {
    for (int j = 0; j < n; ++j)
      if (d.A(i, j) != 0.0) a.emplace_back(i, j, d.A(i, j));
    lo.push_back(d.lbA[i]);
    hi.push_back(d.ubA[i]);
  }
  int row = m;
  for (int j = 0; j < n; ++j) {
    if (d.lb[j] <= -qp::kInfinity && d.ub[j] >= qp::kInfinity) continue;
    a.emplace_back(row++, j, 1.0);
    lo.push_back(d.lb[j]);
    hi.push_back(d.ub[j]);
  }
  qp::SparseQp s;
  s.P.resize(n, n);
  s.P.setFromTriplets(p.begin(), p.end());
  s.A.resize(row, n);
  s.A.setFromTriplets(a.begin(), a.end());
  s.P.makeCompressed();
  s.A.makeCompressed();
  s.q = d.g;
  s.l = Eigen::Map<Eigen::VectorXd>(lo.data(), row);
  s.u = Eigen::Map<Eigen::VectorXd>(hi.data(), row);
  return s;
}

}  // namespace

void CondensedDualActiveSet::Setup(const MpcSettings& settings) {
  const int N = settings.horizon_steps;
  condensed_.Setup(N);
  qp::DualActiveSetSettings s;
  s.common = CommonQpSettings(settings, s.common.max_iterations);
  solver_.set_settings(s);
  solver_.Setup(kNumInputs * N, 4 * kNumLegs * N);
  shifted_working_set_.reserve((kNumInputs + 4 * kNumLegs) * N);
  shift_ = settings.warm_start && settings.warm_start_shift;
  built_ = false;
  previous_first_step_variables_ = -1;
}

// Receding horizon: step i+1 of the last QP is step i of this one, so the working set
// moves up by the last QP's first step (its variables, and its rows).
void CondensedDualActiveSet::ShiftWorkingSet() {
  const auto& previous = solver_.working_set();
  const int n = condensed_.num_variables(), rows = condensed_.num_constraints();
  if (static_cast<int>(previous.size()) != n + rows) return;
  const int s = previous_first_step_variables_, sr = previous_first_step_rows_;
  shifted_working_set_.resize(n + rows);  // within the reserved capacity
  for (int j = 0; j < n; ++j)
    shifted_working_set_[j] = j + s < n ? previous[j + s] : qp::ConstraintState::kInactive;
  for (int i = 0; i < rows; ++i)
    shifted_working_set_[n + i] =
        i + sr < rows ? previous[n + i + sr] : qp::ConstraintState::kInactive;
  solver_.SetWorkingSet(shifted_working_set_);
}

BackendSolve CondensedDualActiveSet::Solve(const MpcProblem& problem, TrajectoryMatrix* force_plan,
                                           TrajectoryMatrix* predicted_states) {
  BackendSolve out;
  const auto t0 = BackendClock::now();
  condensed_.Build(problem);
  built_ = true;
  const auto t1 = BackendClock::now();
  out.num_variables = condensed_.num_variables();
  out.num_constraints = condensed_.num_constraints();
  if (shift_ && previous_first_step_variables_ > 0) ShiftWorkingSet();
  out.status = solver_.Solve(condensed_.qp());
  out.iterations = solver_.info().iterations;
  if (qp::IsSolved(out.status)) {
    previous_first_step_variables_ = condensed_.layout()[0].num_inputs();
    previous_first_step_rows_ = condensed_.constraint_rows_of_step(0);
    condensed_.ExtractSolution(problem, solver_.x(), force_plan, predicted_states);
  } else {
    previous_first_step_variables_ = -1;
  }
  out.build_time_s = SecondsBetween(t0, t1);
  out.solve_time_s = SecondsBetween(t1, BackendClock::now());
  return out;
}

qp::SparseQp CondensedDualActiveSet::BuiltQpInOsqpForm(double* constant) const {
  if (!built_) throw std::logic_error("BuiltQpInOsqpForm: no QP built yet");
  if (constant) *constant = condensed_.constant();
  return DenseToSparse(condensed_.qp());
}

}  // namespace quadmpc::mpc
