#include "clients/mission/estimation_metrics.h"

#include <cmath>
#include <functional>
#include <stdexcept>

#include <gtest/gtest.h>

namespace quadmpc::clients {
namespace {

constexpr double kDt = 0.002;

std::array<double, 4> YawQuaternion(double yaw) {
  return {std::cos(yaw / 2), 0.0, 0.0, std::sin(yaw / 2)};
}

/// A trot: forward at `speed` (heading frame) while turning at `yaw_rate`, diagonal
/// pairs FR+RL / FL+RR alternating every 0.2 s, height 0.28 m. Sample k at t = k·dt.
std::vector<EstimationSample> Trot(double duration, double speed = 0.5, double yaw_rate = 0.3) {
  std::vector<EstimationSample> out;
  double x = 0.0, y = 0.0, yaw = 0.0;
  for (int k = 0; k * kDt <= duration + 1e-9; ++k) {
    EstimationSample s;
    s.t = k * kDt;
    s.controller_state = msg::STATE_LOCOMOTION;
    s.source = msg::ESTIMATION_SENSORS;
    s.health = msg::ESTIMATOR_OK;
    s.truth.position = {x, y, 0.28};
    s.truth.orientation = YawQuaternion(yaw);
    s.truth.velocity_world = {speed * std::cos(yaw), speed * std::sin(yaw), 0.0};
    const bool pair_a = k % 200 < 100;
    s.truth.contact = {pair_a, !pair_a, !pair_a, pair_a};
    s.estimate = s.truth;
    out.push_back(s);
    x += s.truth.velocity_world[0] * kDt;
    y += s.truth.velocity_world[1] * kDt;
    yaw += yaw_rate * kDt;
  }
  return out;
}

EstimationSummary Evaluate(const std::vector<EstimationSample>& samples,
                           const EstimationSettings& settings = {}) {
  EstimationMetrics metrics(settings);
  for (const EstimationSample& s : samples) metrics.Add(s);
  return metrics.Summarize();
}

/// The first sample index at or after `t`.
std::size_t At(double t) { return static_cast<std::size_t>(std::lround(t / kDt)); }

TEST(EstimationMetrics, IdenticalEstimateHasNoError) {
  const EstimationSummary s = Evaluate(Trot(4.0));
  EXPECT_EQ(s.samples, At(4.0) + 1);
  ASSERT_TRUE(s.source.has_value());
  EXPECT_EQ(*s.source, msg::ESTIMATION_SENSORS);
  EXPECT_EQ(*s.velocity_rms_error, 0.0);
  EXPECT_EQ(*s.height_rms_error, 0.0);
  EXPECT_NEAR(*s.xy_drift_m, 0.0, 1e-12);
  EXPECT_NEAR(*s.xy_drift_per_m, 0.0, 1e-12);
  EXPECT_NEAR(*s.yaw_drift_deg, 0.0, 1e-12);
  EXPECT_NEAR(s.distance_walked_m, 2.0, 1e-2);  // 0.5 m/s for 4 s (the turn is a chord)
  // Four legs, a touchdown every 0.4 s each, the first 0.2 s (FL, RR) or 0.4 s in.
  EXPECT_EQ(s.true_touchdowns, 40u);
  EXPECT_EQ(s.matched_touchdowns, 40u);
  EXPECT_EQ(*s.contact_delay_ms, 0.0);
  EXPECT_EQ(*s.contact_delay_max_ms, 0.0);
  EXPECT_EQ(s.false_contacts, 0u);
  EXPECT_EQ(s.missed_contacts, 0u);
  EXPECT_EQ(s.samples_by_health[msg::ESTIMATOR_OK], s.samples);
}

TEST(EstimationMetrics, NoSamplesGiveNulls) {
  const EstimationSummary s = Evaluate({});
  EXPECT_EQ(s.samples, 0u);
  EXPECT_FALSE(s.source.has_value());
  EXPECT_FALSE(s.velocity_rms_error.has_value());
  EXPECT_FALSE(s.xy_drift_per_m.has_value());
  EXPECT_FALSE(s.contact_delay_ms.has_value());
  const nlohmann::json j = ToJson(s);
  EXPECT_TRUE(j["velocity_rms_error"].is_null());
  EXPECT_TRUE(j["source"].is_null());
}

// A constant forward bias of 0.1 m/s in the estimate's heading frame, while turning.
TEST(EstimationMetrics, ConstantVelocityBiasIsTheRmsError) {
  auto samples = Trot(3.0);
  for (EstimationSample& s : samples) {
    const double yaw = 2.0 * std::atan2(s.truth.orientation[3], s.truth.orientation[0]);
    s.estimate.velocity_world[0] += 0.1 * std::cos(yaw);
    s.estimate.velocity_world[1] += 0.1 * std::sin(yaw);
  }
  const EstimationSummary s = Evaluate(samples);
  EXPECT_NEAR(*s.velocity_rms_error, 0.1, 1e-12);
  EXPECT_NEAR(*s.velocity_axis_rms_error[0], 0.1, 1e-12);
  EXPECT_NEAR(*s.velocity_axis_rms_error[1], 0.0, 1e-12);
  EXPECT_NEAR(*s.velocity_axis_rms_error[2], 0.0, 1e-12);
}

// The estimator's world frame turned by `angle(t)` about z (and shifted): the same motion
// seen from a frame whose yaw drifts. Velocities agree in each one's heading frame.
std::vector<EstimationSample> InTurnedFrame(std::vector<EstimationSample> samples,
                                            const std::function<double(double)>& angle) {
  double x = 5.0, y = -3.0;  // the estimate's own start
  for (EstimationSample& s : samples) {
    const double a = angle(s.t), c = std::cos(a), sn = std::sin(a);
    const auto& v = s.truth.velocity_world;
    s.estimate.velocity_world = {c * v[0] - sn * v[1], sn * v[0] + c * v[1], v[2]};
    const double yaw = 2.0 * std::atan2(s.truth.orientation[3], s.truth.orientation[0]);
    s.estimate.orientation = YawQuaternion(yaw + a);
    s.estimate.position = {x, y, s.truth.position[2]};
    x += s.estimate.velocity_world[0] * kDt;
    y += s.estimate.velocity_world[1] * kDt;
  }
  return samples;
}

TEST(EstimationMetrics, TurnedEstimateFrameIsAlignedAtTheStart) {
  const EstimationSummary s = Evaluate(InTurnedFrame(Trot(4.0), [](double) { return 0.7; }));
  EXPECT_NEAR(*s.velocity_rms_error, 0.0, 1e-12);
  EXPECT_NEAR(*s.xy_drift_m, 0.0, 1e-9);
  EXPECT_NEAR(*s.yaw_drift_deg, 0.0, 1e-9);
}

TEST(EstimationMetrics, DriftingYawIsReportedNotCountedAsVelocityError) {
  // The estimate's yaw drifts 0.05 rad/s: 0.2 rad = 11.46 deg after 4 s.
  const EstimationSummary s = Evaluate(InTurnedFrame(Trot(4.0), [](double t) { return 0.05 * t; }));
  EXPECT_NEAR(*s.velocity_rms_error, 0.0, 1e-12);
  EXPECT_NEAR(*s.yaw_drift_deg, 0.2 * 180.0 / M_PI, 1e-9);
  // Walking 2 m on a heading off by up to 0.2 rad leaves the position behind.
  EXPECT_GT(*s.xy_drift_per_m, 0.03);
  EXPECT_LT(*s.xy_drift_per_m, 0.2);
}

TEST(EstimationMetrics, YawDriftIsWrapped) {
  // Truth at +179 deg throughout; the estimate from +179 deg to -179 deg (= +181).
  auto samples = Trot(1.0, 0.5, 0.0);
  const double deg = M_PI / 180.0;
  for (EstimationSample& s : samples) {
    s.truth.orientation = YawQuaternion(179 * deg);
    s.estimate.orientation = YawQuaternion((179 + 2 * s.t) * deg);
  }
  EXPECT_NEAR(*Evaluate(samples).yaw_drift_deg, 2.0, 1e-9);
  for (EstimationSample& s : samples)
    s.estimate.orientation = YawQuaternion((179 - 358 * s.t) * deg);
  EXPECT_NEAR(*Evaluate(samples).yaw_drift_deg, 2.0, 1e-9);  // -358 deg is +2 deg
}

TEST(EstimationMetrics, XyDriftPerMetreWalked) {
  // Straight 2 m; the estimate walks 1 % too far: 0.02 m after 2 m.
  auto samples = Trot(4.0, 0.5, 0.0);
  for (EstimationSample& s : samples) s.estimate.position[0] = 1.01 * s.truth.position[0];
  EstimationSummary s = Evaluate(samples);
  EXPECT_NEAR(s.distance_walked_m, 2.0, 1e-9);
  EXPECT_NEAR(*s.xy_drift_m, 0.02, 1e-9);
  EXPECT_NEAR(*s.xy_drift_per_m, 0.01, 1e-9);
  // Below min_walk_for_drift_m (0.5 m) the fraction is 0; the drift is still there.
  samples.resize(At(0.8));  // 0.4 m
  s = Evaluate(samples);
  EXPECT_LT(s.distance_walked_m, 0.5);
  EXPECT_GT(*s.xy_drift_m, 0.0);
  EXPECT_EQ(*s.xy_drift_per_m, 0.0);
}

TEST(EstimationMetrics, ARestartedSimIsANewRobotAlignedAtItsOwnStart) {
  // Two sessions, each 2 m straight with the estimate 1 % long and its yaw drifting by 2
  // and 3 deg; the second robot starts 10 m away, its estimate at the origin.
  auto first = Trot(4.0, 0.5, 0.0), second = Trot(4.0, 0.5, 0.0);
  const double deg = M_PI / 180.0;
  for (EstimationSample& s : first) {
    s.estimate.position[0] = 1.01 * s.truth.position[0];
    s.estimate.orientation = YawQuaternion(0.5 * s.t * deg);
  }
  for (EstimationSample& s : second) {
    s.estimate.position[0] = 1.01 * s.truth.position[0];
    s.truth.position[1] += 10.0;
    s.estimate.orientation = YawQuaternion(0.75 * s.t * deg);
  }
  EstimationMetrics metrics;
  for (const EstimationSample& s : first) metrics.Add(s);
  metrics.NewSession();
  for (const EstimationSample& s : second) metrics.Add(s);
  const EstimationSummary s = metrics.Summarize();
  EXPECT_NEAR(s.distance_walked_m, 4.0, 1e-9);  // not the 10 m jump
  EXPECT_NEAR(*s.xy_drift_m, 0.04, 1e-9);
  EXPECT_NEAR(*s.xy_drift_per_m, 0.01, 1e-9);
  EXPECT_NEAR(*s.yaw_drift_deg, 5.0, 1e-9);
  EXPECT_EQ(s.false_contacts + s.missed_contacts, 0u);
}

TEST(EstimationMetrics, HeightErrorIsRms) {
  auto samples = Trot(1.0);
  for (std::size_t k = 0; k < samples.size(); ++k) {
    samples[k].estimate.position[2] += k % 2 ? 0.01 : -0.01;
  }
  EXPECT_NEAR(*Evaluate(samples).height_rms_error, 0.01, 1e-12);
}

TEST(EstimationMetrics, LateBelievedTouchdownIsItsDelay) {
  auto samples = Trot(2.0);
  // Each touchdown of FL (leg 1) believed 6 ms (three samples) late.
  for (std::size_t k = 3; k < samples.size(); ++k) {
    for (int d = 0; d < 3; ++d) {
      if (!samples[k - d - 1].truth.contact[1] && samples[k - d].truth.contact[1]) {
        samples[k].estimate.contact[1] = false;
      }
    }
  }
  const EstimationSummary s = Evaluate(samples);
  const std::size_t fl = 5;  // FL lands at 0.2, 0.6, 1.0, 1.4, 1.8 s
  EXPECT_EQ(s.true_touchdowns, 20u);
  EXPECT_EQ(s.matched_touchdowns, 20u);
  EXPECT_NEAR(*s.contact_delay_max_ms, 6.0, 1e-9);
  EXPECT_NEAR(*s.contact_delay_min_ms, 0.0, 1e-9);
  EXPECT_NEAR(*s.contact_delay_ms, 6.0 * fl / 20, 1e-9);
  EXPECT_EQ(s.false_contacts, 0u);
  EXPECT_EQ(s.missed_contacts, 0u);
}

TEST(EstimationMetrics, SpuriousBelievedContactIsFalse) {
  auto samples = Trot(2.0);
  // FR swings 0.2-0.4 s; the estimate believes it down 0.26-0.30 s.
  for (std::size_t k = At(0.26); k < At(0.30); ++k) samples[k].estimate.contact[0] = true;
  const EstimationSummary s = Evaluate(samples);
  EXPECT_EQ(s.believed_touchdowns, s.true_touchdowns + 1);
  EXPECT_EQ(s.false_contacts, 1u);
  EXPECT_EQ(s.missed_contacts, 0u);
  EXPECT_EQ(*s.contact_delay_ms, 0.0);
}

TEST(EstimationMetrics, NeverBelievedTouchdownIsMissed) {
  auto samples = Trot(2.0);
  // RR (leg 2) stays in the air for the estimate from 0.5 s to 0.7 s: its touchdown at
  // 0.6 s is never believed; the believed one at 0.7 s is 100 ms off: false.
  for (std::size_t k = At(0.5); k < At(0.7); ++k) samples[k].estimate.contact[2] = false;
  const EstimationSummary s = Evaluate(samples);
  EXPECT_EQ(s.missed_contacts, 1u);
  EXPECT_EQ(s.false_contacts, 1u);
}

TEST(EstimationMetrics, ShortContactBreaksAreBouncesOnBothSides) {
  auto samples = Trot(2.0);
  // FR lifts for 6 ms in the middle of a stance (0.10-0.106 s): no touchdown after it.
  for (std::size_t k = At(0.10); k < At(0.106); ++k) samples[k].truth.contact[0] = false;
  const EstimationSummary s = Evaluate(samples);
  EXPECT_EQ(s.true_touchdowns, s.believed_touchdowns);
  EXPECT_EQ(s.missed_contacts, 0u);
  EXPECT_EQ(s.false_contacts, 0u);
  EstimationSettings every_break;
  every_break.min_air_time_s = 0.0;
  EXPECT_EQ(Evaluate(samples, every_break).missed_contacts, 1u);
}

TEST(EstimationMetrics, OnlyActiveFiniteSamplesCount) {
  auto samples = Trot(2.0);
  for (std::size_t k = 0; k < At(0.5); ++k) {
    samples[k].controller_state = k % 2 ? msg::STATE_PASSIVE : msg::STATE_DAMP;
    samples[k].estimate.position = {100, 100, 100};  // garbage, never looked at
  }
  samples[At(1.0)].estimate.velocity_world[0] = std::nan("");
  const EstimationSummary s = Evaluate(samples);
  EXPECT_EQ(s.samples, samples.size() - At(0.5) - 1);
  EXPECT_EQ(s.nonfinite_samples, 1u);
  EXPECT_EQ(*s.velocity_rms_error, 0.0);
  EXPECT_EQ(*s.height_rms_error, 0.0);
  EXPECT_EQ(s.false_contacts + s.missed_contacts, 0u);
  EXPECT_TRUE(EstimationCounts(msg::STATE_STANDING_UP));
  EXPECT_TRUE(EstimationCounts(msg::STATE_STANDING));
  EXPECT_FALSE(EstimationCounts(msg::STATE_SITTING_DOWN));
  EXPECT_FALSE(EstimationCounts(msg::STATE_FAULT));
}

TEST(EstimationMetrics, JsonHasTheIssueKeys) {
  const nlohmann::json j = ToJson(Evaluate(Trot(1.0)));
  for (const char* key :
       {"source", "samples", "velocity_rms_error", "xy_drift_per_m", "distance_walked_m",
        "height_rms_error", "yaw_drift_deg", "contact_delay_ms", "contact_delay_max_ms",
        "matched_touchdowns", "false_contacts", "missed_contacts", "health_at_end"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_EQ(j["source"], "sensors");
  EXPECT_EQ(j["health_at_end"], "ok");
  EXPECT_DOUBLE_EQ(j["contact_window_ms"].get<double>(), 50.0);
}

TEST(EstimationMetrics, BadSettingsAreNamed) {
  EstimationSettings bad;
  bad.contact_window_s = 0.0;
  try {
    EstimationMetrics metrics(bad);
    FAIL() << "accepted contact_window_s 0";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("contact_window_s must be finite and > 0 s, got 0"),
              std::string::npos)
        << e.what();
  }
  bad = {};
  bad.min_air_time_s = -1.0;
  EXPECT_THROW(EstimationMetrics{bad}, std::invalid_argument);
  bad = {};
  bad.min_walk_for_drift_m = std::nan("");
  EXPECT_THROW(EstimationMetrics{bad}, std::invalid_argument);
}

}  // namespace
}  // namespace quadmpc::clients
