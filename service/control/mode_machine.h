// The controller's modes and the rules between them.
//
//   passive ──stand/locomotion──▶ stand-up ──(posture.stand_up_duration)──▶ locomotion
//   locomotion ──sit──▶ sit-down: stopping (stand gait, velocity to 0) ──stopped──▶
//       sit posture (interpolating to the sitting pose) ──(posture.sit_down_duration)──▶ passive
//   stand-up ──sit──▶ sit posture;  sit-down stopping ──stand/locomotion──▶ locomotion;
//   sit posture ──stand/locomotion──▶ stand-up
//   any mode ──passive──▶ passive;  any mode ──damp, a rejected sample, stale input──▶ damp
//   damp ──stand/locomotion, after kFaultHoldTime of valid samples──▶ stand-up
//
// The machine keeps only the mode, when it began and since when samples have been valid;
// what each mode commands (postures, the gait, the MPC) is the LocomotionController's.
// A transition that needs a new posture returns which one (PostureStart), so the
// controller can take the pose it starts from. Allocation-free; not thread-safe.
#pragma once

#include <cstdint>
#include <string_view>

#include "service/control/command.h"

namespace quadmpc::control {

enum class ControllerMode : std::uint8_t {
  kPassive,     ///< Zero torque, zero gains.
  kStandUp,     ///< Interpolating to the standing pose.
  kLocomotion,  ///< Standing or walking under MPC forces.
  kSitDown,     ///< Stopping, then interpolating to the sitting pose.
  kDamp,        ///< kd only (fault, stale input, or commanded).
};
std::string_view ToString(ControllerMode mode);

/// The posture a transition starts interpolating to, from the pose at that instant.
enum class PostureStart : std::uint8_t { kNone, kStanding, kSitting };

class ModeMachine {
 public:
  /// Minimum time of valid samples in damp before a stand command is obeyed, s.
  static constexpr double kFaultHoldTime = 0.5;

  ControllerMode mode() const { return mode_; }
  /// In sit-down: interpolating to the sitting pose (false: still stopping).
  bool sit_posture() const { return sit_posture_; }
  /// Time since the mode (or the sit posture) began, s.
  double TimeInMode(double t) const { return t - mode_start_time_; }
  /// Standing or walking, or stopping to sit: the trunk is expected level.
  bool UprightExpected() const {
    return mode_ == ControllerMode::kLocomotion ||
           (mode_ == ControllerMode::kSitDown && !sit_posture_);
  }

  /// Back to passive, as at construction.
  void Reset() { *this = ModeMachine{}; }
  /// The operator's requested mode at time t (a valid sample's time).
  [[nodiscard]] PostureStart Request(RequestedMode requested, double t);
  /// A rejected sample or stale input: damp. Valid samples count from t (kept if t is not
  /// finite, i.e. unknown).
  void Fault(double t);
  /// Stand-up has run its course at time t: locomotion.
  void StandUpFinished(double t);
  /// Sit-down has stopped the robot at time t: the sit posture begins.
  void SitStopped(double t);
  /// The sit posture is reached: passive.
  void SitFinished();

 private:
  void Enter(ControllerMode mode, double t);

  ControllerMode mode_ = ControllerMode::kPassive;
  bool sit_posture_ = false;
  double mode_start_time_ = 0.0;
  double valid_since_ = 0.0;
};

}  // namespace quadmpc::control
