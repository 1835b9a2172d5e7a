// The border of the state stream (DESIGN.md §6): every sample is checked before the
// controller steps on it, and one bad sample can neither freeze, disable nor flip the
// robot.
//
// - Every field is checked for finiteness, and the state for plausibility: CheckState's
//   bounds (quaternion, joints, speeds) plus position, torque, foot force and IMU bounds.
// - Time and seq must move forward by a bounded step from the last *accepted* sample:
//   a forward jump beyond max_time_jump / max_seq_jump is rejected, so one sample with
//   stamp +1000 s or seq 2^64 - 11 cannot become the new normal. A real gap (samples
//   lost) is told apart by what follows: when the next sample continues the rejected one
//   (seq + 1, a bounded step in time), the stream goes on from there.
// - A rejected sample is held over: the caller answers it with the last good command
//   (kHold). Only after max_held_samples rejections in a row is it a fault (kDamp).
// - Reset() (a new sim session, or the stream went stale) lets the next plausible sample
//   anchor time and seq again, so a bad anchor heals within a stale timeout.
// Counters per reason; no allocation; not thread-safe.
#pragma once

#include <array>
#include <cstdint>
#include <string_view>

#include "service/control/controller_settings.h"
#include "service/control/robot_state.h"
#include "service/model/robot_description.h"

namespace quadmpc::control {

/// Why the gate rejected a sample.
enum class Rejection : std::uint8_t {
  kNone,             ///< Accepted.
  kNonFinite,        ///< A NaN or Inf in any field.
  kBadQuaternion,    ///< | |q_WB| − 1 | beyond the tolerance.
  kJointOutOfRange,  ///< A joint angle beyond its URDF limits + margin.
  kJointSpeed,       ///< |qd| beyond max_joint_speed.
  kBaseSpeed,        ///< |v| or |ω| beyond the bounds.
  kPosition,         ///< The trunk outside the plausible volume.
  kTorque,           ///< |τ| beyond max_torque.
  kFootForce,        ///< A foot force outside [min_foot_force, max_foot_force].
  kImu,              ///< |gyro| or |accel| beyond the bounds.
  kTimeBackwards,    ///< stamp <= the last accepted stamp.
  kTimeJump,         ///< stamp more than max_time_jump after the last accepted one.
  kSeqJump,          ///< seq not after, or more than max_seq_jump after, the last accepted.
  kStuckSensor,      ///< The IMU repeats bit-identical readings (sensor source only).
};
inline constexpr int kNumRejections = 14;
std::string_view ToString(Rejection rejection);

/// Bounds of the gate beyond StateCheckSettings. Defaults for the A1 in the sim or on
/// the ground; every one generous, to catch broken data, not to judge motion.
struct StateGateSettings {
  double max_time_jump = 0.5;        ///< s of sim time between accepted samples, > 0.
  std::uint64_t max_seq_jump = 250;  ///< samples between accepted samples (0.5 s at 500 Hz), >= 1.
  int max_held_samples = 25;         ///< rejections in a row answered with the last command, >= 1.
  double max_horizontal_position = 1e4;  ///< |x|, |y| of the trunk, m.
  double min_height = -1.0;              ///< trunk z, m (below the ground plane: broken data).
  double max_height = 5.0;               ///< trunk z, m.
  double max_torque = 100.0;             ///< |τ| measured, N·m (the A1's motors: 33.5).
  double min_foot_force = -50.0;         ///< N (sensors read a little below zero).
  double max_foot_force = 2000.0;        ///< N (15 × the A1's weight).
  double max_gyro = 40.0;                ///< |imu gyro|, |ω_body|, rad/s.
  double max_accel = 300.0;              ///< |imu accel|, m/s² (30 g).
  /// The IMU (gyro, accel and orientation) bit-identical this many samples in a row is a
  /// stuck sensor; 0 = not checked (a simulator's perfect IMU can repeat itself at rest;
  /// a real one never does: it has noise).
  int stuck_imu_samples = 0;
};

class StateGate {
 public:
  enum class Verdict {
    kAccept,  ///< Step the controller on it.
    kHold,    ///< Rejected: answer with the last good command.
    kDamp,    ///< Rejected max_held_samples times in a row: damp.
  };

  StateGate(const StateGateSettings& settings, const StateCheckSettings& check,
            const model::RobotDescription& robot);

  Verdict Check(const RobotStateSample& s);
  /// The next plausible sample anchors time and seq (a new session, or after a gap).
  void Reset() { have_anchor_ = false; }

  /// The reason of the latest rejection; kNone once a sample is accepted again.
  Rejection current() const { return current_; }
  /// Rejections per reason (indexed by Rejection), and in total.
  const std::array<std::uint64_t, kNumRejections>& counts() const { return counts_; }
  std::uint64_t total() const { return total_; }
  /// Rejections in a row now.
  int held() const { return held_; }

 private:
  Rejection Plausibility(const RobotStateSample& s) const;
  Rejection Ordering(const RobotStateSample& s) const;
  /// `s` continues the sample rejected just before it for its ordering.
  bool ContinuesCandidate(const RobotStateSample& s) const;
  /// Counts the samples in a row with the IMU of the one before; true once it is stuck.
  bool ImuStuck(const RobotStateSample& s);

  StateGateSettings settings_;
  StateCheckSettings check_;
  const model::RobotDescription& robot_;
  bool have_anchor_ = false;
  double last_time_ = 0.0;
  std::uint64_t last_seq_ = 0;
  bool have_candidate_ = false;  ///< the last sample was rejected for its ordering only
  double candidate_time_ = 0.0;
  std::uint64_t candidate_seq_ = 0;
  int held_ = 0;
  int imu_repeats_ = 0;
  Eigen::Vector3d last_gyro_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d last_accel_ = Eigen::Vector3d::Zero();
  Eigen::Quaterniond last_q_ = Eigen::Quaterniond::Identity();
  Rejection current_ = Rejection::kNone;
  std::array<std::uint64_t, kNumRejections> counts_{};
  std::uint64_t total_ = 0;
};

}  // namespace quadmpc::control
