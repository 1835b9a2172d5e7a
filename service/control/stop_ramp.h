// Slowing to a stand when the commanding operator falls silent (the dead-man, DESIGN.md
// §6): the commanded velocities ramp to zero at bounded decelerations, then locomotion
// becomes stand. Not damp: the robot stays up, ready for the next operator.
#pragma once

#include "service/control/command.h"

namespace quadmpc::control {

struct StopRampSettings {
  double linear_deceleration = 1.0;  ///< m/s², how fast vx and vy ramp to 0, > 0.
  double yaw_deceleration = 2.0;     ///< rad/s², how fast yaw_rate ramps to 0, > 0.
};

/// Steps *command one tick of `dt` s toward standing: vx, vy and yaw_rate move toward 0
/// by at most deceleration·dt; once all three are 0 a locomotion command becomes stand.
/// Passive, damp, sit and stand commands are left as they are. Returns true when the
/// command no longer moves the robot. dt <= 0 or non-finite: no step.
bool StepTowardStand(const StopRampSettings& settings, double dt, LocomotionCommand* command);

}  // namespace quadmpc::control
