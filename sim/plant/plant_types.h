// Plain data exchanged with the Simbody A1 plant: the motor command (the A1 motor-driver
// form), the sample the plant reports after each advance, pushes and start poses.
//
// Joint order everywhere: leg FR, FL, RR, RL (index 0..3, Unitree's order), per leg
// hip (abduction, axis x), thigh (axis y), calf (axis y): joint index = 3 * leg + j.
// Frames: W = world (z up, ground plane z = 0), B = trunk link frame (x forward, y left,
// z up). Quaternions are (w, x, y, z). SI units throughout.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <cstdint>
#include <string_view>

#include "service/model/leg_index.h"

namespace quadmpc::sim {

// Indexing and URDF names come from the shared robot description (service/model/leg_index.h).
inline constexpr int kNumLegs = model::kNumLegs;
inline constexpr int kNumJoints = model::kNumJoints;
inline constexpr int kJointsPerLeg = model::kJointsPerLeg;

using JointVector = Eigen::Matrix<double, kNumJoints, 1>;

/// One motor command per joint, applied by the plant's motor model every physics step:
///   tau = clamp(tau_ff + kp (q_des - q) + kd (qd_des - qd), -effort_limit, +effort_limit).
struct MotorCommand {
  JointVector tau_ff = JointVector::Zero();  ///< feed-forward torque [N m]
  JointVector q_des = JointVector::Zero();   ///< desired joint position [rad]
  JointVector qd_des = JointVector::Zero();  ///< desired joint velocity [rad/s]
  JointVector kp = JointVector::Zero();      ///< position gain [N m / rad], >= 0
  JointVector kd = JointVector::Zero();      ///< velocity gain [N m s / rad], >= 0
};

/// Outcome of A1Plant::SetCommand.
enum class CommandStatus {
  kAccepted,              ///< valid; the motors use it from the next physics step on
  kRejectedNonFinite,     ///< a NaN or Inf anywhere; not applied, counted
  kRejectedNegativeGain,  ///< kp or kd < 0; not applied, counted
  kRejectedOutOfRange,  ///< a gain, q_des or qd_des beyond the configured bound; not applied, counted
};
std::string_view ToString(CommandStatus status);

/// What the motors are doing.
enum class MotorMode {
  kCommanded,  ///< following the last accepted command
  kDamping,  ///< watchdog: no fresh command for PlantSettings::watchdog_timeout, tau = -kd_damp qd
};
std::string_view ToString(MotorMode mode);

/// Start poses.
enum class StartPose {
  kStanding,  ///< feet on the ground, joints at kStandJointPose, trunk level
  kLying,     ///< trunk on the ground, legs folded (the A1's power-on pose, kLyingJointPose)
};
std::string_view ToString(StartPose pose);

/// Stand pose per leg (hip, thigh, calf) [rad]; trunk height about 0.30 m.
inline constexpr std::array<double, kJointsPerLeg> kStandJointPose = {0.0, 0.8, -1.6};
/// Power-on (lying) pose per leg (hip outward, thigh, calf) [rad]: calves folded against
/// the thighs and the hips splayed, so the feet sit beside the trunk and the belly rests on
/// the ground (with the legs straight under the body the folded feet would be 5 cm lower
/// than the belly). Right legs negate the hip angle (JointPoseFromLeg).
inline constexpr std::array<double, kJointsPerLeg> kLyingJointPose = {0.6, 1.2, -2.65};

/// An external force on the trunk, world frame, applied at the trunk link origin while
/// start_time <= t < start_time + duration.
struct Push {
  double start_time = 0.0;                            ///< [s] sim time
  double duration = 0.1;                              ///< [s], > 0
  Eigen::Vector3d force_W = Eigen::Vector3d::Zero();  ///< [N], world frame
};

/// A raised platform on the ground: a box over x_min <= x <= x_max (world), across every y,
/// its top face at z = height. The foot spheres touch its top, its two sides and its edges
/// (Hertz/Hunt-Crossley like the ground, same material; a toe that hits a side is pushed
/// back, not up); the trunk, knee and shoulder spheres pass through it. The feet's normal
/// force (PlantSample::foot_normal_force) includes the vertical part of its force.
/// A trotting robot stepping up touches down early, stepping down late.
struct Platform {
  double x_min = 0.0;   ///< [m], world
  double x_max = 0.0;   ///< [m], world, > x_min
  double height = 0.0;  ///< top above the ground [m], in [0, 0.1]; 0 = no platform
  bool enabled() const { return height > 0.0; }
};

/// What the plant reports after each Advance(): the state at the end of the last step.
struct PlantSample {
  double time = 0.0;             ///< sim time [s]
  std::uint64_t step_count = 0;  ///< physics steps taken since the last Reset
  // Trunk (base) link.
  Eigen::Vector3d p_WB = Eigen::Vector3d::Zero();               ///< position [m]
  Eigen::Quaterniond quat_WB = Eigen::Quaterniond::Identity();  ///< orientation R_WB
  Eigen::Vector3d v_WB_W = Eigen::Vector3d::Zero();  ///< linear velocity of the origin, world [m/s]
  Eigen::Vector3d w_WB_W = Eigen::Vector3d::Zero();  ///< angular velocity, world [rad/s]
  Eigen::Vector3d w_WB_B = Eigen::Vector3d::Zero();  ///< angular velocity, body [rad/s]
  // Joints.
  JointVector q = JointVector::Zero();   ///< position [rad]
  JointVector qd = JointVector::Zero();  ///< velocity [rad/s]
  JointVector tau =
      JointVector::Zero();  ///< motor torque applied in the last step, after clamping [N m]
  // IMU (at the imu_link, which coincides with the trunk frame on the A1).
  Eigen::Vector3d imu_gyro_B = Eigen::Vector3d::Zero();  ///< angular velocity, body [rad/s]
  Eigen::Vector3d imu_accel_B = Eigen::Vector3d::
      Zero();  ///< specific force a - g, body [m/s^2], mean over the last Advance(); +9.81 z at rest
  Eigen::Quaterniond imu_quat_WI = Eigen::Quaterniond::Identity();  ///< orientation R_WI
  // Contacts.
  std::array<bool, kNumLegs> foot_contact{};  ///< normal force > contact_force_threshold
  Eigen::Vector4d foot_normal_force = Eigen::Vector4d::
      Zero();  ///< ground normal force (+ the platform's vertical force) on each foot [N]
  std::array<Eigen::Vector3d, kNumLegs> p_WF{};  ///< foot sphere centres, world [m]
  std::array<Eigen::Vector3d, kNumLegs> p_WK{};  ///< knees (calf link origins), world [m]
  double body_normal_force = 0.0;  ///< ground normal force on trunk/knee/shoulder spheres [N]
  MotorMode motor_mode = MotorMode::kDamping;  ///< motor mode during the last step
};

/// Counters since construction (not reset by Reset()).
struct PlantCounters {
  std::uint64_t commands_accepted = 0;
  std::uint64_t commands_rejected = 0;  ///< all rejections, any reason
  std::uint64_t rejected_non_finite = 0;
  std::uint64_t rejected_negative_gain = 0;
  std::uint64_t rejected_out_of_range = 0;
  std::uint64_t watchdog_trips = 0;  ///< transitions kCommanded -> kDamping
};

}  // namespace quadmpc::sim
