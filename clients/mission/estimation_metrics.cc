#include "clients/mission/estimation_metrics.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "clients/mission/mission_metrics.h"

namespace quadmpc::clients {
namespace {

constexpr double kRadToDeg = 180.0 / M_PI;

double Yaw(const std::array<double, 4>& q) { return RollPitchYaw(q)[2]; }

/// `angle` (rad) wrapped to [−π, π).
double Wrap(double angle) {
  const double wrapped = std::fmod(angle + M_PI, 2.0 * M_PI);
  return (wrapped < 0.0 ? wrapped + 2.0 * M_PI : wrapped) - M_PI;
}

template <std::size_t N>
bool Finite(const std::array<double, N>& a) {
  return std::all_of(a.begin(), a.end(), [](double v) { return std::isfinite(v); });
}

bool Finite(const BaseMotion& m) {
  return Finite(m.position) && Finite(m.orientation) && Finite(m.velocity_world);
}

/// The estimate's xy position at `p_est`, moved and turned so that its first sample lies
/// on the truth's first (position and yaw).
std::array<double, 2> AlignedXy(const EstimationSample& first, const std::array<double, 3>& p_est) {
  const double turn = Yaw(first.truth.orientation) - Yaw(first.estimate.orientation);
  const double c = std::cos(turn), s = std::sin(turn);
  const double dx = p_est[0] - first.estimate.position[0];
  const double dy = p_est[1] - first.estimate.position[1];
  return {first.truth.position[0] + c * dx - s * dy, first.truth.position[1] + s * dx + c * dy};
}

/// Matches one leg's touchdowns (sorted, s) within ±window into `out`.
void MatchTouchdowns(const std::vector<double>& truth, const std::vector<double>& believed,
                     double window, std::vector<double>* delays_ms, EstimationSummary* out) {
  std::size_t j = 0;
  for (double t_true : truth) {
    while (j < believed.size() && believed[j] < t_true - window) {
      ++out->false_contacts;  // too early for this true touchdown, too late for the last
      ++j;
    }
    if (j < believed.size() && believed[j] <= t_true + window) {
      delays_ms->push_back((believed[j] - t_true) * 1e3);
      ++j;
    } else {
      ++out->missed_contacts;
    }
  }
  out->false_contacts += believed.size() - j;
}

nlohmann::json Optional(const std::optional<double>& value) {
  return value ? nlohmann::json(*value) : nlohmann::json(nullptr);
}

}  // namespace

bool EstimationCounts(msg::ControllerState state) {
  return state == msg::STATE_STANDING_UP || state == msg::STATE_STANDING ||
         state == msg::STATE_LOCOMOTION;
}

std::optional<double> EstimationMetrics::Rms::Value() const {
  return n ? std::optional<double>(std::sqrt(sum_sq / n)) : std::nullopt;
}

EstimationMetrics::EstimationMetrics(const EstimationSettings& settings) : settings_(settings) {
  if (!(settings.contact_window_s > 0.0) || !std::isfinite(settings.contact_window_s)) {
    throw std::invalid_argument("contact_window_s must be finite and > 0 s, got " +
                                std::to_string(settings.contact_window_s));
  }
  if (!(settings.min_air_time_s >= 0.0) || !std::isfinite(settings.min_air_time_s)) {
    throw std::invalid_argument("min_air_time_s must be finite and >= 0 s, got " +
                                std::to_string(settings.min_air_time_s));
  }
  if (!(settings.min_walk_for_drift_m >= 0.0)) {
    throw std::invalid_argument("min_walk_for_drift_m must be >= 0 m, got " +
                                std::to_string(settings.min_walk_for_drift_m));
  }
}

void EstimationMetrics::Add(const EstimationSample& s) {
  if (!EstimationCounts(s.controller_state)) {
    have_previous_ = false;
    return;
  }
  if (!Finite(s.estimate) || !Finite(s.truth)) {
    ++summary_.nonfinite_samples;
    have_previous_ = false;
    return;
  }
  ++summary_.samples;
  const auto health = static_cast<std::size_t>(s.health);
  if (health < summary_.samples_by_health.size()) ++summary_.samples_by_health[health];
  summary_.source = s.source;
  summary_.health_at_end = s.health;
  summary_.estimator_resets = s.estimator_resets;

  const auto v_est = InHeadingFrame(s.estimate.orientation, s.estimate.velocity_world);
  const auto v_true = InHeadingFrame(s.truth.orientation, s.truth.velocity_world);
  double error_sq = 0.0;
  for (int k = 0; k < 3; ++k) {
    velocity_axis_[k].Add(v_est[k] - v_true[k]);
    error_sq += (v_est[k] - v_true[k]) * (v_est[k] - v_true[k]);
  }
  velocity_.Add(std::sqrt(error_sq));
  height_.Add(s.estimate.position[2] - s.truth.position[2]);

  if (!have_first_) {
    have_first_ = true;
    first_ = s;
  } else {
    summary_.distance_walked_m += std::hypot(s.truth.position[0] - last_.truth.position[0],
                                             s.truth.position[1] - last_.truth.position[1]);
  }
  AddTouchdowns(s);
  last_ = s;
  previous_ = s;
  have_previous_ = true;
}

void EstimationMetrics::AddTouchdowns(const EstimationSample& s) {
  const BaseMotion* now[2] = {&s.truth, &s.estimate};
  const BaseMotion* before[2] = {&previous_.truth, &previous_.estimate};
  std::array<std::vector<double>, 4>* events[2] = {&true_touchdowns_, &believed_touchdowns_};
  for (int side = 0; side < 2; ++side) {
    for (std::size_t leg = 0; leg < 4; ++leg) {
      const bool on = now[side]->contact[leg];
      double& off_since = off_since_[side][leg];
      if (!have_previous_) {
        off_since = s.t;  // off for at least 0 s: the history before a break is unknown
        continue;
      }
      const bool was_on = before[side]->contact[leg];
      if (!on && was_on) off_since = s.t;
      if (on && !was_on && s.t - off_since >= settings_.min_air_time_s - 1e-9) {
        (*events[side])[leg].push_back(s.t);
      }
    }
  }
}

void EstimationMetrics::NewSession() {
  closed_xy_drift_m_ += SessionXyDrift();
  closed_yaw_drift_rad_ += SessionYawDrift();
  have_first_ = have_previous_ = false;
}

double EstimationMetrics::SessionXyDrift() const {
  if (!have_first_) return 0.0;
  const auto aligned = AlignedXy(first_, last_.estimate.position);
  return std::hypot(aligned[0] - last_.truth.position[0], aligned[1] - last_.truth.position[1]);
}

double EstimationMetrics::SessionYawDrift() const {
  if (!have_first_) return 0.0;
  const double start = Yaw(first_.estimate.orientation) - Yaw(first_.truth.orientation);
  const double end = Yaw(last_.estimate.orientation) - Yaw(last_.truth.orientation);
  return Wrap(end - start);
}

EstimationSummary EstimationMetrics::Summarize() const {
  EstimationSummary out = summary_;
  out.contact_window_ms = settings_.contact_window_s * 1e3;
  out.min_air_time_ms = settings_.min_air_time_s * 1e3;
  out.velocity_rms_error = velocity_.Value();
  for (int k = 0; k < 3; ++k) out.velocity_axis_rms_error[k] = velocity_axis_[k].Value();
  out.height_rms_error = height_.Value();
  if (summary_.samples > 0) {
    out.xy_drift_m = closed_xy_drift_m_ + SessionXyDrift();
    out.xy_drift_per_m = out.distance_walked_m >= settings_.min_walk_for_drift_m
                             ? *out.xy_drift_m / out.distance_walked_m
                             : 0.0;
    out.yaw_drift_deg = Wrap(closed_yaw_drift_rad_ + SessionYawDrift()) * kRadToDeg;
  }
  std::vector<double> delays_ms;
  for (std::size_t leg = 0; leg < 4; ++leg) {
    out.true_touchdowns += true_touchdowns_[leg].size();
    out.believed_touchdowns += believed_touchdowns_[leg].size();
    MatchTouchdowns(true_touchdowns_[leg], believed_touchdowns_[leg], settings_.contact_window_s,
                    &delays_ms, &out);
  }
  out.matched_touchdowns = delays_ms.size();
  if (!delays_ms.empty()) {
    double sum = 0.0;
    for (double d : delays_ms) sum += d;
    out.contact_delay_ms = sum / delays_ms.size();
    out.contact_delay_min_ms = *std::min_element(delays_ms.begin(), delays_ms.end());
    out.contact_delay_max_ms = *std::max_element(delays_ms.begin(), delays_ms.end());
  }
  return out;
}

const char* ToString(msg::EstimationSource source) {
  switch (source) {
    case msg::ESTIMATION_SENSORS:
      return "sensors";
    case msg::ESTIMATION_GROUND_TRUTH:
      return "ground_truth";
  }
  return "unknown";
}

const char* ToString(msg::EstimatorHealth health) {
  switch (health) {
    case msg::ESTIMATOR_OFF:
      return "off";
    case msg::ESTIMATOR_CONVERGING:
      return "converging";
    case msg::ESTIMATOR_OK:
      return "ok";
    case msg::ESTIMATOR_DIVERGED:
      return "diverged";
  }
  return "unknown";
}

nlohmann::json ToJson(const EstimationSummary& s) {
  nlohmann::json by_health = nlohmann::json::object();
  for (std::size_t h = 0; h < s.samples_by_health.size(); ++h) {
    by_health[ToString(static_cast<msg::EstimatorHealth>(h))] = s.samples_by_health[h];
  }
  return {
      {"source", s.source ? nlohmann::json(ToString(*s.source)) : nlohmann::json(nullptr)},
      {"samples", s.samples},
      {"nonfinite_samples", s.nonfinite_samples},
      {"velocity_rms_error", Optional(s.velocity_rms_error)},
      {"vx_rms_error", Optional(s.velocity_axis_rms_error[0])},
      {"vy_rms_error", Optional(s.velocity_axis_rms_error[1])},
      {"vz_rms_error", Optional(s.velocity_axis_rms_error[2])},
      {"height_rms_error", Optional(s.height_rms_error)},
      {"xy_drift_m", Optional(s.xy_drift_m)},
      {"distance_walked_m", s.distance_walked_m},
      {"xy_drift_per_m", Optional(s.xy_drift_per_m)},
      {"yaw_drift_deg", Optional(s.yaw_drift_deg)},
      {"contact_window_ms", s.contact_window_ms},
      {"min_air_time_ms", s.min_air_time_ms},
      {"true_touchdowns", s.true_touchdowns},
      {"believed_touchdowns", s.believed_touchdowns},
      {"matched_touchdowns", s.matched_touchdowns},
      {"contact_delay_ms", Optional(s.contact_delay_ms)},
      {"contact_delay_min_ms", Optional(s.contact_delay_min_ms)},
      {"contact_delay_max_ms", Optional(s.contact_delay_max_ms)},
      {"false_contacts", s.false_contacts},
      {"missed_contacts", s.missed_contacts},
      {"samples_by_health", by_health},
      {"health_at_end",
       s.health_at_end ? nlohmann::json(ToString(*s.health_at_end)) : nlohmann::json(nullptr)},
      {"estimator_resets", s.estimator_resets},
  };
}

}  // namespace quadmpc::clients
