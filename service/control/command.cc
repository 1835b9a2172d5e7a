#include "service/control/command.h"

#include <algorithm>
#include <cmath>

namespace quadmpc::control {

std::string_view ToString(RequestedMode mode) {
  switch (mode) {
    case RequestedMode::kPassive:
      return "passive";
    case RequestedMode::kStand:
      return "stand";
    case RequestedMode::kLocomotion:
      return "locomotion";
    case RequestedMode::kSit:
      return "sit";
    case RequestedMode::kDamp:
      return "damp";
  }
  return "unknown";
}

namespace {
// Clamps v to [lo, hi]; a non-finite v becomes `fallback`. Sets the flag bits.
double Clamp(double v, double lo, double hi, double fallback, std::uint32_t bit,
             std::uint32_t* flags) {
  if (!std::isfinite(v)) {
    *flags |= kClampNonFinite;
    return fallback;
  }
  if (v < lo || v > hi) {
    *flags |= bit;
    return std::clamp(v, lo, hi);
  }
  return v;
}
}  // namespace

std::uint32_t ClampCommand(const LocomotionCommand& in, const ControllerSettings& settings,
                           LocomotionCommand* out) {
  const LimitSettings& l = settings.limits;
  std::uint32_t flags = 0;
  *out = in;
  out->vx = Clamp(in.vx, -l.vx_max, l.vx_max, 0.0, kClampVx, &flags);
  out->vy = Clamp(in.vy, -l.vy_max, l.vy_max, 0.0, kClampVy, &flags);
  out->yaw_rate = Clamp(in.yaw_rate, -l.yaw_rate_max, l.yaw_rate_max, 0.0, kClampYawRate, &flags);
  out->height = Clamp(in.height, l.height_min, l.height_max, settings.posture.stand_height,
                      kClampHeight, &flags);
  const double step = std::isfinite(in.step_height) && in.step_height <= 0.0
                          ? settings.gait.step_height
                          : in.step_height;
  out->step_height = Clamp(step, l.step_height_min, l.step_height_max, settings.gait.step_height,
                           kClampStepHeight, &flags);
  const int g = static_cast<int>(in.gait);
  if (g < 0 || g >= gait::kNumGaitTypes) {
    out->gait = gait::GaitType::kStand;
    flags |= kClampNonFinite;
  }
  const double default_period = settings.gait.period[static_cast<int>(out->gait)];
  const double period = std::isfinite(in.period) && in.period <= 0.0 ? default_period : in.period;
  if (out->gait == gait::GaitType::kStand) {
    out->period = std::isfinite(period) && period > 0.0 ? period : default_period;
  } else {
    out->period = Clamp(period, l.period_min, l.period_max, default_period, kClampPeriod, &flags);
  }
  const int m = static_cast<int>(in.mode);
  if (m < 0 || m > static_cast<int>(RequestedMode::kDamp)) {
    out->mode = RequestedMode::kDamp;
    flags |= kClampNonFinite;
  }
  return flags;
}

}  // namespace quadmpc::control
