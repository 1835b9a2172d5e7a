// Test stand-ins for the robot, so the controller can be exercised in-process:
//  - KinematicPlant: joints follow q_des exactly; the trunk sits level on whatever the
//    feet reach (height = lowest foot under the trunk), or on the ground when lying.
//  - SrbPlant: the MPC's own single-rigid-body model driven by the controller's stance
//    forces, feet pinned where they touched down, swing feet following the joint targets.
// Neither is a physics simulator; they check the controller's logic and closed loop.
#pragma once

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>

#include <Eigen/Geometry>

#include "service/control/locomotion_controller.h"
#include "service/model/composite_inertia.h"
#include "service/model/leg_kinematics.h"

namespace quadmpc::control::testing {

inline const model::RobotDescription& A1() {
  static const model::RobotDescription robot =
      model::RobotDescription::FromUrdfFile(std::string(QUADMPC_SOURCE_DIR) + "/models/a1.urdf");
  return robot;
}

/// The A1 lying on its belly with folded legs: trunk bottom on the ground.
inline model::JointVector LyingPose() {
  model::JointVector q;
  for (int i = 0; i < 4; ++i) q.segment<3>(3 * i) = Eigen::Vector3d(0.0, 1.2, -2.65);
  return q;
}

constexpr double kTrunkHalfHeight = 0.057;  // the trunk box rests on the ground when lying

class KinematicPlant {
 public:
  explicit KinematicPlant(const model::JointVector& q0) {
    state_.q = q0;
    Settle();
  }

  const RobotStateSample& state() const { return state_; }
  RobotStateSample& mutable_state() { return state_; }

  /// Applies a command for dt: joints jump to q_des (ideal tracking).
  void Apply(const JointCommand& cmd, double dt) {
    const bool tracking = cmd.kp.maxCoeff() > 0.0;
    if (tracking) {
      state_.qd = (cmd.q_des - state_.q) / dt;
      state_.q = cmd.q_des;
    } else {
      state_.qd.setZero();
    }
    state_.time += dt;
    Settle();
  }

 private:
  void Settle() {
    const auto& robot = A1();
    double lowest = 0.0;
    for (int i = 0; i < 4; ++i) {
      const Eigen::Vector3d p = model::FootPositionInBody(robot, i, state_.q.segment<3>(3 * i));
      lowest = std::min(lowest, p.z() - robot.leg(i).foot_radius);
    }
    const double height = std::max(-lowest, kTrunkHalfHeight);
    state_.p_WB = Eigen::Vector3d(0, 0, height);
    state_.q_WB = Eigen::Quaterniond::Identity();
    state_.v_WB_W.setZero();
    state_.w_WB_W.setZero();
    for (int i = 0; i < 4; ++i) {
      const Eigen::Vector3d p = model::FootPositionInBody(robot, i, state_.q.segment<3>(3 * i));
      state_.contact[i] = height + p.z() - robot.leg(i).foot_radius < 1e-3;
    }
  }
  RobotStateSample state_;
};

/// Controller settings that match SrbPlant: its body really is the rigid composite one
/// (massless legs), so the MPC's inertia is not scaled down as it is for the real A1.
inline ControllerSettings SrbPlantSettings() {
  ControllerSettings s;
  s.mpc.inertia_scale = 1.0;
  return s;
}

/// Single rigid body (the whole robot's mass, COM and composite inertia) + massless legs. The body integrates the controller's stance forces
/// (semi-implicit Euler); a stance foot stays where it touched down; a swing foot goes
/// where the joint targets put it. Joint angles are recovered by IK, so the controller's
/// FK sees the plant's feet.
class SrbPlant {
 public:
  SrbPlant() {
    const auto& robot = A1();
    mass_ = robot.total_mass();
    model::JointVector q;
    for (int i = 0; i < 4; ++i) q.segment<3>(3 * i) = Eigen::Vector3d(0.0, 0.8, -1.6);
    const model::CompositeInertia ci = model::CompositeRigidBody(robot, q);
    inertia_B_ = ci.I_Com_B;
    p_BCom_ = ci.p_BCom;
    state_.q = q;
    double z = 0.0;
    for (int i = 0; i < 4; ++i) {
      const Eigen::Vector3d p = model::FootPositionInBody(robot, i, q.segment<3>(3 * i));
      z = std::max(z, -p.z() + robot.leg(i).foot_radius);
    }
    state_.p_WB = Eigen::Vector3d(0, 0, z);
    for (int i = 0; i < 4; ++i) {
      foot_W_[i] = state_.p_WB + model::FootPositionInBody(robot, i, q.segment<3>(3 * i));
      pinned_[i] = true;
    }
    UpdateContacts();
  }

  const RobotStateSample& state() const { return state_; }
  RobotStateSample& mutable_state() { return state_; }
  /// Extra force on the trunk (world), e.g. a push.
  Eigen::Vector3d push_W = Eigen::Vector3d::Zero();

  /// Outside locomotion (stand-up, sit-down, passive, damp) the plant is kinematic:
  /// joints follow q_des (when kp > 0) and the level trunk rests on the feet.
  void Apply(const ControllerOutput& out, double dt) {
    const auto& robot = A1();
    if (out.status.mode != ControllerMode::kLocomotion) {
      if (out.joint.kp.maxCoeff() > 0.0) {
        state_.qd = (out.joint.q_des - state_.q) / dt;
        state_.q = out.joint.q_des;
      } else {
        state_.qd.setZero();
      }
      double lowest = 0.0;
      for (int i = 0; i < 4; ++i) {
        const Eigen::Vector3d p = model::FootPositionInBody(robot, i, state_.q.segment<3>(3 * i));
        lowest = std::min(lowest, p.z() - robot.leg(i).foot_radius);
      }
      state_.p_WB.z() = std::max(-lowest, kTrunkHalfHeight);
      state_.v_WB_W.setZero();
      state_.w_WB_W.setZero();
      const Eigen::Matrix3d R0 = state_.q_WB.toRotationMatrix();
      for (int i = 0; i < 4; ++i) {
        foot_W_[i] =
            state_.p_WB + R0 * model::FootPositionInBody(robot, i, state_.q.segment<3>(3 * i));
        pinned_[i] = foot_W_[i].z() <= robot.leg(i).foot_radius + 2e-3;
      }
      state_.time += dt;
      UpdateContacts();
      return;
    }
    const Eigen::Matrix3d R = state_.q_WB.toRotationMatrix();
    Eigen::Vector3d com_W = state_.p_WB + R * p_BCom_;
    Eigen::Vector3d v_com_W = state_.v_WB_W + state_.w_WB_W.cross(R * p_BCom_);
    Eigen::Vector3d force = Eigen::Vector3d(0, 0, -9.81 * mass_) + push_W;
    Eigen::Vector3d torque = Eigen::Vector3d::Zero();
    for (int i = 0; i < 4; ++i) {
      const double r = robot.leg(i).foot_radius;
      if (out.stance[i] && foot_W_[i].z() <= r + 2e-3) {
        if (!pinned_[i]) {
          pinned_[i] = true;
          foot_W_[i].z() = r;
        }
        const Eigen::Vector3d f = out.foot_force_W[i];
        force += f;
        torque += (foot_W_[i] - com_W).cross(f);
      } else {
        pinned_[i] = false;
        // Swing: the foot goes where the joint targets put it, not below the ground.
        Eigen::Vector3d p = state_.p_WB + R * model::FootPositionInBody(
                                                  robot, i, out.joint.q_des.segment<3>(3 * i));
        p.z() = std::max(p.z(), r);
        foot_W_[i] = p;
      }
    }
    // Rigid-body dynamics about the whole robot's COM (semi-implicit Euler).
    const Eigen::Matrix3d I_W = R * inertia_B_ * R.transpose();
    const Eigen::Vector3d w = state_.w_WB_W;
    const Eigen::Vector3d w_dot = I_W.ldlt().solve(torque - w.cross(I_W * w));
    v_com_W += dt * force / mass_;
    state_.w_WB_W += dt * w_dot;
    com_W += dt * v_com_W;
    const double angle = state_.w_WB_W.norm() * dt;
    if (angle > 0) {
      state_.q_WB =
          Eigen::Quaterniond(Eigen::AngleAxisd(angle, state_.w_WB_W.normalized())) * state_.q_WB;
      state_.q_WB.normalize();
    }
    state_.time += dt;
    const Eigen::Matrix3d R1 = state_.q_WB.toRotationMatrix();
    state_.p_WB = com_W - R1 * p_BCom_;
    state_.v_WB_W = v_com_W - state_.w_WB_W.cross(R1 * p_BCom_);
    // Joint angles from the feet (IK), velocities by difference.
    for (int i = 0; i < 4; ++i) {
      const Eigen::Vector3d p_B = R1.transpose() * (foot_W_[i] - state_.p_WB);
      model::LegJointVector q_leg;
      const model::IkStatus st =
          model::InverseKinematics(robot, i, p_B, state_.q.segment<3>(3 * i), &q_leg);
      (void)st;
      state_.qd.segment<3>(3 * i) = (q_leg - state_.q.segment<3>(3 * i)) / dt;
      state_.q.segment<3>(3 * i) = q_leg;
    }
    UpdateContacts();
  }

  double roll() const { return Rpy().x(); }
  double pitch() const { return Rpy().y(); }
  Eigen::Vector3d Rpy() const {
    const Eigen::Matrix3d R = state_.q_WB.toRotationMatrix();
    return {std::atan2(R(2, 1), R(2, 2)), std::asin(-R(2, 0)), std::atan2(R(1, 0), R(0, 0))};
  }

 private:
  void UpdateContacts() {
    const auto& robot = A1();
    for (int i = 0; i < 4; ++i)
      state_.contact[i] = foot_W_[i].z() <= robot.leg(i).foot_radius + 2e-3;
  }
  double mass_ = 13.0;
  Eigen::Matrix3d inertia_B_ = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p_BCom_ = Eigen::Vector3d::Zero();
  std::array<Eigen::Vector3d, 4> foot_W_{};
  std::array<bool, 4> pinned_{};
  RobotStateSample state_;
};

}  // namespace quadmpc::control::testing
