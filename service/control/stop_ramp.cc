#include "service/control/stop_ramp.h"

#include <algorithm>
#include <cmath>

namespace quadmpc::control {
namespace {

double TowardZero(double v, double step) {
  if (!std::isfinite(v)) return 0.0;
  return v > 0.0 ? std::max(0.0, v - step) : std::min(0.0, v + step);
}

}  // namespace

bool StepTowardStand(const StopRampSettings& settings, double dt, LocomotionCommand* c) {
  if (c->mode != RequestedMode::kLocomotion) return true;
  if (std::isfinite(dt) && dt > 0.0) {
    c->vx = TowardZero(c->vx, settings.linear_deceleration * dt);
    c->vy = TowardZero(c->vy, settings.linear_deceleration * dt);
    c->yaw_rate = TowardZero(c->yaw_rate, settings.yaw_deceleration * dt);
  }
  if (c->vx != 0.0 || c->vy != 0.0 || c->yaw_rate != 0.0) return false;
  c->mode = RequestedMode::kStand;
  return true;
}

}  // namespace quadmpc::control
