#include "service/estimation/contact_estimator.h"

#include <gtest/gtest.h>

namespace quadmpc::estimation {
namespace {

/// Calves vertical: the reading is the normal force.
constexpr std::array<double, 4> kUpright{1.0, 1.0, 1.0, 1.0};

ContactPrior Expect(bool stance) {
  ContactPrior p;
  p.expect_stance.fill(stance);
  return p;
}

TEST(ContactEstimator, ThresholdDependsOnWhatTheScheduleExpects) {
  ContactSettings settings;
  settings.force_gain = {1.0, 1.0, 1.0, 1.0};
  ContactEstimator c(settings);
  const double between = 0.5 * (settings.force_on_stance + settings.force_on_swing);
  c.Update({between, between, between, between}, kUpright, Expect(false), 0.002);
  EXPECT_FALSE(c.contact()[0]) << "a scuff in the air is not a touchdown";
  c.Update({between, between, between, between}, kUpright, Expect(true), 0.002);
  EXPECT_TRUE(c.contact()[0]) << "where the plan expects the foot down, the first rise is";
}

TEST(ContactEstimator, HysteresisAndCalibration) {
  ContactSettings settings;
  settings.force_offset = {100.0, 100.0, 100.0, 100.0};
  settings.force_gain = {0.5, 0.5, 0.5, 0.5};
  settings.offset_tracking_time = 0.0;
  ContactEstimator c(settings);
  EXPECT_DOUBLE_EQ(c.Calibrate(1, 140.0), 20.0);
  c.Update({200, 200, 200, 200}, kUpright, Expect(true), 0.002);  // 50 N
  EXPECT_TRUE(c.contact()[2]);
  c.Update({110, 110, 110, 110}, kUpright, Expect(true), 0.002);  // 5 N: above force_off (4 N)
  EXPECT_TRUE(c.contact()[2]);
  c.Update({106, 106, 106, 106}, kUpright, Expect(true), 0.002);  // 3 N
  EXPECT_FALSE(c.contact()[2]);
  c.Update({114, 114, 114, 114}, kUpright, Expect(true),
           0.002);  // 7 N: below force_on_stance (8 N)
  EXPECT_FALSE(c.contact()[2]);
}

TEST(ContactEstimator, AFootPlannedInTheAirIsLetGoAtOnce) {
  ContactSettings settings;
  settings.force_gain = {1.0, 1.0, 1.0, 1.0};
  ContactEstimator c(settings);
  c.Update({60, 60, 60, 60}, kUpright, Expect(true), 0.002);
  ASSERT_TRUE(c.contact()[1]);
  // Its swing begins with 20 N still on the sensor: above force_off, but the foot is
  // already on its way up.
  c.Update({20, 20, 20, 20}, kUpright, Expect(false), 0.002);
  EXPECT_FALSE(c.contact()[1]);
  c.Update({60, 60, 60, 60}, kUpright, Expect(false), 0.002);
  EXPECT_TRUE(c.contact()[1]) << "a firm force is an early touchdown";
}

TEST(ContactEstimator, AnEarlyTouchdownNeedsTwoSamples) {
  ContactSettings settings;
  settings.force_gain = {1.0, 1.0, 1.0, 1.0};
  ContactEstimator c(settings);
  ContactPrior late_swing = Expect(true);  // past half its swing: a touchdown is plausible
  late_swing.in_swing.fill(true);
  c.Update({20, 0, 20, 0}, kUpright, late_swing, 0.002);
  EXPECT_FALSE(c.contact()[0]) << "one noisy sample does not end a swing";
  c.Update({20, 20, 0, 0}, kUpright, late_swing, 0.002);
  EXPECT_TRUE(c.contact()[0]) << "two in a row do";
  EXPECT_FALSE(c.contact()[1]);
  EXPECT_FALSE(c.contact()[2]);
  ContactEstimator planned(settings);
  planned.Update({20, 20, 20, 20}, kUpright, Expect(true), 0.002);
  EXPECT_TRUE(planned.contact()[0]) << "where the plan has the foot down, at once";
}

TEST(ContactEstimator, AReadingAlongASteepCalfIsScaledUp) {
  ContactSettings settings;
  settings.force_gain = {1.0, 1.0, 1.0, 1.0};
  ContactEstimator c(settings);
  // 30 N on a calf 60 degrees from vertical reads 15 N along it.
  c.Update({15, 15, 15, 15}, {0.5, 0.5, 0.1, 1.0}, Expect(true), 0.002);
  EXPECT_DOUBLE_EQ(c.force()[0], 30.0);
  EXPECT_DOUBLE_EQ(c.force()[2], 30.0) << "at most 2 x (calf near horizontal)";
  EXPECT_DOUBLE_EQ(c.force()[3], 15.0);
  settings.force_along_calf = false;
  ContactEstimator plain(settings);
  plain.Update({15, 15, 15, 15}, {0.5, 0.5, 0.1, 1.0}, Expect(true), 0.002);
  EXPECT_DOUBLE_EQ(plain.force()[0], 15.0);
}

TEST(ContactEstimator, OffsetIsTrackedInMidSwingOnly) {
  ContactSettings settings;
  settings.force_gain = {1.0, 1.0, 1.0, 1.0};
  settings.offset_tracking_time = 0.1;
  ContactEstimator c(settings);
  ContactPrior swing = Expect(false);
  swing.mid_swing.fill(true);
  for (int k = 0; k < 500; ++k) c.Update({7, 7, 7, 7}, kUpright, swing, 0.002);
  EXPECT_NEAR(c.offset()[0], 7.0, 0.01);
  for (int k = 0; k < 500; ++k) c.Update({12, 12, 12, 12}, kUpright, Expect(true), 0.002);
  EXPECT_NEAR(c.offset()[0], 7.0, 0.01) << "not tracked while the foot may carry load";
  c.Reset();
  EXPECT_EQ(c.offset()[0], 0.0);
}

TEST(ContactEstimator, TheFirstSwingLearnsTheOffset) {
  ContactSettings settings;  // 0.2 N per count
  settings.offset_tracking_time = 0.1;
  ContactEstimator c(settings);
  ContactPrior swing = Expect(false);
  swing.mid_swing.fill(true);
  // 10 samples (20 ms, a pronk's mid-flight) of a foot whose zero is 50 counts (10 N), +-3.
  for (int k = 0; k < 10; ++k) {
    const double raw = 50.0 + (k % 2 ? 3.0 : -3.0);
    c.Update({raw, raw, raw, raw}, kUpright, swing, 0.002);
  }
  EXPECT_NEAR(c.offset()[0], 50.0, 0.5) << "the mean, not 18 % of the way (a 0.1 s low-pass)";
  ContactPrior late_swing = Expect(true);
  late_swing.in_swing.fill(true);
  c.Update({52, 52, 52, 52}, kUpright, late_swing, 0.002);  // 0.4 N (8.6 N off 9 counts)
  c.Update({52, 52, 52, 52}, kUpright, late_swing, 0.002);
  EXPECT_FALSE(c.contact()[0]) << "an unloaded foot late in its swing is no touchdown";
  // Past offset_tracking_time: a low-pass (0.002 / 0.1 of the way per sample).
  for (int k = 0; k < 50; ++k) c.Update({50, 50, 50, 50}, kUpright, swing, 0.002);
  c.Update({150, 150, 150, 150}, kUpright, swing, 0.002);
  EXPECT_NEAR(c.offset()[0], 52.0, 0.5);
  c.Reset();
  for (int k = 0; k < 3; ++k) c.Update({-20, -20, -20, -20}, kUpright, swing, 0.002);
  EXPECT_DOUBLE_EQ(c.offset()[0], -20.0) << "after a reset, learned afresh";
}

}  // namespace
}  // namespace quadmpc::estimation
