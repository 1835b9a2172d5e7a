// The measured state the controller steps on (the core form of RobotState), and its
// plausibility check (DESIGN.md §6: non-finite or implausible measurements are rejected
// with a counted reason).
#pragma once

#include <array>
#include <cstdint>
#include <string_view>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "service/control/controller_settings.h"
#include "service/estimation/sensor_sample.h"
#include "service/estimation/state_estimator.h"
#include "service/model/robot_description.h"

namespace quadmpc::control {

struct RobotStateSample {
  std::uint64_t seq = 0;                                     ///< Sample counter, +1 per sample.
  double time = 0.0;                                         ///< Sim clock, s.
  Eigen::Vector3d p_WB = Eigen::Vector3d::Zero();            ///< Trunk origin, world, m.
  Eigen::Quaterniond q_WB = Eigen::Quaterniond::Identity();  ///< Trunk orientation (w, x, y, z).
  Eigen::Vector3d v_WB_W = Eigen::Vector3d::Zero();          ///< Trunk origin velocity, world, m/s.
  Eigen::Vector3d w_WB_W = Eigen::Vector3d::Zero();          ///< Angular velocity, world, rad/s.
  model::JointVector q = model::JointVector::Zero();   ///< Joint angles, index 3·leg + role, rad.
  model::JointVector qd = model::JointVector::Zero();  ///< Joint velocities, rad/s.
  std::array<bool, 4> contact{false, false, false, false};  ///< Foot contact flags FR, FL, RR, RL.
  /// How long before `time` the contact flags were true, s, >= 0 (the sensors' delay;
  /// 0 for the simulator's ground truth).
  double contact_age = 0.0;
  // Measured but not stepped on: checked at the border (StateGate) all the same.
  Eigen::Vector3d w_WB_B = Eigen::Vector3d::Zero();      ///< Angular velocity, body, rad/s.
  model::JointVector tau = model::JointVector::Zero();   ///< Joint torques as applied, N·m.
  std::array<double, 4> foot_force{0.0, 0.0, 0.0, 0.0};  ///< Foot normal forces, N.
  Eigen::Vector3d imu_gyro = Eigen::Vector3d::Zero();    ///< Body, rad/s.
  Eigen::Vector3d imu_accel = Eigen::Vector3d::Zero();   ///< Body, specific force, m/s².
};

/// Why a sample was rejected.
enum class StateFault : std::uint8_t {
  kNone,               ///< Plausible.
  kNonFinite,          ///< A NaN or Inf anywhere.
  kBadQuaternion,      ///< | |q_WB| − 1 | beyond the tolerance.
  kJointOutOfRange,    ///< A joint angle beyond its URDF limits + margin.
  kJointSpeed,         ///< |qd| beyond max_joint_speed.
  kBaseSpeed,          ///< |v| or |ω| beyond the bounds.
  kTimeNotIncreasing,  ///< time <= the previous accepted sample's (ignored, not a fault).
  kTilt,               ///< Roll or pitch beyond max_tilt while walking (fallen).
};
inline constexpr int kNumStateFaults = 8;
std::string_view ToString(StateFault fault);

/// The sample the controller steps on with the sensor source: joints, torques and IMU
/// from `s`, the trunk's pose, twist and contacts from `e`, the calibrated foot forces
/// `foot_force` (N). Before the estimator has taken `s` (for the border check), pass the
/// previous estimate: the orientation and rates are then still `s`'s own. No allocation.
void ToStateSample(const estimation::SensorSample& s, const estimation::StateEstimate& e,
                   const std::array<double, 4>& foot_force, bool estimated, RobotStateSample* out);

/// Checks a sample against the bounds; no allocation.
StateFault CheckState(const RobotStateSample& s, const StateCheckSettings& settings,
                      const model::RobotDescription& robot);

}  // namespace quadmpc::control
