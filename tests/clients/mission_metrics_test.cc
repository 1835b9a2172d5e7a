#include "clients/mission/mission_metrics.h"

#include <cmath>

#include <gtest/gtest.h>

namespace quadmpc::clients {
namespace {

constexpr double kDt = 0.002;

std::array<double, 4> YawQuaternion(double yaw) {
  return {std::cos(yaw / 2), 0.0, 0.0, std::sin(yaw / 2)};
}

MissionCommand Command(int line, msg::Mode mode, double vx = 0, double vy = 0, double yaw = 0) {
  MissionCommand c;
  c.line = line;
  c.mode = mode;
  c.gait = msg::GAIT_TROT;
  c.vx = vx;
  c.vy = vy;
  c.yaw_rate = yaw;
  c.height = 0.28;
  return c;
}

TEST(Metrics, RollPitchYawOfKnownRotations) {
  const double a = 0.3;
  auto rpy = RollPitchYaw({std::cos(a / 2), std::sin(a / 2), 0, 0});
  EXPECT_NEAR(rpy[0], a, 1e-12);
  EXPECT_NEAR(rpy[1], 0, 1e-12);
  rpy = RollPitchYaw({std::cos(a / 2), 0, std::sin(a / 2), 0});
  EXPECT_NEAR(rpy[1], a, 1e-12);
  rpy = RollPitchYaw(YawQuaternion(2.5));
  EXPECT_NEAR(rpy[2], 2.5, 1e-12);
  EXPECT_NEAR(rpy[0], 0, 1e-12);
}

TEST(Metrics, PercentileInterpolatesLinearly) {
  EXPECT_FALSE(Percentile({}, 50).has_value());
  EXPECT_DOUBLE_EQ(*Percentile({3, 1, 2}, 50), 2.0);
  EXPECT_DOUBLE_EQ(*Percentile({1, 2, 3, 4}, 50), 2.5);
  std::vector<double> v;
  for (int i = 0; i <= 100; ++i) v.push_back(i);
  EXPECT_DOUBLE_EQ(*Percentile(v, 99), 99.0);
  const Distribution d = DistributionOf({5, 1, 9});
  EXPECT_EQ(d.count, 3u);
  EXPECT_DOUBLE_EQ(*d.p50, 5);
  EXPECT_DOUBLE_EQ(*d.max, 9);
}

// Standing up, then trotting at a constant measured velocity that differs from the
// command by a known offset; the RMS error is that offset, and only settled samples
// count (the sample right after the change, which is wildly off, is excluded).
TEST(Metrics, VelocityErrorsUseHeadingFrameAndSettling) {
  MissionMetrics metrics;
  const MissionCommand stand = Command(1, msg::MODE_STAND);
  const MissionCommand trot = Command(2, msg::MODE_LOCOMOTION, 0.5, 0.1, 0.4);
  const double yaw = M_PI / 2;  // heading = world +y: forward velocity is world +y
  double t = 0;
  for (; t < 2.0; t += kDt) {
    StateSample s;
    s.t = t;
    s.position = {0, 0, 0.28};
    s.orientation = YawQuaternion(yaw);
    metrics.AddState(s, &stand, nullptr);
  }
  bool first = true;
  for (; t < 6.0; t += kDt) {
    StateSample s;
    s.t = t;
    s.position = {0, 0, 0.29};  // 1 cm above target
    s.orientation = YawQuaternion(yaw);
    // heading-frame (vx, vy) = (0.45, 0.1) -> world (-0.1, 0.45); during the first
    // sample after the change, something absurd that settling must hide.
    s.velocity_world =
        first ? std::array<double, 3>{5, 5, 0} : std::array<double, 3>{-0.1, 0.45, 0};
    s.yaw_rate = first ? 9.0 : 0.4;
    first = false;
    metrics.AddState(s, &trot, nullptr);
  }
  const MissionSummary summary = metrics.Summarize();
  EXPECT_FALSE(summary.fell);
  EXPECT_TRUE(summary.stood_up);
  ASSERT_TRUE(summary.vx_rms_error.has_value());
  EXPECT_NEAR(*summary.vx_rms_error, 0.05, 1e-9);
  EXPECT_NEAR(*summary.vy_rms_error, 0.0, 1e-9);
  EXPECT_NEAR(*summary.yaw_rate_rms_error, 0.0, 1e-9);
  // Height: 0 error while standing (settled part), 0.01 while trotting (settled part).
  ASSERT_TRUE(summary.height_rms_error.has_value());
  EXPECT_GT(*summary.height_rms_error, 0.005);
  EXPECT_LT(*summary.height_rms_error, 0.01);
  ASSERT_EQ(summary.segments.size(), 2u);
  EXPECT_NEAR(*summary.segments[1].mean_vx, 0.45, 1e-9);
  EXPECT_NEAR(*summary.segments[1].mean_vy, 0.1, 1e-9);
  // 3 s settled of 4 s under the trot command.
  EXPECT_NEAR(summary.segments[1].settled_samples * kDt, 3.0, 2 * kDt);
  EXPECT_FALSE(summary.segments[0].vx_rms_error.has_value());  // not locomotion
  EXPECT_NEAR(summary.duration_s, 6.0 - kDt, 2 * kDt);
}

TEST(Metrics, DistanceIsThePathLength) {
  MissionMetrics metrics;
  const MissionCommand trot = Command(1, msg::MODE_LOCOMOTION);
  // Out 1 m along x and back 1 m: path 2 m, displacement 0.
  for (int i = 0; i <= 200; ++i) {
    StateSample s;
    s.t = i * 0.01;
    const double x = i <= 100 ? i * 0.01 : 2.0 - i * 0.01;
    s.position = {x, 0, 0.28};
    metrics.AddState(s, &trot, nullptr);
  }
  const MissionSummary summary = metrics.Summarize();
  EXPECT_NEAR(summary.distance_m, 2.0, 1e-9);
  EXPECT_NEAR(summary.displacement_m, 0.0, 1e-9);
}

TEST(Metrics, FallIsHeightOrTiltWhileUprightAfterStandingUp) {
  const MissionCommand stand = Command(1, msg::MODE_STAND);
  {
    // Lying at 0.08 m while standing up is not a fall; then up, then down to 0.12 m is.
    MissionMetrics metrics;
    double t = 0;
    for (; t < 1.0; t += kDt) {
      StateSample s;
      s.t = t;
      s.position = {0, 0, 0.08 + 0.2 * t};
      metrics.AddState(s, &stand, nullptr);
    }
    EXPECT_FALSE(metrics.fell());
    for (; t < 2.0; t += kDt) {
      StateSample s;
      s.t = t;
      s.position = {0, 0, 0.12};
      metrics.AddState(s, &stand, nullptr);
    }
    const MissionSummary summary = metrics.Summarize();
    EXPECT_TRUE(summary.fell);
    EXPECT_NEAR(*summary.fell_at, 1.0, 2 * kDt);
    EXPECT_NE(summary.fall_reason.find("height"), std::string::npos);
  }
  {
    // Standing at the right height but rolled 40 degrees: a fall.
    MissionMetrics metrics;
    ControllerSnapshot standing;
    standing.state = msg::STATE_STANDING;
    StateSample s;
    s.position = {0, 0, 0.28};
    metrics.AddState(s, &stand, &standing);
    s.t = 0.1;
    const double roll = 40.0 * M_PI / 180.0;
    s.orientation = {std::cos(roll / 2), std::sin(roll / 2), 0, 0};
    metrics.AddState(s, &stand, &standing);
    const MissionSummary summary = metrics.Summarize();
    EXPECT_TRUE(summary.fell);
    EXPECT_NEAR(summary.max_roll_deg, 40.0, 1e-9);
    EXPECT_NE(summary.fall_reason.find("roll"), std::string::npos);
  }
  {
    // Sitting down (low height) is not a fall, and 30 degrees of pitch is not either.
    MissionMetrics metrics;
    const MissionCommand sit = Command(2, msg::MODE_SIT);
    StateSample s;
    s.position = {0, 0, 0.28};
    const double pitch = 30.0 * M_PI / 180.0;
    s.orientation = {std::cos(pitch / 2), 0, std::sin(pitch / 2), 0};
    metrics.AddState(s, &stand, nullptr);
    s.t = 0.5;
    s.position = {0, 0, 0.05};
    metrics.AddState(s, &sit, nullptr);
    const MissionSummary summary = metrics.Summarize();
    EXPECT_FALSE(summary.fell);
    EXPECT_NEAR(summary.max_pitch_deg, 30.0, 1e-9);
  }
}

TEST(Metrics, StandUpFailureIsReported) {
  MissionMetrics metrics;
  const MissionCommand stand = Command(1, msg::MODE_STAND);
  for (double t = 0; t < 6.0; t += 0.01) {
    StateSample s;
    s.t = t;
    s.position = {0, 0, 0.08};
    metrics.AddState(s, &stand, nullptr);
  }
  const MissionSummary summary = metrics.Summarize();
  EXPECT_FALSE(summary.stood_up);
  EXPECT_TRUE(summary.stand_up_failed);
  EXPECT_FALSE(summary.fell);
}

TEST(Metrics, TargetHeightPrefersTheControllersAppliedValue) {
  MissionMetrics metrics;
  MissionCommand c = Command(1, msg::MODE_STAND);
  c.height = 0.25;
  ControllerSnapshot status;
  status.body_height = 0.27;
  EXPECT_DOUBLE_EQ(metrics.TargetHeight(&c, &status), 0.27);
  EXPECT_DOUBLE_EQ(metrics.TargetHeight(&c, nullptr), 0.25);
  c.height = 0.0;
  EXPECT_DOUBLE_EQ(metrics.TargetHeight(&c, nullptr), MetricsSettings{}.default_height);
}

TEST(Metrics, JsonHasEveryFieldOfTheIssue) {
  MissionMetrics metrics;
  metrics.AddSolveTime(1.0);
  metrics.AddSolveTime(3.0);
  metrics.AddLatency(0.5);
  const nlohmann::json j = ToJson(metrics.Summarize());
  for (const char* key : {"fell", "duration_s", "distance_m", "vx_rms_error", "vy_rms_error",
                          "yaw_rate_rms_error", "height_rms_error", "max_roll_deg", "max_pitch_deg",
                          "mpc_solve_ms", "control_latency_ms"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_DOUBLE_EQ(j["mpc_solve_ms"]["p50"].get<double>(), 2.0);
  EXPECT_DOUBLE_EQ(j["mpc_solve_ms"]["max"].get<double>(), 3.0);
  EXPECT_TRUE(j["mpc_solve_ms"].contains("p99"));
  EXPECT_DOUBLE_EQ(j["control_latency_ms"]["p50"].get<double>(), 0.5);
  EXPECT_TRUE(j["control_latency_ms"].contains("p99"));
  EXPECT_TRUE(j["vx_rms_error"].is_null());  // no locomotion: no value, not 0
}

}  // namespace
}  // namespace quadmpc::clients
