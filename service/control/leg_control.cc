#include "service/control/leg_control.h"

#include <cmath>

#include <Eigen/Cholesky>

namespace quadmpc::control {
namespace {

// Damped least squares: the joint velocity that best gives foot velocity v.
Eigen::Vector3d SolveJacobian(const Eigen::Matrix3d& J, const Eigen::Vector3d& v) {
  const double lambda2 = 1e-4;
  const Eigen::Matrix3d JJt = J * J.transpose() + lambda2 * Eigen::Matrix3d::Identity();
  return J.transpose() * JJt.ldlt().solve(v);
}

}  // namespace

void LegControl::Update(const RobotStateSample& s) {
  R_WB_ = s.q_WB.normalized().toRotationMatrix();
  for (int i = 0; i < 4; ++i) {
    model::FootPositionAndJacobianInBody(robot_, i, s.q.segment<3>(3 * i), &p_BF_[i], &J_B_[i]);
    p_WF_[i] = s.p_WB + R_WB_ * p_BF_[i];
  }
}

void LegControl::Stance(int i, const RobotStateSample& s, const Eigen::Vector3d& f_W,
                        JointCommand* command) const {
  JointCommand& j = *command;
  const Eigen::Vector3d tau = ForceTorque(i, f_W) + Gravity(i, s);
  j.tau_ff.segment<3>(3 * i) = tau.cwiseMax(-gains_.torque_limit).cwiseMin(gains_.torque_limit);
  j.kp.segment<3>(3 * i).setZero();
  j.kd.segment<3>(3 * i) = gains_.stance_kd;
  j.q_des.segment<3>(3 * i) = s.q.segment<3>(3 * i);
  // Damp toward the joint velocity that keeps the foot still in the world.
  const Eigen::Vector3d r_W = p_WF_[i] - s.p_WB;
  const Eigen::Vector3d v_B = -(R_WB_.transpose() * (s.v_WB_W + s.w_WB_W.cross(r_W)));
  j.qd_des.segment<3>(3 * i) = SolveJacobian(J_B_[i], v_B);
}

model::IkStatus LegControl::Swing(int i, const RobotStateSample& s, const gait::SwingPoint& pt,
                                  JointCommand* command) const {
  JointCommand& j = *command;
  const Eigen::Vector3d r_W = pt.p_W - s.p_WB;
  const Eigen::Vector3d p_B = R_WB_.transpose() * r_W;
  const Eigen::Vector3d v_B = R_WB_.transpose() * (pt.v_W - s.v_WB_W - s.w_WB_W.cross(r_W));
  model::LegJointVector q_leg;
  const model::IkStatus status =
      model::InverseKinematics(robot_, i, p_B, s.q.segment<3>(3 * i), &q_leg);
  j.q_des.segment<3>(3 * i) = q_leg;
  j.qd_des.segment<3>(3 * i) = SolveJacobian(J_B_[i], v_B);
  j.kp.segment<3>(3 * i) = gains_.swing_kp;
  j.kd.segment<3>(3 * i) = gains_.swing_kd;
  j.tau_ff.segment<3>(3 * i) =
      Gravity(i, s).cwiseMax(-gains_.torque_limit).cwiseMin(gains_.torque_limit);
  return status;
}

Eigen::Vector3d LegControl::Gravity(int i, const RobotStateSample& s) const {
  if (!gains_.leg_gravity_compensation) return Eigen::Vector3d::Zero();
  const Eigen::Vector3d g_B = R_WB_.transpose() * Eigen::Vector3d(0.0, 0.0, -gravity_);
  return model::LegGravityTorque(robot_, i, s.q.segment<3>(3 * i), g_B);
}

}  // namespace quadmpc::control
