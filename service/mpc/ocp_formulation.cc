#include "service/mpc/ocp_formulation.h"

#include <stdexcept>
#include <string>
#include <utility>

namespace quadmpc::mpc {
namespace {

// Resizes the members of one stage whose size differs (allocating only then); a resized
// member is reset to zero / infinite bounds.
void ShapeStage(qp::OcpStage* s, int nu, int ng, int nx_next) {
  constexpr int nx = kNumStates;
  auto shape = [](Eigen::MatrixXd& M, int r, int c) {
    if (M.rows() != r || M.cols() != c) M.setZero(r, c);
  };
  auto shape_v = [](Eigen::VectorXd& v, int r, double fill) {
    if (v.size() != r) v.setConstant(r, fill);
  };
  shape(s->A, nx_next, nx);
  shape(s->B, nx_next, nu);
  shape_v(s->b, nx_next, 0.0);
  shape(s->Q, nx, nx);
  shape(s->S, nu, nx);
  shape(s->R, nu, nu);
  shape_v(s->q, nx, 0.0);
  shape_v(s->r, nu, 0.0);
  shape(s->C, ng, nx);
  shape(s->D, ng, nu);
  shape_v(s->lg, ng, -qp::kInfinity);
  shape_v(s->ug, ng, qp::kInfinity);
  shape_v(s->lbx, nx, -qp::kInfinity);
  shape_v(s->ubx, nx, qp::kInfinity);
  shape_v(s->lbu, nu, -qp::kInfinity);
  shape_v(s->ubu, nu, qp::kInfinity);
}

}  // namespace

void OcpFormulation::Setup(int max_horizon) {
  if (max_horizon < 1) {
    throw std::invalid_argument("max_horizon must be >= 1, got " + std::to_string(max_horizon));
  }
  max_horizon_ = max_horizon;
  layout_.assign(max_horizon, StepLegs{});
  std::vector<int> nx(max_horizon + 1, kNumStates), nu(max_horizon + 1, kNumInputs),
      ng(max_horizon + 1, 4 * kNumLegs);
  nu.back() = 0;
  ng.back() = 0;
  qp_.Resize(nx, nu, ng);
  qp_.fix_initial_state = true;
  parked_.assign(max_horizon + 1, {});
}

void OcpFormulation::SelectStage(int k, int nu) {
  qp::OcpStage& s = qp_.stages[k];
  const int have = s.num_inputs();
  if (have == nu) return;
  std::swap(s, parked_[k][have / 3]);  // park the shape in use
  std::swap(s, parked_[k][nu / 3]);    // take the one for nu (empty until its first use)
}

void OcpFormulation::Build(const MpcProblem& p) {
  const int N = p.horizon_steps;
  const int total_inputs = FillHorizonLayout(p, /*include_swing_legs=*/false, &layout_);
  if (qp_.horizon() != N) qp_.stages.resize(N + 1);  // only when N changes
  qp_.x0 = p.x0;
  num_variables_ = total_inputs + N * kNumStates;
  num_constraints_ = N * kNumStates;
  constant_ = 0.0;
  for (int k = 0; k <= N; ++k) {
    qp::OcpStage& s = qp_.stages[k];
    const bool last = k == N;
    const int nu = last ? 0 : layout_[k].num_inputs();
    const int ng = 4 * nu / 3;
    num_constraints_ += ng;
    SelectStage(k, nu);
    ShapeStage(&s, nu, ng, last ? 0 : kNumStates);
    // Cost.
    s.Q.setZero();
    s.q.setZero();
    if (k >= 1) {
      s.Q.diagonal() = 2.0 * p.state_weight;
      const Vector12d ref = p.x_ref.row(k - 1).transpose();
      s.q = -2.0 * p.state_weight.cwiseProduct(ref);
      constant_ += ref.dot(p.state_weight.cwiseProduct(ref));
    }
    if (last) continue;
    ComputeStepDynamics(p, k, &step_);
    s.A = step_.DenseA();
    s.b = step_.AffineTerm();
    s.R.setZero();
    s.D.setZero();
    const StepLegs& legs = layout_[k];
    for (int a = 0; a < legs.count; ++a) {
      s.B.middleCols<3>(3 * a) = step_.DenseBLeg(legs.leg[a]);
      s.R.block<3, 3>(3 * a, 3 * a).diagonal() = 2.0 * p.force_weight;
      s.D.block<4, 3>(4 * a, 3 * a) << 1, 0, -p.mu, -1, 0, -p.mu, 0, 1, -p.mu, 0, -1, -p.mu;
      s.lbu.segment<3>(3 * a) << -qp::kInfinity, -qp::kInfinity, p.f_min;
      s.ubu.segment<3>(3 * a) << qp::kInfinity, qp::kInfinity, p.f_max;
    }
    s.lg.setConstant(-qp::kInfinity);
    s.ug.setZero();
  }
}

void OcpFormulation::ExtractSolution(const MpcProblem& problem, const qp::OcpSolution& solution,
                                     TrajectoryMatrix* u, TrajectoryMatrix* x) const {
  const int N = problem.horizon_steps;
  if (u->rows() != N) u->resize(N, kNumInputs);
  if (x->rows() != N) x->resize(N, kNumStates);
  ScatterForces(
      layout_, N, [&](int i) { return Eigen::Ref<const Eigen::VectorXd>(solution.u[i]); }, u);
  for (int i = 0; i < N; ++i) x->row(i) = solution.x[i + 1].transpose();
}

}  // namespace quadmpc::mpc
