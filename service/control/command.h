// The operator's command to the controller (the core form of GaitCommand) and its
// clamping to the configured limits (DESIGN.md §6: clamped and reported, never applied raw).
#pragma once

#include <cstdint>
#include <string_view>

#include "service/control/controller_settings.h"
#include "service/gait/gait_pattern.h"

namespace quadmpc::control {

/// What the operator asks for (GaitCommand.mode).
enum class RequestedMode : std::uint8_t {
  kPassive,     ///< Motors off (zero torque, zero gains).
  kStand,       ///< Stand up if needed, then stand still (stand gait, MPC balancing).
  kLocomotion,  ///< Stand up if needed, then walk with `gait` at the commanded velocity.
  kSit,         ///< Stop, sit down, then passive.
  kDamp,        ///< Joint damping only.
};
std::string_view ToString(RequestedMode mode);

struct LocomotionCommand {
  RequestedMode mode = RequestedMode::kPassive;
  gait::GaitType gait = gait::GaitType::kTrot;  ///< Used in kLocomotion.
  double vx = 0.0;                              ///< Forward velocity, heading frame, m/s.
  double vy = 0.0;                              ///< Leftward velocity, heading frame, m/s.
  double yaw_rate = 0.0;                        ///< About world z, rad/s.
  double height = 0.28;                         ///< Body height above ground, m.
  double step_height = 0.0;                     ///< Swing apex, m; <= 0 = the settings' default.
  double period = 0.0;  ///< Gait period, s; <= 0 = the settings' default for the gait.
};

/// Bits of what ClampCommand changed.
enum ClampFlag : std::uint32_t {
  kClampVx = 1u << 0,
  kClampVy = 1u << 1,
  kClampYawRate = 1u << 2,
  kClampHeight = 1u << 3,
  kClampStepHeight = 1u << 4,
  kClampPeriod = 1u << 5,
  kClampNonFinite = 1u << 6,  ///< A field was NaN/Inf and was replaced (by 0 or the default).
};

/// Clamps `in` to `limits` into *out; returns the ClampFlag bits of what changed (0 =
/// applied as given). Step height and period <= 0 are replaced by the defaults first
/// (not a clamp). No allocation.
std::uint32_t ClampCommand(const LocomotionCommand& in, const ControllerSettings& settings,
                           LocomotionCommand* out);

}  // namespace quadmpc::control
