#include "bridge/core/robot_clock.h"

#include <algorithm>

namespace quadmpc::bridge {

double RobotClock::ReceptionStep(double received_s) const {
  return std::clamp(received_s - last_received_, 1e-6, max_step_);
}

void RobotClock::JudgeRate(double tick_step_s, double received_s) {
  window_ticks_ += tick_step_s;
  const double window = received_s - window_start_;
  if (window < kRateWindowS) return;
  const double rate = window_ticks_ / window;
  const bool ok = rate >= 0.5 && rate <= 2.0;
  if (judged_ ? ok != tick_rate_ok_ : !ok) ++discontinuities_;
  tick_rate_ok_ = ok;
  judged_ = true;
  window_start_ = received_s;
  window_ticks_ = 0.0;
}

double RobotClock::Stamp(std::uint32_t tick_us, double received_s) {
  if (!started_) {
    started_ = true;
    last_tick_ = tick_us;
    last_stamp_ = static_cast<double>(tick_us) * 1e-6;
    last_received_ = received_s;
    window_start_ = received_s;
    return last_stamp_;
  }
  // Unsigned difference: a wrap of the 32-bit counter (every 71.6 min) is one more step.
  const double tick_step =
      static_cast<double>(static_cast<std::uint32_t>(tick_us - last_tick_)) * 1e-6;
  const bool plausible = tick_step > 0.0 && tick_step <= max_step_;
  if (plausible) {
    JudgeRate(tick_step, received_s);
  } else {
    ++discontinuities_;
  }
  const double step = plausible && tick_rate_ok_ ? tick_step : ReceptionStep(received_s);
  last_tick_ = tick_us;
  last_received_ = received_s;
  last_stamp_ += step;
  return last_stamp_;
}

}  // namespace quadmpc::bridge
