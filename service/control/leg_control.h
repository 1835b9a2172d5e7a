// Leg control: the legs' kinematics at one state sample and the joint command of each leg
// — a stance leg pushes a planned ground force through its Jacobian, a swing leg tracks
// its swing trajectory by inverse kinematics with PD gains; both hold themselves up
// against gravity (gains.leg_gravity_compensation). No allocation; not thread-safe.
//
//   LegControl legs(robot, settings.gains, gravity);
//   legs.Update(sample);                                   // once per tick, first
//   legs.Stance(leg, sample, f_W, &command);               // or
//   const model::IkStatus ik = legs.Swing(leg, sample, point, &command);
//
// Frames: W world, B trunk; f_W is the ground's force on the robot, N, world.
#pragma once

#include <array>

#include <Eigen/Core>

#include "service/control/controller_settings.h"
#include "service/control/robot_state.h"
#include "service/gait/swing_trajectory.h"
#include "service/model/leg_kinematics.h"
#include "service/model/robot_description.h"

namespace quadmpc::control {

/// The A1 motor command form, per joint (index 3·leg + role):
/// τ = τ_ff + kp (q_des − q) + kd (qd_des − qd).
struct JointCommand {
  model::JointVector tau_ff = model::JointVector::Zero();  ///< N·m, |.| <= gains.torque_limit.
  model::JointVector q_des = model::JointVector::Zero();   ///< rad.
  model::JointVector qd_des = model::JointVector::Zero();  ///< rad/s.
  model::JointVector kp = model::JointVector::Zero();      ///< N·m/rad, >= 0.
  model::JointVector kd = model::JointVector::Zero();      ///< N·m·s/rad, >= 0.
};

class LegControl {
 public:
  /// `robot` must outlive this; `gravity` in m/s² along −z.
  LegControl(const model::RobotDescription& robot, const GainSettings& gains, double gravity)
      : robot_(robot), gains_(gains), gravity_(gravity) {}

  /// Trunk rotation, foot positions and leg Jacobians at sample `s`.
  void Update(const RobotStateSample& s);

  /// Leg `leg` in stance pushing with f_W: τ = −Jᵀ R_WBᵀ f_W + its own gravity (clamped to
  /// gains.torque_limit), no stiffness, damping toward the joint velocity that keeps the
  /// foot still in the world.
  void Stance(int leg, const RobotStateSample& s, const Eigen::Vector3d& f_W,
              JointCommand* command) const;
  /// Leg `leg` in swing, tracking `point`: the IK pose (the nearest reachable one when the
  /// target is out of reach, which the returned status says), the Jacobian's joint
  /// velocity, swing gains, gravity feed-forward.
  model::IkStatus Swing(int leg, const RobotStateSample& s, const gait::SwingPoint& point,
                        JointCommand* command) const;
  /// Joint torques of leg `leg` that produce the ground force f_W on the robot (not clamped).
  Eigen::Vector3d ForceTorque(int leg, const Eigen::Vector3d& f_W) const {
    return -J_B_[leg].transpose() * (R_WB_.transpose() * f_W);
  }
  /// Torques that hold leg `leg` up against gravity (zero when switched off).
  Eigen::Vector3d Gravity(int leg, const RobotStateSample& s) const;

  const Eigen::Matrix3d& R_WB() const { return R_WB_; }
  /// Foot centre of leg `leg`, world.
  const Eigen::Vector3d& foot_W(int leg) const { return p_WF_[leg]; }
  const std::array<Eigen::Vector3d, 4>& feet_W() const { return p_WF_; }

 private:
  const model::RobotDescription& robot_;
  const GainSettings gains_;
  const double gravity_;
  Eigen::Matrix3d R_WB_ = Eigen::Matrix3d::Identity();
  std::array<Eigen::Vector3d, 4> p_BF_{}, p_WF_{};
  std::array<Eigen::Matrix3d, 4> J_B_{};
};

}  // namespace quadmpc::control
