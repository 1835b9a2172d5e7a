#include "service/mpc/srb_dynamics.h"

#include <cmath>

#include <Eigen/LU>

namespace quadmpc::mpc {

Eigen::Matrix3d YawRotation(double yaw) {
  const double c = std::cos(yaw), s = std::sin(yaw);
  Eigen::Matrix3d R;
  R << c, -s, 0, s, c, 0, 0, 0, 1;
  return R;
}

double StepYaw(const MpcProblem& problem, int i) {
  return i == 0 ? problem.x0[kOrientation + 2] : problem.x_ref(i - 1, kOrientation + 2);
}

Eigen::Vector3d StepCom(const MpcProblem& problem, int i) {
  return i == 0 ? Eigen::Vector3d(problem.x0.segment<3>(kPosition))
                : Eigen::Vector3d(problem.x_ref.row(i - 1).segment<3>(kPosition).transpose());
}

void ComputeStepDynamics(const MpcProblem& problem, int i, StepDynamics* d) {
  d->dt = problem.dt;
  d->dt_over_mass = problem.dt / problem.mass;
  d->gravity_dt = problem.gravity * problem.dt;
  d->R_yaw = YawRotation(StepYaw(problem, i));
  // I_w⁻¹ = R I_B⁻¹ Rᵀ.
  const Eigen::Matrix3d inertia_world_inv =
      d->R_yaw * problem.inertia.inverse() * d->R_yaw.transpose();
  const Eigen::Vector3d com = StepCom(problem, i);
  for (int leg = 0; leg < kNumLegs; ++leg) {
    d->B_omega[leg].noalias() =
        problem.dt * inertia_world_inv * CrossMatrix(problem.foot_position(i, leg) - com);
  }
}

Vector12d StepDynamics::Step(const Vector12d& x, const Vector12d& u) const {
  Vector12d y = ApplyA(x);
  for (int leg = 0; leg < kNumLegs; ++leg) {
    const auto f = u.segment<3>(3 * leg);
    y.segment<3>(kAngularVelocity).noalias() += B_omega[leg] * f;
    y.segment<3>(kLinearVelocity) += dt_over_mass * f;
  }
  y[kLinearVelocity + 2] -= gravity_dt;
  return y;
}

Matrix12d StepDynamics::DenseA() const {
  Matrix12d A = Matrix12d::Identity();
  A.block<3, 3>(kOrientation, kAngularVelocity) = dt * R_yaw.transpose();
  A.block<3, 3>(kPosition, kLinearVelocity) = dt * Eigen::Matrix3d::Identity();
  return A;
}

Eigen::Matrix<double, kNumStates, 3> StepDynamics::DenseBLeg(int leg) const {
  Eigen::Matrix<double, kNumStates, 3> B = Eigen::Matrix<double, kNumStates, 3>::Zero();
  B.block<3, 3>(kAngularVelocity, 0) = B_omega[leg];
  B.block<3, 3>(kLinearVelocity, 0) = dt_over_mass * Eigen::Matrix3d::Identity();
  return B;
}

void RollOut(const MpcProblem& problem, const TrajectoryMatrix& u, TrajectoryMatrix* x) {
  const int N = problem.horizon_steps;
  if (x->rows() != N) x->resize(N, kNumStates);
  StepDynamics d;
  Vector12d state = problem.x0;
  for (int i = 0; i < N; ++i) {
    ComputeStepDynamics(problem, i, &d);
    state = d.Step(state, u.row(i).transpose());
    x->row(i) = state.transpose();
  }
}

double MpcCost(const MpcProblem& problem, const TrajectoryMatrix& x, const TrajectoryMatrix& u) {
  double cost = 0.0;
  for (int i = 0; i < problem.horizon_steps; ++i) {
    const Vector12d e = (x.row(i) - problem.x_ref.row(i)).transpose();
    cost += e.dot(problem.state_weight.cwiseProduct(e));
    for (int leg = 0; leg < kNumLegs; ++leg) {
      if (!problem.contact(i, leg)) continue;
      const Eigen::Vector3d f = u.row(i).segment<3>(3 * leg).transpose();
      cost += f.dot(problem.force_weight.cwiseProduct(f));
    }
  }
  return cost;
}

}  // namespace quadmpc::mpc
