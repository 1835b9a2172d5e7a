// Late and early touchdowns through the sensor path: the gait schedule, the foot force
// sensor (one control period of delay, a compliant contact whose force rises over a few
// milliseconds, a calibration offset), the contact estimator with the schedule's prior,
// and back into the schedule. A foot that lands 20 ms after its planned touchdown must be
// seen within 10 ms and held in stance (not swung again); one that lands 20 ms early must
// end its swing at once.
#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <functional>

#include <gtest/gtest.h>

#include "service/control/contact_prior.h"
#include "service/estimation/contact_estimator.h"
#include "service/gait/gait_scheduler.h"

namespace quadmpc::control {
namespace {

using gait::GaitScheduler;
using gait::GaitType;
using gait::LegMode;

constexpr double kTick = 0.002;
constexpr double kLoad = 60.0;       ///< N, a stance foot's share in a trot.
constexpr double kRiseTime = 0.004;  ///< s, 0 → kLoad after touching the ground.
constexpr double kOffset = 12.0;     ///< counts of an unloaded sensor.

/// A foot force sensor on one leg: touches the ground at `touchdown` (s) after each of its
/// liftoffs (relative to the planned touchdown), raw = offset + load ramp, read one tick
/// late (and the scheduler told so).
struct World {
  GaitScheduler scheduler{gait::GaitSchedulerSettings{}, 10};
  estimation::ContactEstimator contacts{Calibrated()};
  std::array<double, 4> raw_now{kOffset, kOffset, kOffset, kOffset};
  std::array<double, 4> raw_delayed{kOffset, kOffset, kOffset, kOffset};
  std::array<double, 4> ground_since{0, 0, 0, 0};  ///< when each foot touched, -1 = up
  double t = 0.0;

  static estimation::ContactSettings Calibrated() {
    estimation::ContactSettings c;
    c.force_offset = {kOffset, kOffset, kOffset, kOffset};
    c.force_gain = {1.0, 1.0, 1.0, 1.0};  // counts are newtons here
    return c;
  }
  /// One tick; `on_ground(leg)` says whether the foot touches the ground now.
  void Tick(const std::function<bool(int)>& on_ground) {
    t += kTick;
    for (int leg = 0; leg < 4; ++leg) {
      const bool down = on_ground(leg);
      if (!down) ground_since[leg] = -1.0;
      if (down && ground_since[leg] < 0) ground_since[leg] = t;
      const double load = down ? kLoad * std::min(1.0, (t - ground_since[leg]) / kRiseTime) : 0.0;
      raw_delayed[leg] = raw_now[leg];
      raw_now[leg] = kOffset + load;
    }
    contacts.Update(raw_delayed, {1.0, 1.0, 1.0, 1.0}, ContactPriorOf(scheduler), kTick);
    scheduler.Update(t, contacts.contact(), kTick);  // the sensor's delay
  }
};

/// Trot from a stand until FL (leg 1) has just lifted off.
void IntoSwingOfFl(World* w, const std::function<bool(int)>& on_ground) {
  w->scheduler.Reset(0.0, gait::MakeGaitPattern(GaitType::kStand, 0.5));
  w->scheduler.Request(gait::MakeGaitPattern(GaitType::kTrot, 0.4));
  for (int k = 0; k < 500 && !(w->scheduler.leg(1).lifted_off && k > 200); ++k) w->Tick(on_ground);
  ASSERT_TRUE(w->scheduler.leg(1).in_air());
}

TEST(TouchdownDetection, LateTouchdownIsSeenWithinTenMsAndHeldInStance) {
  World w;
  double planned = 1e9;
  // Every foot lands as planned, except FL's next touchdown, 20 ms late.
  auto ground = [&](int leg) {
    const gait::LegState& l = w.scheduler.leg(leg);
    if (leg == 1 && l.in_air()) return w.t >= planned + 0.020;
    return !l.in_air() || w.t >= l.touchdown_time;
  };
  auto planned_ground = [&](int leg) {
    const gait::LegState& l = w.scheduler.leg(leg);
    return !l.in_air() || w.t >= l.touchdown_time;
  };
  IntoSwingOfFl(&w, planned_ground);
  planned = w.scheduler.leg(1).touchdown_time;
  // (Touchdowns as planned are seen a few ms after the planned time, through the sensor's
  // delay and the force's rise: within gait.late_count_after they are not counted late.)
  const std::int64_t late_before = w.scheduler.counters().late[1];
  double stance_at = -1.0;
  while (w.t < planned + 0.2 && stance_at < 0) {
    w.Tick(ground);
    if (w.scheduler.leg(1).mode == LegMode::kStance) stance_at = w.t;
  }
  ASSERT_GT(stance_at, 0.0) << "never in stance";
  EXPECT_EQ(w.scheduler.counters().late[1] - late_before, 1)
      << "it became late at its planned touchdown";
  EXPECT_EQ(w.scheduler.counters().late_timeout[1], 0) << "ended by contact, not by the timeout";
  const double delay = stance_at - (planned + 0.020);
  EXPECT_GE(delay, 0.0);
  EXPECT_LE(delay, 0.010) << "detected " << delay * 1e3 << " ms after it landed";
  std::printf("late touchdown: in stance %.1f ms after the foot landed\n", delay * 1e3);
  // Its stance is dated back by the sensor's delay: it starts within a tick of the landing
  // (the force's rise), so its touchdown force ramp runs from when the foot landed.
  const double start_after_landing = w.scheduler.leg(1).stance_start_time - w.ground_since[1];
  EXPECT_GE(start_after_landing, -1e-9);
  EXPECT_LE(start_after_landing, kTick + 1e-9);
  // Held in stance: it does not lift off again before the next planned liftoff.
  const double held_until = w.t + 0.1;
  while (w.t < held_until) {
    w.Tick(ground);
    ASSERT_EQ(w.scheduler.leg(1).mode, LegMode::kStance) << "swung again at t=" << w.t;
  }
}

TEST(TouchdownDetection, EarlyTouchdownEndsTheSwingAtOnce) {
  World w;
  double planned = 1e9;
  auto ground = [&](int leg) {
    const gait::LegState& l = w.scheduler.leg(leg);
    if (leg == 1 && l.in_air()) return w.t >= planned - 0.020;
    return !l.in_air() || w.t >= l.touchdown_time;
  };
  IntoSwingOfFl(&w, [&](int leg) {
    const gait::LegState& l = w.scheduler.leg(leg);
    return !l.in_air() || w.t >= l.touchdown_time;
  });
  planned = w.scheduler.leg(1).touchdown_time;
  double stance_at = -1.0;
  while (w.t < planned && stance_at < 0) {
    w.Tick(ground);
    if (w.scheduler.leg(1).mode == LegMode::kStance) stance_at = w.t;
  }
  ASSERT_GT(stance_at, 0.0) << "still in swing at the planned touchdown";
  EXPECT_TRUE(w.scheduler.counters().early[1] == 1) << "counted as early";
  const double delay = stance_at - (planned - 0.020);
  EXPECT_GE(delay, 0.0);
  EXPECT_LE(delay, 0.010) << "detected " << delay * 1e3 << " ms after it landed";
  std::printf("early touchdown: in stance %.1f ms after the foot landed\n", delay * 1e3);
  // Dated back by the sensor's delay; the second sample an early touchdown needs is not.
  const double start_after_landing = w.scheduler.leg(1).stance_start_time - w.ground_since[1];
  EXPECT_GE(start_after_landing, -1e-9);
  EXPECT_LE(start_after_landing, 2 * kTick + 1e-9);
}

TEST(TouchdownDetection, AScuffMidSwingIsNotAContact) {
  World w;
  auto planned_ground = [&](int leg) {
    const gait::LegState& l = w.scheduler.leg(leg);
    return !l.in_air() || w.t >= l.touchdown_time;
  };
  IntoSwingOfFl(&w, planned_ground);
  // FL brushes the ground for two ticks at 30 % of its swing (before an early touchdown is
  // plausible): the force reaches 30 N, above the threshold for a foot expected down,
  // below the one for a foot in the air.
  bool brushed = false;
  double brush_start = -1.0;
  while (w.scheduler.leg(1).in_air() && w.t < 10.0) {
    const double progress = w.scheduler.SwingProgress(1);
    if (brush_start < 0 && progress > 0.3) brush_start = w.t;
    w.Tick([&](int leg) {
      if (leg == 1) return brush_start >= 0 && w.t <= brush_start + 2 * kTick + 1e-9;
      return planned_ground(leg);
    });
    brushed = brushed || w.raw_now[1] > kOffset;
    if (progress > 0.3 && progress < 0.5) {
      ASSERT_EQ(w.scheduler.leg(1).mode, LegMode::kSwing) << "a scuff ended the swing";
    }
  }
  EXPECT_TRUE(brushed);
  EXPECT_EQ(w.scheduler.counters().early[1], 0);
}

}  // namespace
}  // namespace quadmpc::control
