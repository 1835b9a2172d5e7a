#include "clients/mission/mission_metrics.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "clients/common/msg_names.h"

namespace quadmpc::clients {
namespace {

constexpr double kRadToDeg = 180.0 / M_PI;

nlohmann::json Optional(const std::optional<double>& value) {
  return value ? nlohmann::json(*value) : nlohmann::json(nullptr);
}

nlohmann::json ToJson(const Distribution& d, bool with_max) {
  nlohmann::json out = {{"p50", Optional(d.p50)}, {"p99", Optional(d.p99)}, {"count", d.count}};
  if (with_max) out["max"] = Optional(d.max);
  return out;
}

bool Upright(msg::Mode mode) { return mode == msg::MODE_STAND || mode == msg::MODE_LOCOMOTION; }

}  // namespace

std::array<double, 3> RollPitchYaw(const std::array<double, 4>& q) {
  const double w = q[0], x = q[1], y = q[2], z = q[3];
  const double roll = std::atan2(2.0 * (w * x + y * z), 1.0 - 2.0 * (x * x + y * y));
  const double pitch = std::asin(std::clamp(2.0 * (w * y - z * x), -1.0, 1.0));
  const double yaw = std::atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z));
  return {roll, pitch, yaw};
}

std::array<double, 3> InHeadingFrame(const std::array<double, 4>& q_WB,
                                     const std::array<double, 3>& v_W) {
  const double yaw = RollPitchYaw(q_WB)[2];
  const double c = std::cos(yaw), s = std::sin(yaw);
  return {c * v_W[0] + s * v_W[1], -s * v_W[0] + c * v_W[1], v_W[2]};
}

std::optional<double> Percentile(std::vector<double> values, double p) {
  if (values.empty()) return std::nullopt;
  std::sort(values.begin(), values.end());
  const double rank = std::clamp(p, 0.0, 100.0) / 100.0 * (values.size() - 1);
  const std::size_t lo = static_cast<std::size_t>(std::floor(rank));
  const std::size_t hi = std::min(lo + 1, values.size() - 1);
  return values[lo] + (rank - lo) * (values[hi] - values[lo]);
}

Distribution DistributionOf(const std::vector<double>& values) {
  Distribution d;
  d.count = values.size();
  if (values.empty()) return d;
  d.p50 = Percentile(values, 50.0);
  d.p99 = Percentile(values, 99.0);
  d.max = *std::max_element(values.begin(), values.end());
  return d;
}

MissionMetrics::MissionMetrics(const MetricsSettings& settings) : settings_(settings) {}

double MissionMetrics::TargetHeight(const MissionCommand* command,
                                    const ControllerSnapshot* status) const {
  if (status != nullptr && status->body_height > 0.0) return status->body_height;
  if (command != nullptr && command->height > 0.0) return command->height;
  return settings_.default_height;
}

void MissionMetrics::AddState(const StateSample& s, const MissionCommand* command,
                              const ControllerSnapshot* status) {
  ++summary_.samples;
  const std::array<double, 2> xy = {s.position[0], s.position[1]};
  if (!have_first_) {
    have_first_ = true;
    first_t_ = s.t;
    first_xy_ = xy;
    last_xy_ = xy;
  }
  summary_.distance_m += std::hypot(xy[0] - last_xy_[0], xy[1] - last_xy_[1]);
  last_xy_ = xy;
  last_t_ = s.t;

  // Command changes and the "stood up" state.
  const int line = command != nullptr ? command->line : -1;
  if (line != command_line_) {
    command_line_ = line;
    change_t_ = s.t;
    if (command != nullptr) {
      Segment segment;
      segment.summary.command = *command;
      segment.summary.t_start = s.t;
      segments_.push_back(segment);
    }
  }
  const bool upright = command != nullptr && Upright(command->mode);
  if (upright && !upright_mode_) upright_since_ = s.t;
  if (!upright) stood_up_ = false;
  upright_mode_ = upright;

  const double height = s.position[2];
  const double target = TargetHeight(command, status);
  if (upright && !stood_up_) {
    const bool reported = status != nullptr && (status->state == msg::STATE_STANDING ||
                                                status->state == msg::STATE_LOCOMOTION);
    if (reported || height >= settings_.stood_up_fraction * target) {
      stood_up_ = true;
      summary_.stood_up = true;
      change_t_ = std::max(change_t_, s.t);
    } else if (s.t - upright_since_ > settings_.stand_up_timeout) {
      summary_.stand_up_failed = true;
    }
  }
  active_ = upright && stood_up_;
  if (!segments_.empty() && command != nullptr) segments_.back().summary.t_end = s.t;
  if (!active_) return;

  const auto rpy = RollPitchYaw(s.orientation);
  const double roll_deg = std::abs(rpy[0]) * kRadToDeg;
  const double pitch_deg = std::abs(rpy[1]) * kRadToDeg;
  summary_.max_roll_deg = std::max(summary_.max_roll_deg, roll_deg);
  summary_.max_pitch_deg = std::max(summary_.max_pitch_deg, pitch_deg);
  if (!summary_.fell) {
    char reason[96] = "";
    if (height < settings_.fall_height) {
      std::snprintf(reason, sizeof(reason), "height %.3f m < %.3f m", height,
                    settings_.fall_height);
    } else if (roll_deg > settings_.fall_tilt_deg) {
      std::snprintf(reason, sizeof(reason), "|roll| %.1f deg > %.1f deg", roll_deg,
                    settings_.fall_tilt_deg);
    } else if (pitch_deg > settings_.fall_tilt_deg) {
      std::snprintf(reason, sizeof(reason), "|pitch| %.1f deg > %.1f deg", pitch_deg,
                    settings_.fall_tilt_deg);
    }
    if (reason[0] != '\0') {
      summary_.fell = true;
      summary_.fell_at = s.t;
      summary_.fall_reason = reason;
    }
  }

  if (s.t - change_t_ < settings_.settling_time) return;
  Segment& segment = segments_.back();
  ++segment.summary.settled_samples;
  height_.Add(height, height - target);
  segment.height.Add(height, height - target);
  const auto v_H = InHeadingFrame(s.orientation, s.velocity_world);
  const double vx = v_H[0], vy = v_H[1];
  const bool moving = command->mode == msg::MODE_LOCOMOTION;
  segment.vx.Add(vx, vx - command->vx);
  segment.vy.Add(vy, vy - command->vy);
  segment.yaw_rate.Add(s.yaw_rate, s.yaw_rate - command->yaw_rate);
  if (moving) {
    vx_.Add(vx, vx - command->vx);
    vy_.Add(vy, vy - command->vy);
    yaw_rate_.Add(s.yaw_rate, s.yaw_rate - command->yaw_rate);
  }
}

MissionSummary MissionMetrics::Summarize() const {
  MissionSummary out = summary_;
  out.duration_s = have_first_ ? last_t_ - first_t_ : 0.0;
  out.displacement_m = std::hypot(last_xy_[0] - first_xy_[0], last_xy_[1] - first_xy_[1]);
  out.vx_rms_error = vx_.Rms();
  out.vy_rms_error = vy_.Rms();
  out.yaw_rate_rms_error = yaw_rate_.Rms();
  out.height_rms_error = height_.Rms();
  out.mpc_solve_ms = DistributionOf(solve_ms_);
  out.control_latency_ms = DistributionOf(latency_ms_);
  for (const Segment& segment : segments_) {
    SegmentSummary s = segment.summary;
    s.mean_vx = segment.vx.Mean();
    s.mean_vy = segment.vy.Mean();
    s.mean_yaw_rate = segment.yaw_rate.Mean();
    s.mean_height = segment.height.Mean();
    if (s.command.mode == msg::MODE_LOCOMOTION) {
      s.vx_rms_error = segment.vx.Rms();
      s.vy_rms_error = segment.vy.Rms();
      s.yaw_rate_rms_error = segment.yaw_rate.Rms();
    }
    out.segments.push_back(s);
  }
  return out;
}

nlohmann::json ToJson(const MissionSummary& s) {
  nlohmann::json segments = nlohmann::json::array();
  for (const SegmentSummary& g : s.segments) {
    segments.push_back({
        {"t_start", g.t_start},
        {"t_end", g.t_end},
        {"line", g.command.line},
        {"mode", ToString(g.command.mode)},
        {"gait", ToString(g.command.gait)},
        {"cmd_vx", g.command.vx},
        {"cmd_vy", g.command.vy},
        {"cmd_yaw_rate", g.command.yaw_rate},
        {"cmd_height", g.command.height},
        {"settled_samples", g.settled_samples},
        {"mean_vx", Optional(g.mean_vx)},
        {"mean_vy", Optional(g.mean_vy)},
        {"mean_yaw_rate", Optional(g.mean_yaw_rate)},
        {"mean_height", Optional(g.mean_height)},
        {"vx_rms_error", Optional(g.vx_rms_error)},
        {"vy_rms_error", Optional(g.vy_rms_error)},
        {"yaw_rate_rms_error", Optional(g.yaw_rate_rms_error)},
    });
  }
  return {
      {"fell", s.fell},
      {"fell_at", Optional(s.fell_at)},
      {"fall_reason", s.fall_reason},
      {"stood_up", s.stood_up},
      {"stand_up_failed", s.stand_up_failed},
      {"duration_s", s.duration_s},
      {"distance_m", s.distance_m},
      {"displacement_m", s.displacement_m},
      {"vx_rms_error", Optional(s.vx_rms_error)},
      {"vy_rms_error", Optional(s.vy_rms_error)},
      {"yaw_rate_rms_error", Optional(s.yaw_rate_rms_error)},
      {"height_rms_error", Optional(s.height_rms_error)},
      {"max_roll_deg", s.max_roll_deg},
      {"max_pitch_deg", s.max_pitch_deg},
      {"mpc_solve_ms", ToJson(s.mpc_solve_ms, true)},
      {"control_latency_ms", ToJson(s.control_latency_ms, true)},
      {"samples", s.samples},
      {"segments", segments},
  };
}

}  // namespace quadmpc::clients
