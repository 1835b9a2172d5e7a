// The plain structs the bridge core works on, free of DDS and of any robot's wire format:
// what the controller commands (JointTargets, our JointCommand's fields) and what the
// robot senses (RobotSensors, our SensorState's fields). Joint order ours: FR, FL, RR, RL
// × hip, thigh, calf (service/model/leg_index.h).
#pragma once

#include <array>

namespace quadmpc::bridge {

inline constexpr int kNumJoints = 12;
using JointArray = std::array<double, kNumJoints>;

/// One motor command per joint: τ = tau_ff + kp (q_des − q) + kd (qd_des − qd).
struct JointTargets {
  JointArray tau_ff{};  ///< N·m
  JointArray q_des{};   ///< rad
  JointArray qd_des{};  ///< rad/s
  JointArray kp{};      ///< N·m/rad, >= 0
  JointArray kd{};      ///< N·m·s/rad, >= 0
};

/// One robot state sample, SI units, body frame for the IMU.
struct RobotSensors {
  std::array<double, 4> imu_orientation{1.0, 0.0, 0.0, 0.0};  ///< w, x, y, z
  std::array<double, 3> imu_gyro{};                           ///< rad/s
  std::array<double, 3> imu_accel{};                          ///< m/s², specific force
  JointArray q{};                                             ///< rad
  JointArray qd{};                                            ///< rad/s
  JointArray tau_est{};                                       ///< N·m
  std::array<double, 4> foot_force_raw{};                     ///< raw sensor counts
};

}  // namespace quadmpc::bridge
