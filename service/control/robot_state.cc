#include "service/control/robot_state.h"

#include <cmath>

namespace quadmpc::control {

void ToStateSample(const estimation::SensorSample& s, const estimation::StateEstimate& e,
                   const std::array<double, 4>& foot_force, bool estimated, RobotStateSample* out) {
  out->seq = s.seq;
  out->time = s.time;
  out->p_WB = e.p_WB;
  out->v_WB_W = e.v_WB_W;
  // Unnormalised before the estimator: the border checks the IMU's quaternion as it came.
  out->q_WB = estimated ? e.q_WB : s.imu_orientation;
  out->w_WB_B = s.imu_gyro;
  out->w_WB_W = estimated ? e.w_WB_W : Eigen::Vector3d(out->q_WB.normalized() * s.imu_gyro);
  out->q = s.q;
  out->qd = s.qd;
  out->tau = s.tau;
  out->contact = e.contact;
  out->contact_age = e.contact_age;
  out->foot_force = foot_force;
  out->imu_gyro = s.imu_gyro;
  out->imu_accel = s.imu_accel;
}

std::string_view ToString(StateFault fault) {
  switch (fault) {
    case StateFault::kNone:
      return "none";
    case StateFault::kNonFinite:
      return "non_finite";
    case StateFault::kBadQuaternion:
      return "bad_quaternion";
    case StateFault::kJointOutOfRange:
      return "joint_out_of_range";
    case StateFault::kJointSpeed:
      return "joint_speed";
    case StateFault::kBaseSpeed:
      return "base_speed";
    case StateFault::kTimeNotIncreasing:
      return "time_not_increasing";
    case StateFault::kTilt:
      return "tilt";
  }
  return "unknown";
}

StateFault CheckState(const RobotStateSample& s, const StateCheckSettings& c,
                      const model::RobotDescription& robot) {
  if (!std::isfinite(s.time) || !s.p_WB.allFinite() || !s.q_WB.coeffs().allFinite() ||
      !s.v_WB_W.allFinite() || !s.w_WB_W.allFinite() || !s.q.allFinite() || !s.qd.allFinite()) {
    return StateFault::kNonFinite;
  }
  if (std::abs(s.q_WB.norm() - 1.0) > c.quaternion_norm_tolerance)
    return StateFault::kBadQuaternion;
  for (int j = 0; j < model::kNumJoints; ++j) {
    if (s.q[j] < robot.lower_limits()[j] - c.joint_limit_margin ||
        s.q[j] > robot.upper_limits()[j] + c.joint_limit_margin) {
      return StateFault::kJointOutOfRange;
    }
  }
  if (s.qd.cwiseAbs().maxCoeff() > c.max_joint_speed) return StateFault::kJointSpeed;
  if (s.v_WB_W.norm() > c.max_speed || s.w_WB_W.norm() > c.max_angular_rate) {
    return StateFault::kBaseSpeed;
  }
  return StateFault::kNone;
}

}  // namespace quadmpc::control
