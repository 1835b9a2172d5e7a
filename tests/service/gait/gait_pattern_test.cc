#include "service/gait/gait_pattern.h"

#include <gtest/gtest.h>

namespace quadmpc::gait {
namespace {

constexpr int kFR = 0, kFL = 1, kRR = 2, kRL = 3;

// Fraction of a cycle leg i is in stance, by sampling the phase.
double SampledDuty(const GaitPattern& p, int leg) {
  const int n = 10000;
  int stance = 0;
  for (int k = 0; k < n; ++k) stance += NominalStance(p, leg, (k + 0.5) / n);
  return static_cast<double>(stance) / n;
}

// Global phase of leg i's touchdown (first sample where it switches swing → stance).
double SampledTouchdown(const GaitPattern& p, int leg) {
  const int n = 10000;
  for (int k = 0; k < n; ++k) {
    const double cur = (k + 0.5) / n;
    const double prev = cur - 1.0 / n < 0 ? cur - 1.0 / n + 1.0 : cur - 1.0 / n;
    if (NominalStance(p, leg, cur) && !NominalStance(p, leg, prev))
      return static_cast<double>(k) / n;
  }
  return -1.0;
}

TEST(GaitPattern, NamesRoundTrip) {
  for (int i = 0; i < kNumGaitTypes; ++i) {
    GaitType t = GaitType::kStand, parsed = GaitType::kGallop;
    t = static_cast<GaitType>(i);
    ASSERT_TRUE(ParseGaitType(ToString(t), &parsed));
    EXPECT_EQ(parsed, t);
  }
  GaitType untouched = GaitType::kPace;
  EXPECT_FALSE(ParseGaitType("canter", &untouched));
  EXPECT_EQ(untouched, GaitType::kPace);
}

TEST(GaitPattern, DutyFactorsBySampling) {
  const struct {
    GaitType type;
    double duty;
  } cases[] = {{GaitType::kStand, 1.0}, {GaitType::kTrot, 0.5},  {GaitType::kWalk, 0.75},
               {GaitType::kPace, 0.5},  {GaitType::kBound, 0.5}, {GaitType::kPronk, 0.7},
               {GaitType::kGallop, 0.6}};
  for (const auto& c : cases) {
    const GaitPattern p = MakeGaitPattern(c.type, 0.4);
    for (int leg = 0; leg < kNumLegs; ++leg) {
      EXPECT_NEAR(SampledDuty(p, leg), c.duty, 2e-4) << ToString(c.type) << " leg " << leg;
    }
    EXPECT_NEAR(p.stance_duration() + p.swing_duration(), 0.4, 1e-12);
  }
}

// A duty factor of the settings: every leg still touches down at its phase, and stays
// down d·T; the stand gait stays all stance.
TEST(GaitPattern, DutyFromTheSettings) {
  const GaitPattern pronk = MakeGaitPattern(GaitType::kPronk, 0.3, 0.7);
  const GaitPattern gallop = MakeGaitPattern(GaitType::kGallop, 0.3, 0.6);
  const GaitPattern gallop_default = MakeGaitPattern(GaitType::kGallop, 0.3);
  for (int leg = 0; leg < kNumLegs; ++leg) {
    EXPECT_NEAR(SampledDuty(pronk, leg), 0.7, 2e-4) << leg;
    EXPECT_NEAR(SampledDuty(gallop, leg), 0.6, 2e-4) << leg;
    EXPECT_NEAR(SampledTouchdown(gallop, leg), SampledTouchdown(gallop_default, leg), 1e-3) << leg;
  }
  EXPECT_NEAR(pronk.stance_duration(), 0.21, 1e-12);
  EXPECT_EQ(MakeGaitPattern(GaitType::kStand, 0.5, 0.6).duty, 1.0);
  const std::array<double, kNumGaitTypes> duties = kDefaultDuty;
  for (int i = 0; i < kNumGaitTypes; ++i) {
    const auto type = static_cast<GaitType>(i);
    EXPECT_EQ(duties[i], MakeGaitPattern(type, 0.4).duty) << ToString(type);
  }
}

TEST(GaitPattern, PairsMoveTogether) {
  auto same = [](GaitType type, int a, int b) {
    const GaitPattern p = MakeGaitPattern(type, 0.4);
    for (int k = 0; k < 1000; ++k) {
      const double phi = (k + 0.5) / 1000;
      if (NominalStance(p, a, phi) != NominalStance(p, b, phi)) return false;
    }
    return true;
  };
  EXPECT_TRUE(same(GaitType::kTrot, kFR, kRL));
  EXPECT_TRUE(same(GaitType::kTrot, kFL, kRR));
  EXPECT_FALSE(same(GaitType::kTrot, kFR, kFL));
  EXPECT_TRUE(same(GaitType::kPace, kFR, kRR));
  EXPECT_TRUE(same(GaitType::kPace, kFL, kRL));
  EXPECT_FALSE(same(GaitType::kPace, kFR, kFL));
  EXPECT_TRUE(same(GaitType::kBound, kFR, kFL));
  EXPECT_TRUE(same(GaitType::kBound, kRR, kRL));
  EXPECT_FALSE(same(GaitType::kBound, kFR, kRR));
  for (int leg = 1; leg < kNumLegs; ++leg) EXPECT_TRUE(same(GaitType::kPronk, 0, leg));
}

TEST(GaitPattern, TouchdownOrder) {
  // Walk: lateral sequence RL, FL, RR, FR a quarter cycle apart.
  const GaitPattern walk = MakeGaitPattern(GaitType::kWalk, 0.6);
  EXPECT_NEAR(SampledTouchdown(walk, kRL), 0.0, 1e-3);
  EXPECT_NEAR(SampledTouchdown(walk, kFL), 0.25, 1e-3);
  EXPECT_NEAR(SampledTouchdown(walk, kRR), 0.5, 1e-3);
  EXPECT_NEAR(SampledTouchdown(walk, kFR), 0.75, 1e-3);
  // Rotary gallop: RR, RL, FL, FR.
  const GaitPattern gallop = MakeGaitPattern(GaitType::kGallop, 0.4);
  EXPECT_NEAR(SampledTouchdown(gallop, kRR), 0.0, 1e-3);
  EXPECT_NEAR(SampledTouchdown(gallop, kRL), 0.1, 1e-3);
  EXPECT_NEAR(SampledTouchdown(gallop, kFL), 0.5, 1e-3);
  EXPECT_NEAR(SampledTouchdown(gallop, kFR), 0.6, 1e-3);
  // Trot: the diagonals half a cycle apart.
  const GaitPattern trot = MakeGaitPattern(GaitType::kTrot, 0.36);
  EXPECT_NEAR(SampledTouchdown(trot, kFR), 0.0, 1e-3);
  EXPECT_NEAR(SampledTouchdown(trot, kFL), 0.5, 1e-3);
}

}  // namespace
}  // namespace quadmpc::gait
