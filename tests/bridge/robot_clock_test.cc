// RobotClock: SensorState stamps from the robot's 32-bit µs tick, with its guards.
#include "bridge/core/robot_clock.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>

namespace quadmpc::bridge {
namespace {

constexpr std::uint32_t kPeriodUs = 2000;  // 500 Hz
constexpr double kPeriodS = 0.002;
constexpr int kProven = 600;  // states past the first rate window (1 s = 500 states)

/// Feeds `count` states of a µs tick from `tick`, received on time from `received`;
/// returns the last stamp.
double Feed(RobotClock* clock, std::uint32_t* tick, double* received, int count) {
  double stamp = 0.0;
  for (int i = 0; i < count; ++i) {
    stamp = clock->Stamp(*tick, *received);
    *tick += kPeriodUs;
    *received += kPeriodS;
  }
  return stamp;
}

TEST(RobotClock, StampsFollowTheTickNotTheReceptionJitter) {
  RobotClock clock;
  const std::uint32_t first = 7'000'000;
  EXPECT_DOUBLE_EQ(clock.Stamp(first, 100.0), 7.0) << "the first stamp is the tick";
  double offset = 0.0;
  for (int i = 1; i <= 2000; ++i) {
    const double jitter = (i % 3 == 0) ? 0.0015 : -0.0004;  // reception 1.5 ms late / early
    const double stamp = clock.Stamp(first + i * kPeriodUs, 100.0 + kPeriodS * i + jitter);
    // Until the tick's rate is proven (the first second) steps are reception intervals.
    if (i == kProven) offset = stamp - (7.0 + kPeriodS * i);
    if (i > kProven) { ASSERT_NEAR(stamp - (7.0 + kPeriodS * i), offset, 1e-9) << i; }
  }
  EXPECT_LE(std::abs(offset), 0.002) << "within the reception jitter of the tick";
  EXPECT_EQ(clock.discontinuities(), 0u);
  EXPECT_FALSE(clock.on_reception_clock());
}

TEST(RobotClock, ATickWrapIsOneMoreStep) {
  RobotClock clock;
  std::uint32_t tick = 0xFFFFFFFFu - 999u - kProven * kPeriodUs;  // wraps after kProven states
  double received = 1.0;
  const double before = Feed(&clock, &tick, &received, kProven + 1);
  const double after = Feed(&clock, &tick, &received, 1);  // the wrapped tick
  EXPECT_LT(tick, 10'000u) << "the counter wrapped";
  EXPECT_NEAR(after - before, kPeriodS, 1e-9);
  EXPECT_EQ(clock.discontinuities(), 0u);
}

TEST(RobotClock, ATickThatJumpsOrGoesBackIsBridgedWithTheReceptionInterval) {
  RobotClock clock;
  std::uint32_t tick = 1'000'000;
  double received = 10.0;
  const double stamp = Feed(&clock, &tick, &received, kProven);
  const double after_restart = clock.Stamp(500, received);  // a board restart: tick near 0
  EXPECT_NEAR(after_restart - stamp, kPeriodS, 1e-9) << "the reception interval";
  const double after_jump = clock.Stamp(10'000'500, received + kPeriodS);  // 10 s ahead
  EXPECT_NEAR(after_jump - after_restart, kPeriodS, 1e-9);
  const double frozen = clock.Stamp(10'000'500, received + 2 * kPeriodS);  // frozen
  EXPECT_GT(frozen, after_jump) << "the stamp still moves forward";
  EXPECT_EQ(clock.discontinuities(), 3u);
  EXPECT_NEAR(clock.Stamp(10'002'500, received + 3 * kPeriodS) - frozen, kPeriodS, 1e-9)
      << "then the tick's steps again";
  EXPECT_EQ(clock.discontinuities(), 3u);
}

TEST(RobotClock, ATickThatIsNotMicrosecondsStaysOnTheReceptionClock) {
  RobotClock clock;
  // A millisecond counter read as µs: 2 "µs" per 2 ms state, 1/1000 of the real rate.
  double stamp = clock.Stamp(0, 0.0);
  for (int i = 1; i <= 1000; ++i) {
    const double next = clock.Stamp(2 * i, kPeriodS * i);
    ASSERT_NEAR(next - stamp, kPeriodS, 1e-9) << "reception intervals, never 2 us, at " << i;
    stamp = next;
  }
  EXPECT_TRUE(clock.on_reception_clock());
  EXPECT_EQ(clock.discontinuities(), 1u);
}

}  // namespace
}  // namespace quadmpc::bridge
