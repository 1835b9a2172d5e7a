#include "service/mpc/condensed_formulation.h"

#include <stdexcept>
#include <string>

namespace quadmpc::mpc {
namespace {

using Block12 = Eigen::Matrix<double, kNumStates, kNumInputs>;  // 12 × (≤ 12) columns

// K(:, 3a..3a+2) = P B_leg for every leg with variables in the step: P[:, ω] B_ω + P[:, v]·dt/m.
void MultiplyPB(const Matrix12d& P, const StepDynamics& d, const StepLegs& legs, Block12* K) {
  for (int a = 0; a < legs.count; ++a) {
    auto Ka = K->middleCols<3>(3 * a);
    Ka.noalias() = P.middleCols<3>(kAngularVelocity) * d.B_omega[legs.leg[a]];
    Ka += d.dt_over_mass * P.middleCols<3>(kLinearVelocity);
  }
}

// K ← A_iᵀ K for a 12 × kCols block (StepDynamics::ApplyATransposeInPlace at a fixed size).
template <int kCols>
void ApplyATranspose(const StepDynamics& d, Eigen::Matrix<double, kNumStates, kCols>* K) {
  K->template middleRows<3>(kAngularVelocity).noalias() +=
      d.dt * d.R_yaw * K->template middleRows<3>(kOrientation);
  K->template middleRows<3>(kLinearVelocity) += d.dt * K->template middleRows<3>(kPosition);
}

// The blocks H(i, j), i = j, j − 1, …, 0, of column block j (kCols = its variables) from
// K = P_{j+1} B_j, swept backwards K ← A_{i+1}ᵀ K; the blocks H(j, i) by symmetry.
// Fixed-size products: the sizes are known per stance count (3, 6, 9, 12 columns).
template <int kCols>
void FillColumnBlock(int j, const std::vector<StepLegs>& layout, const std::vector<int>& offset,
                     const std::vector<StepDynamics>& steps, const Block12& K_full,
                     Eigen::MatrixXd* H) {
  Eigen::Matrix<double, kNumStates, kCols> K = K_full.leftCols<kCols>();
  const int oj = offset[j];
  for (int i = j; i >= 0; --i) {
    if (i < j) ApplyATranspose<kCols>(steps[i + 1], &K);
    const StepLegs& legs_i = layout[i];
    const StepDynamics& di = steps[i];
    const int oi = offset[i];
    for (int a = 0; a < legs_i.count; ++a) {
      Eigen::Matrix<double, 3, kCols> Hij;
      Hij.noalias() =
          2.0 * di.B_omega[legs_i.leg[a]].transpose() * K.template middleRows<3>(kAngularVelocity);
      Hij += (2.0 * di.dt_over_mass) * K.template middleRows<3>(kLinearVelocity);
      H->block<3, kCols>(oi + 3 * a, oj) = Hij;
      if (i < j) H->block<kCols, 3>(oj, oi + 3 * a) = Hij.transpose();
    }
  }
}

}  // namespace

void CondensedFormulation::Setup(int max_horizon) {
  if (max_horizon < 1) {
    throw std::invalid_argument("max_horizon must be >= 1, got " + std::to_string(max_horizon));
  }
  max_horizon_ = max_horizon;
  layout_.assign(max_horizon, StepLegs{});
  offset_.assign(max_horizon + 1, 0);
  steps_.assign(max_horizon, StepDynamics{});
  P_.assign(max_horizon + 1, Matrix12d::Zero());
  lambda_.assign(max_horizon + 1, Vector12d::Zero());
  error_.assign(max_horizon + 1, Vector12d::Zero());
  // The all-stance size, the largest; the others are sized on first use.
  num_variables_ = kNumInputs * max_horizon;
  qps_.assign(num_variables_ / 3 + 1, qp::DenseQp{});
  qp_ = &qps_.back();
  qp_->Resize(num_variables_, num_constraints());
}

void CondensedFormulation::Build(const MpcProblem& p) {
  const int N = p.horizon_steps;
  const int n = FillHorizonLayout(p, /*include_swing_legs=*/false, &layout_);
  for (int i = 0; i < N; ++i) {
    offset_[i + 1] = offset_[i] + layout_[i].num_inputs();
    ComputeStepDynamics(p, i, &steps_[i]);
  }
  qp_ = &qps_[n / 3];
  if (qp_->num_variables() != n) qp_->Resize(n, 4 * n / 3);  // the first time only
  num_variables_ = n;

  const Eigen::DiagonalMatrix<double, kNumStates> Q(p.state_weight);

  // Free response e_k = x_k(u = 0) − x_ref,k and the constant term.
  constant_ = 0.0;
  Vector12d free = p.x0;
  error_[0].setZero();
  for (int k = 1; k <= N; ++k) {
    free = steps_[k - 1].ApplyA(free);
    free[kLinearVelocity + 2] -= steps_[k - 1].gravity_dt;
    error_[k] = free - p.x_ref.row(k - 1).transpose();
    constant_ += error_[k].dot(Q * error_[k]);
  }

  // Backward: λ_k and P_k.
  lambda_[N] = Q * error_[N];
  P_[N] = Q;
  for (int k = N - 1; k >= 1; --k) {
    lambda_[k] = lambda_[k + 1];
    steps_[k].ApplyATransposeInPlace(lambda_[k]);
    lambda_[k] += Q * error_[k];
    // P_k = Q + A_kᵀ P_{k+1} A_k; T = P A: columns ω += dt P[:, Θ] Rᵀ, columns v += dt P[:, p].
    const StepDynamics& d = steps_[k];
    Matrix12d T = P_[k + 1];
    T.middleCols<3>(kAngularVelocity).noalias() +=
        d.dt * P_[k + 1].middleCols<3>(kOrientation) * d.R_yaw.transpose();
    T.middleCols<3>(kLinearVelocity) += d.dt * P_[k + 1].middleCols<3>(kPosition);
    d.ApplyATransposeInPlace(T);
    T.diagonal() += p.state_weight;
    P_[k] = T;
  }

  Eigen::MatrixXd& H = qp_->H;
  Block12 K;
  for (int j = 0; j < N; ++j) {
    const StepLegs& legs_j = layout_[j];
    const int cols = legs_j.num_inputs();
    if (cols == 0) continue;
    const int oj = offset_[j];
    const StepDynamics& dj = steps_[j];
    // Gradient block g_j = 2 B_jᵀ λ_{j+1}.
    for (int a = 0; a < legs_j.count; ++a) {
      qp_->g.segment<3>(oj + 3 * a).noalias() =
          2.0 *
          (dj.B_omega[legs_j.leg[a]].transpose() * lambda_[j + 1].segment<3>(kAngularVelocity) +
           dj.dt_over_mass * lambda_[j + 1].segment<3>(kLinearVelocity));
    }
    // Column block j: K = P_{j+1} B_j, then rows i = j, j-1, …, 0.
    MultiplyPB(P_[j + 1], dj, legs_j, &K);
    switch (cols) {
      case 3:
        FillColumnBlock<3>(j, layout_, offset_, steps_, K, &H);
        break;
      case 6:
        FillColumnBlock<6>(j, layout_, offset_, steps_, K, &H);
        break;
      case 9:
        FillColumnBlock<9>(j, layout_, offset_, steps_, K, &H);
        break;
      case 12:
        FillColumnBlock<12>(j, layout_, offset_, steps_, K, &H);
        break;
      default:
        break;  // 3 variables per stance leg, 1–4 legs: no other size
    }
    // + 2W on the diagonal block.
    for (int a = 0; a < legs_j.count; ++a) {
      H.block<3, 3>(oj + 3 * a, oj + 3 * a).diagonal() += 2.0 * p.force_weight;
    }
  }

  // Constraints: block-diagonal pyramid rows, f_z bounds.
  for (int v = 0; v < n / 3; ++v) {
    auto F = qp_->A.block<4, 3>(4 * v, 3 * v);
    F << 1, 0, -p.mu, -1, 0, -p.mu, 0, 1, -p.mu, 0, -1, -p.mu;
    qp_->lbA.segment<4>(4 * v).setConstant(-qp::kInfinity);
    qp_->ubA.segment<4>(4 * v).setZero();
    qp_->lb.segment<3>(3 * v) << -qp::kInfinity, -qp::kInfinity, p.f_min;
    qp_->ub.segment<3>(3 * v) << qp::kInfinity, qp::kInfinity, p.f_max;
  }
}

void CondensedFormulation::ExtractSolution(const MpcProblem& problem,
                                           const Eigen::Ref<const Eigen::VectorXd>& z,
                                           TrajectoryMatrix* u, TrajectoryMatrix* x) const {
  const int N = problem.horizon_steps;
  if (u->rows() != N) u->resize(N, kNumInputs);
  ScatterForces(
      layout_, N, [&](int i) { return z.segment(offset_[i], layout_[i].num_inputs()); }, u);
  RollOut(problem, *u, x);
}

}  // namespace quadmpc::mpc
