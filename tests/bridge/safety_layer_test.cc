#include "bridge/core/safety_layer.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "tests/support/alloc_counter.h"

namespace quadmpc::bridge {
namespace {

SafetySettings A1Settings() {
  return SafetySettings::FromRobot(
      model::RobotDescription::FromUrdfFile(QUADMPC_SOURCE_DIR "/models/a1.urdf"));
}

/// A standing command: thigh 0.8, calf −1.5, kp 40, kd 1, tau 2.
JointTargets Standing() {
  JointTargets t;
  for (int leg = 0; leg < 4; ++leg) {
    t.q_des[3 * leg + 1] = 0.8;
    t.q_des[3 * leg + 2] = -1.5;
  }
  t.kp.fill(40.0);
  t.kd.fill(1.0);
  t.tau_ff.fill(2.0);
  return t;
}

void ExpectDamping(const JointTargets& out, double kd) {
  for (int j = 0; j < kNumJoints; ++j) {
    EXPECT_EQ(out.kp[j], 0.0);
    EXPECT_EQ(out.kd[j], kd);
    EXPECT_EQ(out.tau_ff[j], 0.0);
    EXPECT_EQ(out.qd_des[j], 0.0);
  }
}

TEST(SafetySettings, LimitsComeFromTheUrdf) {
  const SafetySettings s = A1Settings();
  EXPECT_NEAR(s.q_lower[0], -0.8028514559, 1e-9);  // FR hip
  EXPECT_NEAR(s.q_upper[1], 4.188790205, 1e-9);    // FR thigh
  EXPECT_NEAR(s.q_lower[11], -2.696533694, 1e-9);  // RL calf
  EXPECT_EQ(s.max_torque[5], 33.5);
  EXPECT_EQ(s.max_speed[7], 21.0);
  EXPECT_TRUE(s.Validate().empty());
}

TEST(SafetySettings, OneMessagePerBadField) {
  SafetySettings s = A1Settings();
  s.staleness_timeout = 0.0;
  s.soft_start_time = -1.0;
  s.damping_kd = 60.0;
  const std::vector<std::string> errors = s.Validate();
  ASSERT_EQ(errors.size(), 3u);
  EXPECT_NE(errors[0].find("staleness_timeout must be in (0, 1] s, got 0"), std::string::npos);
  EXPECT_NE(errors[1].find("soft_start_time"), std::string::npos);
  EXPECT_NE(errors[2].find("damping_kd"), std::string::npos);
  EXPECT_THROW(SafetyLayer{s}, std::invalid_argument);
}

TEST(SafetyLayer, DampsUntilTheFirstCommand) {
  SafetyLayer safety(A1Settings());
  JointTargets out;
  EXPECT_EQ(safety.Output(0.0, &out), SafetyMode::kWaiting);
  ExpectDamping(out, 2.0);
}

TEST(SafetyLayer, SoftStartRampsGainsFromDampingToTheCommand) {
  SafetySettings s = A1Settings();
  s.soft_start_time = 1.0;
  SafetyLayer safety(s);
  const JointTargets cmd = Standing();
  JointTargets out;
  EXPECT_EQ(safety.Accept(cmd, 10.0), CommandVerdict::kAccepted);
  EXPECT_EQ(safety.Output(10.0, &out), SafetyMode::kSoftStart);
  EXPECT_EQ(out.kp[1], 0.0);
  EXPECT_EQ(out.kd[1], 2.0);
  for (int i = 1; i <= 25; ++i)
    ASSERT_EQ(safety.Accept(cmd, 10.0 + 0.01 * i), CommandVerdict::kAccepted);
  EXPECT_EQ(safety.Output(10.25, &out), SafetyMode::kSoftStart);
  EXPECT_NEAR(out.kp[1], 0.25 * 40.0, 1e-12);
  EXPECT_NEAR(out.kd[1], 0.25 * 1.0 + 0.75 * 2.0, 1e-12);
  EXPECT_NEAR(out.tau_ff[1], 0.5, 1e-12);
  EXPECT_EQ(out.q_des[1], 0.8);
  for (int i = 26; i <= 105; ++i)
    ASSERT_EQ(safety.Accept(cmd, 10.0 + 0.01 * i), CommandVerdict::kAccepted);
  EXPECT_EQ(safety.Output(11.05, &out), SafetyMode::kActive);
  EXPECT_EQ(out.kp[1], 40.0);
  EXPECT_EQ(out.kd[1], 1.0);
  EXPECT_EQ(safety.counters().soft_starts, 1u);
}

TEST(SafetyLayer, StaleCommandsDampWithinTheTimeoutAndRestartSoftly) {
  SafetySettings s = A1Settings();
  s.soft_start_time = 0.0;
  s.staleness_timeout = 0.020;
  SafetyLayer safety(s);
  JointTargets out;
  ASSERT_EQ(safety.Accept(Standing(), 1.0), CommandVerdict::kAccepted);
  EXPECT_EQ(safety.Output(1.019, &out), SafetyMode::kActive);
  EXPECT_EQ(safety.Output(1.021, &out), SafetyMode::kStale);
  ExpectDamping(out, 2.0);
  EXPECT_EQ(safety.Output(1.5, &out), SafetyMode::kStale);
  EXPECT_EQ(safety.counters().stale_trips, 1u);  // once per silence
  ASSERT_EQ(safety.Accept(Standing(), 2.0), CommandVerdict::kAccepted);
  EXPECT_EQ(safety.Output(2.0, &out), SafetyMode::kActive);
  EXPECT_EQ(safety.counters().soft_starts, 2u);
}

TEST(SafetyLayer, AGapBetweenCommandsIsAStaleTripEvenWithoutAnOutputInBetween) {
  SafetySettings s = A1Settings();
  s.soft_start_time = 0.5;
  SafetyLayer safety(s);
  JointTargets out;
  ASSERT_EQ(safety.Accept(Standing(), 1.0), CommandVerdict::kAccepted);
  ASSERT_EQ(safety.Accept(Standing(), 2.0), CommandVerdict::kAccepted);
  EXPECT_EQ(safety.counters().stale_trips, 1u);
  EXPECT_EQ(safety.Output(2.0, &out), SafetyMode::kSoftStart);  // ramps again
  EXPECT_EQ(out.kp[0], 0.0);
}

/// A1 limits, 20 ms staleness, the given soft start and quick resume [s].
SafetySettings StaleTiming(double soft_start_time, double quick_resume_within) {
  SafetySettings s = A1Settings();
  s.staleness_timeout = 0.020;
  s.soft_start_time = soft_start_time;
  s.quick_resume_within = quick_resume_within;
  return s;
}

void ExpectRestarts(const SafetyCounters& c, std::uint32_t stale_trips, std::uint32_t quick_resumes,
                    std::uint32_t soft_starts) {
  EXPECT_EQ(c.stale_trips, stale_trips);
  EXPECT_EQ(c.quick_resumes, quick_resumes);
  EXPECT_EQ(c.soft_starts, soft_starts);
}

TEST(SafetyLayer, AShortStaleGapDampsThenResumesWithoutARamp) {
  SafetyLayer safety(StaleTiming(0.5, 0.25));
  JointTargets out;
  ASSERT_EQ(safety.Accept(Standing(), 1.0), CommandVerdict::kAccepted);
  EXPECT_EQ(safety.Output(1.6, &out), SafetyMode::kStale);  // ramped in, then 0.6 s silent
  ASSERT_EQ(safety.Accept(Standing(), 1.61), CommandVerdict::kAccepted);  // a long gap: soft
  EXPECT_EQ(safety.Output(1.61, &out), SafetyMode::kSoftStart);
  for (int i = 1; i <= 59; ++i) {  // a command every 10 ms until the ramp is done
    ASSERT_EQ(safety.Accept(Standing(), 1.61 + 0.01 * i), CommandVerdict::kAccepted);
  }
  EXPECT_EQ(safety.Output(2.2, &out), SafetyMode::kActive);
  EXPECT_EQ(safety.Output(2.25, &out), SafetyMode::kStale);  // damped within the timeout
  ExpectDamping(out, 2.0);
  ASSERT_EQ(safety.Accept(Standing(), 2.3), CommandVerdict::kAccepted);  // back after 0.1 s
  EXPECT_EQ(safety.Output(2.3, &out), SafetyMode::kActive);              // at once, full gains
  EXPECT_EQ(out.kp[0], Standing().kp[0]);
  ExpectRestarts(safety.counters(), 2, 1, 2);
}

TEST(SafetyLayer, QuickResumeZeroAlwaysRampsAgain) {
  SafetyLayer safety(StaleTiming(0.0, 0.0));
  ASSERT_EQ(safety.Accept(Standing(), 1.0), CommandVerdict::kAccepted);
  ASSERT_EQ(safety.Accept(Standing(), 1.05), CommandVerdict::kAccepted);  // after a 50 ms gap
  ExpectRestarts(safety.counters(), 1, 0, 2);
}

TEST(SafetyLayer, EStopLatchesDampingUntilClearedThenRestartsWithTheNextCommand) {
  SafetySettings s = A1Settings();
  s.soft_start_time = 0.0;
  SafetyLayer safety(s);
  JointTargets out;
  ASSERT_EQ(safety.Accept(Standing(), 1.0), CommandVerdict::kAccepted);
  safety.SetEStop(true);
  safety.SetEStop(true);
  EXPECT_EQ(safety.counters().estop_engagements, 1u);
  ASSERT_EQ(safety.Accept(Standing(), 1.002), CommandVerdict::kAccepted);  // fresh, still latched
  EXPECT_EQ(safety.Output(1.002, &out), SafetyMode::kEStop);
  ExpectDamping(out, 2.0);
  safety.SetEStop(false);
  EXPECT_EQ(safety.Output(1.004, &out), SafetyMode::kWaiting);
  ExpectDamping(out, 2.0);
  ASSERT_EQ(safety.Accept(Standing(), 1.006), CommandVerdict::kAccepted);
  EXPECT_EQ(safety.Output(1.006, &out), SafetyMode::kActive);
  EXPECT_EQ(out.kp[2], 40.0);
}

TEST(SafetyLayer, OutOfRangeValuesAreClampedToTheRobotsLimitsAndCounted) {
  SafetySettings s = A1Settings();
  s.soft_start_time = 0.0;
  SafetyLayer safety(s);
  JointTargets cmd = Standing();
  cmd.q_des[0] = 2.0;     // FR hip beyond 0.803
  cmd.q_des[11] = -3.5;   // RL calf below −2.697
  cmd.tau_ff[4] = -80.0;  // beyond 33.5 N·m
  cmd.qd_des[6] = 50.0;   // beyond 21 rad/s
  cmd.kp[3] = 5000.0;     // beyond 500
  ASSERT_EQ(safety.Accept(cmd, 0.0), CommandVerdict::kClamped);
  JointTargets out;
  ASSERT_EQ(safety.Output(0.0, &out), SafetyMode::kActive);
  EXPECT_NEAR(out.q_des[0], 0.8028514559, 1e-9);
  EXPECT_NEAR(out.q_des[11], -2.696533694, 1e-9);
  EXPECT_EQ(out.tau_ff[4], -33.5);
  EXPECT_EQ(out.qd_des[6], 21.0);
  EXPECT_EQ(out.kp[3], 500.0);
  const SafetyCounters& c = safety.counters();
  EXPECT_EQ(c.commands_clamped, 1u);
  EXPECT_EQ(c.position_clamps, 1u);
  EXPECT_EQ(c.torque_clamps, 1u);
  EXPECT_EQ(c.velocity_clamps, 1u);
  EXPECT_EQ(c.gain_clamps, 1u);
}

TEST(SafetyLayer, NonFiniteOrNegativeGainCommandsAreDroppedAndTheOldOneStays) {
  SafetySettings s = A1Settings();
  s.soft_start_time = 0.0;
  SafetyLayer safety(s);
  ASSERT_EQ(safety.Accept(Standing(), 0.0), CommandVerdict::kAccepted);
  JointTargets bad = Standing();
  bad.tau_ff[2] = std::numeric_limits<double>::quiet_NaN();
  bad.kp.fill(99.0);
  EXPECT_EQ(safety.Accept(bad, 0.002), CommandVerdict::kRejectedNonFinite);
  bad = Standing();
  bad.kd[9] = -1.0;
  EXPECT_EQ(safety.Accept(bad, 0.004), CommandVerdict::kRejectedNegativeGain);
  EXPECT_EQ(safety.counters().commands_rejected, 2u);
  JointTargets out;
  EXPECT_EQ(safety.Output(0.010, &out), SafetyMode::kActive);
  EXPECT_EQ(out.kp[0], 40.0);
  // The rejected ones did not refresh the lease: stale 20 ms after the good one.
  EXPECT_EQ(safety.Output(0.021, &out), SafetyMode::kStale);
}

TEST(SafetyLayer, AcceptAndOutputDoNotAllocate) {
  SafetyLayer safety(A1Settings());
  JointTargets cmd = Standing();
  cmd.q_des[0] = 5.0;
  JointTargets out;
  int clamped = 0;
  clamped += safety.Accept(cmd, 0.0) == CommandVerdict::kClamped;
  safety.Output(0.0, &out);
  testing::AllocationCounter counter;
  for (int i = 1; i < 1000; ++i) {
    clamped += safety.Accept(cmd, i * 0.002) == CommandVerdict::kClamped;
    safety.Output(i * 0.002, &out);
    if (i % 100 == 0) safety.SetEStop(i % 200 == 0);
  }
  EXPECT_EQ(counter.count(), 0);
  EXPECT_EQ(clamped, 1000);
}

}  // namespace
}  // namespace quadmpc::bridge
