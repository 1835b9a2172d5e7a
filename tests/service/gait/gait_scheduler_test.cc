#include "service/gait/gait_scheduler.h"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "tests/support/alloc_counter.h"

namespace quadmpc::gait {
namespace {

constexpr double kTick = 0.002;

// What an ideal contact sensor reports at the next tick when the ground is exactly
// where the plan expects it: down in stance, and from the planned touchdown on.
std::array<bool, kNumLegs> PlannedContact(const GaitScheduler& s) {
  const double t_next = s.time() + kTick;
  std::array<bool, kNumLegs> c;
  for (int i = 0; i < kNumLegs; ++i) {
    c[i] = !s.leg(i).in_air() || t_next + 1e-7 >= s.leg(i).touchdown_time;
  }
  return c;
}

// Runs `seconds` of ticks with the contact sensor reporting what the plan says.
void RunTicks(GaitScheduler* s, double* t, double seconds) {
  const int n = static_cast<int>(std::lround(seconds / kTick));
  for (int k = 0; k < n; ++k) {
    *t += kTick;
    s->Update(*t, PlannedContact(*s));
  }
}

TEST(GaitScheduler, StandToTrotStartsAtOnceAndHasDutyHalf) {
  GaitScheduler s(GaitSchedulerSettings{}, 20);
  double t = 0.0;
  s.Reset(t, MakeGaitPattern(GaitType::kStand, 0.5));
  RunTicks(&s, &t, 0.1);
  EXPECT_TRUE(s.AllStance());
  s.Request(MakeGaitPattern(GaitType::kTrot, 0.36));
  t += kTick;
  s.Update(t, PlannedContact(s));
  EXPECT_EQ(s.pattern().type, GaitType::kTrot);
  // FL and RR (offset 0.5) lift off at once; FR and RL stay down.
  EXPECT_TRUE(s.leg(1).in_air());
  EXPECT_TRUE(s.leg(2).in_air());
  EXPECT_FALSE(s.leg(0).in_air());
  EXPECT_FALSE(s.leg(3).in_air());

  RunTicks(&s, &t, 0.72);  // settle two cycles
  std::array<int, kNumLegs> stance{0, 0, 0, 0};
  int overlap_ticks = 0;
  const int n = static_cast<int>(std::lround(3 * 0.36 / kTick));
  for (int k = 0; k < n; ++k) {
    t += kTick;
    s.Update(t, PlannedContact(s));
    for (int i = 0; i < kNumLegs; ++i) stance[i] += !s.leg(i).in_air();
    for (int i = 0; i < kNumLegs; ++i) EXPECT_NE(s.leg(i).mode, LegMode::kLate);
    EXPECT_EQ(s.leg(0).in_air(), s.leg(3).in_air());
    EXPECT_EQ(s.leg(1).in_air(), s.leg(2).in_air());
    overlap_ticks += s.leg(0).in_air() == s.leg(1).in_air();
  }
  // The pairs alternate; at a handover both may be down for at most one tick.
  EXPECT_LE(overlap_ticks, 6);
  for (int i = 0; i < kNumLegs; ++i) EXPECT_NEAR(static_cast<double>(stance[i]) / n, 0.5, 0.02);
}

// The predicted contact table equals the schedule the legs then actually follow,
// through a pending gait change.
TEST(GaitScheduler, PredictionMatchesExecution) {
  for (GaitType next :
       {GaitType::kPace, GaitType::kBound, GaitType::kWalk, GaitType::kGallop, GaitType::kStand}) {
    GaitScheduler s(GaitSchedulerSettings{}, 40);
    double t = 0.0;
    s.Reset(t, MakeGaitPattern(GaitType::kTrot, 0.36));
    RunTicks(&s, &t, 0.5);
    // The gallop at duty 0.4 (its default before issue 20): at its default 0.6 every
    // liftoff of a T = 0.4 s gallop falls on a 30 ms step boundary, where the one-tick
    // shift below flips a whole row (4 rows).
    s.Request(next == GaitType::kGallop ? MakeGaitPattern(next, 0.4, 0.4)
                                        : MakeGaitPattern(next, 0.4));
    const double dt = 0.03;
    const int steps = 40;
    HorizonSchedule h;
    s.PredictHorizon(dt, steps, &h);
    ASSERT_EQ(h.steps, steps);
    std::vector<std::array<bool, kNumLegs>> actual;
    const int ticks_per_step = static_cast<int>(std::lround(dt / kTick));
    for (int k = 0; k < steps; ++k) {
      actual.push_back(PlannedContact(s));
      RunTicks(&s, &t, ticks_per_step * kTick);
    }
    int mismatches = 0;
    for (int k = 0; k < steps; ++k) {
      for (int i = 0; i < kNumLegs; ++i) mismatches += h.contact(k, i) != actual[k][i];
    }
    // Events may shift by one 2 ms tick; with 30 ms steps nothing should differ.
    EXPECT_EQ(mismatches, 0) << ToString(next);
    EXPECT_EQ(s.pattern().type, next);
  }
}

TEST(GaitScheduler, TouchdownsAndStanceIndex) {
  GaitScheduler s(GaitSchedulerSettings{}, 30);
  double t = 0.0;
  s.Reset(t, MakeGaitPattern(GaitType::kTrot, 0.36));
  RunTicks(&s, &t, 0.4);
  HorizonSchedule h;
  s.PredictHorizon(0.03, 24, &h);  // 0.72 s = two cycles: two touchdowns per leg
  for (int i = 0; i < kNumLegs; ++i) {
    EXPECT_EQ(h.num_touchdowns[i], 2) << i;
    EXPECT_NEAR(h.touchdowns[i][1].time - h.touchdowns[i][0].time, 0.36, 2 * kTick);
    EXPECT_NEAR(h.touchdowns[i][0].stance_duration, 0.18, 1e-12);
    for (int k = 0; k < h.steps; ++k) {
      EXPECT_EQ(h.contact(k, i), h.stance_index(k, i) >= 0);
      const double tk = h.t0 + k * h.dt;
      if (h.stance_index(k, i) >= 1) {
        EXPECT_GE(tk, h.touchdowns[i][h.stance_index(k, i) - 1].time - 1e-9);
      }
    }
  }
}

// A change of gait at any moment never makes a leg swing much shorter than nominal nor
// lift off after a very short stance; swings keep their own timing.
TEST(GaitScheduler, GaitChangesAreBlended) {
  const GaitType order[] = {GaitType::kTrot, GaitType::kPace,  GaitType::kBound, GaitType::kGallop,
                            GaitType::kWalk, GaitType::kPronk, GaitType::kTrot,  GaitType::kStand};
  GaitSchedulerSettings settings;
  GaitScheduler s(settings, 10);
  double t = 0.0;
  s.Reset(t, MakeGaitPattern(GaitType::kStand, 0.5));
  std::array<double, kNumLegs> stance_start{-1e9, -1e9, -1e9, -1e9};  // stood since Reset
  double min_swing_ratio = 1e9, min_stance_ratio = 1e9;
  int swings = 0;
  for (int j = 0; j < 8; ++j) {
    s.Request(MakeGaitPattern(order[j], 0.3 + 0.03 * j));
    const int n = static_cast<int>(std::lround((0.77 + 0.013 * j) / kTick));  // off-boundary
    for (int k = 0; k < n; ++k) {
      t += kTick;
      const GaitPattern before = s.pattern();
      s.Update(t, PlannedContact(s));
      for (int i = 0; i < kNumLegs; ++i) {
        const LegState& leg = s.leg(i);
        if (leg.lifted_off) {
          ++swings;
          const double stance = t - stance_start[i];
          min_stance_ratio = std::min(min_stance_ratio, stance / s.pattern().stance_duration());
          min_swing_ratio =
              std::min(min_swing_ratio, leg.swing_duration() / s.pattern().swing_duration());
        }
        if (leg.touched_down) stance_start[i] = leg.stance_start_time;
      }
      (void)before;
    }
  }
  EXPECT_GT(swings, 40);
  EXPECT_GE(min_swing_ratio, 1.0 - settings.liftoff_window - 0.02);
  EXPECT_GE(min_stance_ratio, settings.min_stance_fraction - 0.02);
  EXPECT_EQ(s.pattern().type, GaitType::kStand);
  EXPECT_TRUE(s.AllStance());
}

TEST(GaitScheduler, ChangeWaitsForCycleBoundary) {
  GaitScheduler s(GaitSchedulerSettings{}, 10);
  double t = 0.0;
  s.Reset(t, MakeGaitPattern(GaitType::kTrot, 0.4));
  RunTicks(&s, &t, 0.1);  // phase 0.25
  s.Request(MakeGaitPattern(GaitType::kPace, 0.4));
  EXPECT_TRUE(s.has_pending());
  RunTicks(&s, &t, 0.28);  // phase 0.95
  EXPECT_EQ(s.pattern().type, GaitType::kTrot);
  RunTicks(&s, &t, 0.04);  // crosses 1
  EXPECT_EQ(s.pattern().type, GaitType::kPace);
  EXPECT_FALSE(s.has_pending());
  EXPECT_NEAR(s.phase(), 0.05, 0.006);
  // Requesting the active pattern cancels a pending one.
  s.Request(MakeGaitPattern(GaitType::kBound, 0.4));
  s.Request(MakeGaitPattern(GaitType::kPace, 0.4));
  EXPECT_FALSE(s.has_pending());
}

// Puts leg FL (1) mid-swing of a trot and returns the time.
double IntoSwing(GaitScheduler* s, double progress) {
  double t = 0.0;
  s->Reset(t, MakeGaitPattern(GaitType::kStand, 0.5));
  s->Request(MakeGaitPattern(GaitType::kTrot, 0.4));
  t += kTick;
  s->Update(t, PlannedContact(*s));
  EXPECT_TRUE(s->leg(1).in_air());
  while (s->SwingProgress(1) < progress) {
    t += kTick;
    s->Update(t, PlannedContact(*s));
  }
  return t;
}

TEST(GaitScheduler, EarlyContactBecomesStance) {
  GaitScheduler s(GaitSchedulerSettings{}, 10);
  double t = IntoSwing(&s, 0.2);
  std::array<bool, kNumLegs> contact = PlannedContact(s);
  contact[1] = true;  // scuff near liftoff: ignored
  t += kTick;
  s.Update(t, contact);
  EXPECT_EQ(s.leg(1).mode, LegMode::kSwing);
  EXPECT_EQ(s.counters().early[1], 0);

  t = IntoSwing(&s, 0.7);
  contact = PlannedContact(s);
  contact[1] = true;
  t += kTick;
  s.Update(t, contact);
  EXPECT_EQ(s.leg(1).mode, LegMode::kStance);
  EXPECT_TRUE(s.leg(1).early_touchdown);
  EXPECT_TRUE(s.leg(1).touched_down);
  EXPECT_EQ(s.counters().early[1], 1);
  EXPECT_NEAR(s.leg(1).stance_start_time, t, 1e-12);
  // Its diagonal partner RR is unaffected.
  EXPECT_EQ(s.leg(2).mode, LegMode::kSwing);
}

TEST(GaitScheduler, LateContactKeepsReachingThenStance) {
  GaitSchedulerSettings settings;
  settings.late_timeout = 0.1;
  GaitScheduler s(settings, 10);
  double t = IntoSwing(&s, 0.5);
  const double planned = s.leg(1).touchdown_time;
  while (t < planned + 0.01) {
    std::array<bool, kNumLegs> contact = PlannedContact(s);
    contact[1] = false;
    t += kTick;
    s.Update(t, contact);
  }
  EXPECT_EQ(s.leg(1).mode, LegMode::kLate);
  EXPECT_EQ(s.counters().late[1], 1);
  // The prediction: no force now, touchdown on the next step.
  HorizonSchedule h;
  s.PredictHorizon(0.03, 5, &h);
  EXPECT_FALSE(h.contact(0, 1));
  EXPECT_TRUE(h.contact(1, 1));
  // Contact arrives: stance, flagged.
  std::array<bool, kNumLegs> contact = PlannedContact(s);
  contact[1] = true;
  t += kTick;
  s.Update(t, contact);
  EXPECT_EQ(s.leg(1).mode, LegMode::kStance);
  EXPECT_TRUE(s.leg(1).late_touchdown);
  EXPECT_EQ(s.counters().late_timeout[1], 0);

  // Never any contact: stance after the timeout, counted.
  t = IntoSwing(&s, 0.5);
  const double planned2 = s.leg(1).touchdown_time;
  while (s.leg(1).mode != LegMode::kStance) {
    std::array<bool, kNumLegs> none = PlannedContact(s);
    none[1] = false;
    t += kTick;
    s.Update(t, none);
    ASSERT_LT(t, planned2 + 1.0);
  }
  EXPECT_NEAR(t - planned2, settings.late_timeout, 2 * kTick);
  EXPECT_EQ(s.counters().late_timeout[1], 1);
}

// A touchdown sensed a few ms after its planned time (sensing latency) is not counted
// late; one later than late_count_after is, once.
TEST(GaitScheduler, LateIsCountedAfterLateCountAfter) {
  GaitSchedulerSettings settings;
  settings.late_count_after = 0.006;
  for (const double lateness : {0.004, 0.010}) {
    GaitScheduler s(settings, 10);
    double t = IntoSwing(&s, 0.5);
    const double planned = s.leg(1).touchdown_time;
    std::array<bool, kNumLegs> contact{};
    while (t < planned + lateness - 1e-9) {
      contact = PlannedContact(s);
      contact[1] = false;
      t += kTick;
      s.Update(t, contact);
    }
    contact = PlannedContact(s);
    contact[1] = true;
    t += kTick;
    s.Update(t, contact);
    EXPECT_EQ(s.leg(1).mode, LegMode::kStance);
    EXPECT_EQ(s.counters().late[1], lateness > settings.late_count_after ? 1 : 0)
        << "landed " << lateness * 1e3 << " ms late";
  }
}

// Contacts that describe the feet `contact_age` ago (a sensor's delay): a foot that
// landed 4 ms after its plan, seen 4 ms later still, is judged 4 ms late (not counted),
// and its stance starts when it landed; without the age the same flags read 8 ms late.
TEST(GaitScheduler, ContactAgeDatesTheTouchdownBack) {
  GaitSchedulerSettings settings;
  settings.late_count_after = 0.006;
  constexpr double kAge = 2 * kTick;
  for (const double age : {0.0, kAge}) {
    GaitScheduler s(settings, 10);
    double t = IntoSwing(&s, 0.5);
    const double landed = s.leg(1).touchdown_time + 0.004;
    std::array<bool, kNumLegs> contact{};
    do {
      t += kTick;
      contact = PlannedContact(s);
      contact[1] = t - kAge >= landed - 1e-9;  // what a sensor kAge behind reports
      s.Update(t, contact, age);
    } while (s.leg(1).mode != LegMode::kStance && t < landed + 0.1);
    ASSERT_EQ(s.leg(1).mode, LegMode::kStance);
    EXPECT_TRUE(s.leg(1).late_touchdown);
    EXPECT_EQ(s.counters().late[1], age > 0.0 ? 0 : 1) << "age " << age;
    EXPECT_NEAR(s.leg(1).stance_start_time, t - age, 1e-12);
    EXPECT_NEAR(s.leg(1).stance_start_time, age > 0.0 ? landed : landed + kAge, kTick + 1e-9);
  }
  // An early touchdown's stance is dated back too; a negative age counts as none.
  GaitScheduler s(settings, 10);
  double t = IntoSwing(&s, 0.7);
  std::array<bool, kNumLegs> contact = PlannedContact(s);
  contact[1] = true;
  t += kTick;
  s.Update(t, contact, kAge);
  EXPECT_TRUE(s.leg(1).early_touchdown);
  EXPECT_NEAR(s.leg(1).stance_start_time, t - kAge, 1e-12);
  t = IntoSwing(&s, 0.7);
  contact = PlannedContact(s);
  contact[1] = true;
  t += kTick;
  s.Update(t, contact, -1.0);
  EXPECT_NEAR(s.leg(1).stance_start_time, t, 1e-12);
}

TEST(GaitScheduler, IgnoresTimeGoingBackwards) {
  GaitScheduler s(GaitSchedulerSettings{}, 10);
  double t = IntoSwing(&s, 0.3);
  const double phase = s.phase();
  s.Update(t - 0.1, PlannedContact(s));
  s.Update(std::nan(""), PlannedContact(s));
  EXPECT_EQ(s.phase(), phase);
  EXPECT_EQ(s.time(), t);
}

TEST(GaitScheduler, UpdateAndPredictDoNotAllocate) {
  GaitScheduler s(GaitSchedulerSettings{}, 20);
  double t = 0.0;
  s.Reset(t, MakeGaitPattern(GaitType::kTrot, 0.36));
  HorizonSchedule h;
  s.PredictHorizon(0.03, 20, &h);  // sizes h
  testing::AllocationCounter counter;
  for (int k = 0; k < 500; ++k) {
    t += kTick;
    s.Update(t, PlannedContact(s));
    if (k % 15 == 0) s.PredictHorizon(0.03, 20, &h);
    if (k == 250) s.Request(MakeGaitPattern(GaitType::kBound, 0.3));
  }
  EXPECT_EQ(counter.count(), 0);
}

}  // namespace
}  // namespace quadmpc::gait
