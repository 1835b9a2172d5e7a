// The bridge's safety layer: the last check between the controller's JointCommand and
// the motors (DESIGN.md §6). Per command (Accept):
// - non-finite values or negative gains: the command is dropped (kRejected*), the one
//   before stays in force until it goes stale;
// - q_des beyond the joint's URDF range, |qd_des| beyond its velocity, |tau_ff| beyond its
//   effort limit, kp / kd beyond the motor's bound: clamped (kClamped), counted per kind.
// Per tick (Output), the command the robot gets:
// - damping (kp 0, kd damping_kd, τ 0) before the first command (kWaiting), when no
//   command came for staleness_timeout (kStale, a stale trip), and while an e-stop is
//   latched (kEStop; SetEStop(false) clears it, then control restarts with the next
//   command);
// - when control begins (first command, after stale or e-stop) a soft start: over
//   soft_start_time the gains and feed-forward ramp linearly from damping to the command
//   (kSoftStart), then the command itself (kActive).
// Time `now` is any monotonic clock in seconds. No allocation after construction; not
// thread-safe (one thread calls all of it).
#pragma once

#include <cstdint>
#include <string_view>

#include "bridge/core/joint_targets.h"
#include "bridge/core/safety_settings.h"

namespace quadmpc::bridge {

enum class SafetyMode {
  kWaiting,    ///< No command since start (or since an e-stop was cleared): damping.
  kSoftStart,  ///< Commands pass, gains ramping in.
  kActive,     ///< Commands pass (clamped).
  kStale,      ///< No command within staleness_timeout: damping.
  kEStop,      ///< E-stop latched: damping until cleared.
};
std::string_view ToString(SafetyMode mode);

enum class CommandVerdict {
  kAccepted,              ///< Within every limit; in force from now.
  kClamped,               ///< In force from now with one or more values clamped.
  kRejectedNonFinite,     ///< A NaN or Inf: dropped, counted.
  kRejectedNegativeGain,  ///< kp or kd < 0: dropped, counted.
};
std::string_view ToString(CommandVerdict verdict);

struct SafetyCounters {
  std::uint64_t commands_received = 0;
  std::uint64_t commands_rejected = 0;  ///< non-finite or negative gain
  std::uint64_t commands_clamped = 0;   ///< with at least one value clamped
  std::uint64_t position_clamps = 0;    ///< commands with a q_des clamped
  std::uint64_t torque_clamps = 0;      ///< commands with a tau_ff clamped
  std::uint64_t velocity_clamps = 0;    ///< commands with a qd_des clamped
  std::uint64_t gain_clamps = 0;        ///< commands with a kp or kd clamped
  std::uint32_t stale_trips = 0;
  std::uint32_t estop_engagements = 0;
  std::uint32_t soft_starts = 0;
  std::uint32_t quick_resumes = 0;  ///< stale trips ended within quick_resume_within: no ramp
};

class SafetyLayer {
 public:
  /// Throws std::invalid_argument with Validate()'s messages for bad settings.
  explicit SafetyLayer(const SafetySettings& settings);

  /// A fresh command at `now` [s]: checked, clamped, in force unless rejected.
  [[nodiscard]] CommandVerdict Accept(const JointTargets& command, double now);
  /// engaged: latch damping now (counted once per engagement); false: clear the latch.
  void SetEStop(bool engaged);
  /// Writes the command the robot gets at `now` into *out; returns the mode it is in.
  SafetyMode Output(double now, JointTargets* out);

  SafetyMode mode() const { return mode_; }
  /// Share of the commanded gains in force, 0..1 (1 when active, 0 when damping).
  double soft_start_fraction() const { return fraction_; }
  const SafetyCounters& counters() const { return counters_; }
  const SafetySettings& settings() const { return settings_; }
  /// The damping command: kp 0, kd damping_kd, everything else 0.
  JointTargets Damping() const;

 private:
  /// Clamps command_ to the limits and counts what it clamped; returns whether any.
  bool ClampCommand();

  SafetySettings settings_;
  SafetyCounters counters_;
  JointTargets command_;  // the command in force (clamped)
  SafetyMode mode_ = SafetyMode::kWaiting;
  double last_command_time_ = 0.0;
  double soft_start_begin_ = 0.0;
  double fraction_ = 0.0;
};

}  // namespace quadmpc::bridge
