// The measured sensor state the estimator steps on (the core form of SensorState).
#pragma once

#include <array>
#include <cstdint>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "service/model/robot_description.h"

namespace quadmpc::estimation {

/// Gravity, m/s², along −z of the world: at rest the accelerometer reads +kGravity up.
inline constexpr double kGravity = 9.81;

struct SensorSample {
  std::uint64_t seq = 0;  ///< Sample counter.
  double time = 0.0;      ///< s, the sensing side's clock.
  Eigen::Quaterniond imu_orientation = Eigen::Quaterniond::Identity();  ///< AHRS, w x y z.
  Eigen::Vector3d imu_gyro = Eigen::Vector3d::Zero();                   ///< Body, rad/s.
  Eigen::Vector3d imu_accel = Eigen::Vector3d::Zero();       ///< Body, specific force, m/s².
  model::JointVector q = model::JointVector::Zero();         ///< rad, index 3·leg + role.
  model::JointVector qd = model::JointVector::Zero();        ///< rad/s.
  model::JointVector tau = model::JointVector::Zero();       ///< N·m, estimated.
  std::array<double, 4> foot_force_raw{0.0, 0.0, 0.0, 0.0};  ///< Sensor counts.
};

}  // namespace quadmpc::estimation
