#include "bridge/core/safety_layer.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace quadmpc::bridge {
namespace {

bool AllFinite(const JointArray& values) {
  return std::all_of(values.begin(), values.end(), [](double v) { return std::isfinite(v); });
}

bool AnyNegative(const JointArray& values) {
  return std::any_of(values.begin(), values.end(), [](double v) { return v < 0.0; });
}

/// Clamps each value to [low[j], high[j]]; returns whether any changed.
bool ClampEach(JointArray* values, const JointArray& low, const JointArray& high) {
  bool clamped = false;
  for (int j = 0; j < kNumJoints; ++j) {
    const double v = std::clamp((*values)[j], low[j], high[j]);
    clamped = clamped || v != (*values)[j];
    (*values)[j] = v;
  }
  return clamped;
}

JointArray Filled(double value) {
  JointArray a;
  a.fill(value);
  return a;
}

JointArray Negated(const JointArray& values) {
  JointArray a;
  for (int j = 0; j < kNumJoints; ++j) a[j] = -values[j];
  return a;
}

}  // namespace

std::string_view ToString(SafetyMode mode) {
  switch (mode) {
    case SafetyMode::kWaiting:
      return "waiting";
    case SafetyMode::kSoftStart:
      return "soft-start";
    case SafetyMode::kActive:
      return "active";
    case SafetyMode::kStale:
      return "stale";
    case SafetyMode::kEStop:
      return "e-stop";
  }
  return "unknown";
}

std::string_view ToString(CommandVerdict verdict) {
  switch (verdict) {
    case CommandVerdict::kAccepted:
      return "accepted";
    case CommandVerdict::kClamped:
      return "clamped";
    case CommandVerdict::kRejectedNonFinite:
      return "rejected: non-finite value";
    case CommandVerdict::kRejectedNegativeGain:
      return "rejected: negative gain";
  }
  return "unknown";
}

SafetyLayer::SafetyLayer(const SafetySettings& settings) : settings_(settings) {
  const std::vector<std::string> errors = settings.Validate();
  if (!errors.empty()) {
    std::string text = "bridge safety settings:";
    for (const std::string& e : errors) text += " " + e + ";";
    throw std::invalid_argument(text);
  }
}

JointTargets SafetyLayer::Damping() const {
  JointTargets damping;
  damping.kd.fill(settings_.damping_kd);
  return damping;
}

bool SafetyLayer::ClampCommand() {
  const SafetySettings& s = settings_;
  const bool position = ClampEach(&command_.q_des, s.q_lower, s.q_upper);
  const bool velocity = ClampEach(&command_.qd_des, Negated(s.max_speed), s.max_speed);
  const bool torque = ClampEach(&command_.tau_ff, Negated(s.max_torque), s.max_torque);
  const bool kp = ClampEach(&command_.kp, Filled(0.0), Filled(s.max_kp));
  const bool kd = ClampEach(&command_.kd, Filled(0.0), Filled(s.max_kd));
  counters_.position_clamps += position;
  counters_.velocity_clamps += velocity;
  counters_.torque_clamps += torque;
  counters_.gain_clamps += kp || kd;
  return position || velocity || torque || kp || kd;
}

CommandVerdict SafetyLayer::Accept(const JointTargets& command, double now) {
  ++counters_.commands_received;
  if (!AllFinite(command.tau_ff) || !AllFinite(command.q_des) || !AllFinite(command.qd_des) ||
      !AllFinite(command.kp) || !AllFinite(command.kd)) {
    ++counters_.commands_rejected;
    return CommandVerdict::kRejectedNonFinite;
  }
  if (AnyNegative(command.kp) || AnyNegative(command.kd)) {
    ++counters_.commands_rejected;
    return CommandVerdict::kRejectedNegativeGain;
  }
  command_ = command;
  const bool clamped = ClampCommand();
  counters_.commands_clamped += clamped;
  const bool controlling = mode_ == SafetyMode::kSoftStart || mode_ == SafetyMode::kActive;
  if (controlling && now - last_command_time_ > settings_.staleness_timeout) {
    ++counters_.stale_trips;  // went stale between two Output() calls
    mode_ = SafetyMode::kStale;
  }
  const bool quick =
      mode_ == SafetyMode::kStale && now - last_command_time_ <= settings_.quick_resume_within;
  last_command_time_ = now;
  if (quick) {
    // A short gap: control goes on where its ramp was (soft_start_begin_ unchanged).
    mode_ = SafetyMode::kSoftStart;
    ++counters_.quick_resumes;
  } else if (mode_ == SafetyMode::kWaiting || mode_ == SafetyMode::kStale) {
    mode_ = SafetyMode::kSoftStart;
    soft_start_begin_ = now;
    ++counters_.soft_starts;
  }
  return clamped ? CommandVerdict::kClamped : CommandVerdict::kAccepted;
}

void SafetyLayer::SetEStop(bool engaged) {
  if (engaged && mode_ != SafetyMode::kEStop) {
    ++counters_.estop_engagements;
    mode_ = SafetyMode::kEStop;
  } else if (!engaged && mode_ == SafetyMode::kEStop) {
    mode_ = SafetyMode::kWaiting;  // control restarts (soft) with the next command
  }
}

SafetyMode SafetyLayer::Output(double now, JointTargets* out) {
  const bool controlling = mode_ == SafetyMode::kSoftStart || mode_ == SafetyMode::kActive;
  if (controlling && now - last_command_time_ > settings_.staleness_timeout) {
    ++counters_.stale_trips;
    mode_ = SafetyMode::kStale;
  }
  if (mode_ != SafetyMode::kSoftStart && mode_ != SafetyMode::kActive) {
    fraction_ = 0.0;
    *out = Damping();
    return mode_;
  }
  const double ramp = settings_.soft_start_time;
  fraction_ = ramp > 0.0 ? std::clamp((now - soft_start_begin_) / ramp, 0.0, 1.0) : 1.0;
  mode_ = fraction_ < 1.0 ? SafetyMode::kSoftStart : SafetyMode::kActive;
  const double a = fraction_;
  for (int j = 0; j < kNumJoints; ++j) {
    out->q_des[j] = command_.q_des[j];
    out->qd_des[j] = a * command_.qd_des[j];
    out->tau_ff[j] = a * command_.tau_ff[j];
    out->kp[j] = a * command_.kp[j];
    out->kd[j] = a * command_.kd[j] + (1.0 - a) * settings_.damping_kd;
  }
  return mode_;
}

}  // namespace quadmpc::bridge
