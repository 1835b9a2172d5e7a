#include "service/control/command_authority.h"

#include <gtest/gtest.h>

#include "service/control/estop_latch.h"
#include "service/control/stop_ramp.h"

namespace quadmpc::control {
namespace {

using Verdict = CommandAuthority::Verdict;
constexpr std::uint64_t kTeleop = 11, kMission = 22, kOther = 33, kOtherTeleop = 44;

TEST(CommandAuthority, FirstWriterTakesAuthorityAndKeepsItWhileItsLeaseRuns) {
  CommandAuthority a;
  EXPECT_EQ(a.Offer(kMission, SourceKind::kMission, 1.0, 0.0), Verdict::kTookOver);
  EXPECT_EQ(a.owner(), kMission);
  EXPECT_EQ(a.Offer(kMission, SourceKind::kMission, 1.0, 0.9), Verdict::kAccepted);
  EXPECT_EQ(a.Offer(kOther, SourceKind::kOther, 0.0, 1.0), Verdict::kIgnored);
  EXPECT_EQ(a.Offer(kOther + 1, SourceKind::kMission, 0.0, 1.0), Verdict::kIgnored)
      << "an equal kind waits";
  EXPECT_EQ(a.ignored(), 2u);
  EXPECT_EQ(a.owner(), kMission);
  EXPECT_FALSE(a.CheckLapsed(1.9)) << "refreshed at 0.9 with a 1 s lease";
}

TEST(CommandAuthority, StrongerKindTakesOverAtOnceAndTheWeakerIsCounted) {
  CommandAuthority a;
  ASSERT_EQ(a.Offer(kMission, SourceKind::kMission, 1.0, 0.0), Verdict::kTookOver);
  EXPECT_EQ(a.Offer(kTeleop, SourceKind::kTeleop, 1.0, 0.1), Verdict::kTookOver);
  EXPECT_EQ(a.owner_kind(), SourceKind::kTeleop);
  EXPECT_EQ(a.changes(), 1u);
  EXPECT_EQ(a.Offer(kMission, SourceKind::kMission, 1.0, 0.2), Verdict::kIgnored);
  EXPECT_EQ(a.ignored(), 1u);
}

TEST(CommandAuthority, LeaseLapsesOnceAfterSilenceAndTheNextWriterTakesOver) {
  CommandAuthority a;
  ASSERT_EQ(a.Offer(kTeleop, SourceKind::kTeleop, 0.5, 2.0), Verdict::kTookOver);
  EXPECT_EQ(a.Offer(kMission, SourceKind::kMission, 1.0, 2.3), Verdict::kIgnored);
  EXPECT_FALSE(a.CheckLapsed(2.5));
  EXPECT_TRUE(a.CheckLapsed(2.502));
  EXPECT_FALSE(a.CheckLapsed(2.6)) << "reported once";
  EXPECT_FALSE(a.held());
  EXPECT_EQ(a.lapses(), 1u);
  EXPECT_EQ(a.Offer(kMission, SourceKind::kMission, 1.0, 2.6), Verdict::kTookOver);
  EXPECT_EQ(a.owner(), kMission);
  EXPECT_EQ(a.changes(), 1u) << "authority passed to another writer after the lapse";
  ASSERT_TRUE(a.CheckLapsed(4.0));
  EXPECT_EQ(a.Offer(kMission, SourceKind::kMission, 1.0, 4.1), Verdict::kTookOver);
  EXPECT_EQ(a.changes(), 1u) << "the same writer again is no change";
}

TEST(CommandAuthority, LapsedOwnerOfferingBeforeTheCheckIsStillAWeakerWritersTurn) {
  CommandAuthority a;
  ASSERT_EQ(a.Offer(kTeleop, SourceKind::kTeleop, 0.5, 0.0), Verdict::kTookOver);
  EXPECT_EQ(a.Offer(kOther, SourceKind::kOther, 0.0, 0.6), Verdict::kTookOver)
      << "the teleop's lease ran out at 0.5";
}

TEST(CommandAuthority, DefaultAndLongestLease) {
  AuthoritySettings s;
  s.default_lease_s = 0.25;
  s.max_lease_s = 10.0;
  CommandAuthority a(s);
  ASSERT_EQ(a.Offer(kOther, SourceKind::kOther, 0.0, 0.0), Verdict::kTookOver);
  EXPECT_DOUBLE_EQ(a.lease_s(), 0.25);
  ASSERT_EQ(a.Offer(kOther, SourceKind::kOther, 1e6, 0.0), Verdict::kAccepted);
  EXPECT_DOUBLE_EQ(a.lease_s(), 10.0);
  EXPECT_TRUE(a.CheckLapsed(10.01));
}

TEST(CommandAuthority, AWriterThatLeftCanBeReplacedByAnEqualOneButItsLeaseRuns) {
  CommandAuthority a;
  ASSERT_EQ(a.Offer(kTeleop, SourceKind::kTeleop, 5.0, 0.0), Verdict::kTookOver);
  a.WriterLeft(kOther);  // not the owner: nothing changes
  EXPECT_EQ(a.Offer(kOtherTeleop, SourceKind::kTeleop, 5.0, 0.1), Verdict::kIgnored);
  a.WriterLeft(kTeleop);
  EXPECT_FALSE(a.CheckLapsed(4.0)) << "its last command stays in force for its lease";
  EXPECT_EQ(a.Offer(kOtherTeleop, SourceKind::kTeleop, 5.0, 4.0), Verdict::kTookOver);
}

TEST(CommandAuthority, TimeGoingBackRestartsTheLease) {
  CommandAuthority a;
  ASSERT_EQ(a.Offer(kMission, SourceKind::kMission, 1.0, 50.0), Verdict::kTookOver);
  EXPECT_FALSE(a.CheckLapsed(0.002)) << "a restarted sim: the lease counts from its time";
  EXPECT_FALSE(a.CheckLapsed(1.0));
  EXPECT_TRUE(a.CheckLapsed(1.01));
}

TEST(EStopLatch, EngageLatchesUntilAClearAndEverySampleIsCounted) {
  EStopLatch latch;
  EXPECT_EQ(latch.Offer(false), EStopLatch::Change::kNone);
  EXPECT_EQ(latch.Offer(true), EStopLatch::Change::kEngaged);
  EXPECT_EQ(latch.Offer(true), EStopLatch::Change::kNone);
  EXPECT_TRUE(latch.latched());
  EXPECT_EQ(latch.Offer(false), EStopLatch::Change::kCleared);
  EXPECT_FALSE(latch.latched());
  EXPECT_EQ(latch.engaged_count(), 2u);
  EXPECT_EQ(latch.cleared_count(), 2u);
}

TEST(StopRamp, VelocitiesRampToZeroAtTheDecelerationThenLocomotionBecomesStand) {
  StopRampSettings s;  // 1 m/s², 2 rad/s²
  LocomotionCommand c;
  c.mode = RequestedMode::kLocomotion;
  c.vx = 0.5;
  c.vy = -0.1;
  c.yaw_rate = 0.4;
  int ticks = 0;
  while (!StepTowardStand(s, 0.002, &c)) {
    ++ticks;
    ASSERT_LT(ticks, 1000);
    EXPECT_GE(c.vx, 0.0);
    EXPECT_LE(c.vy, 0.0);
  }
  EXPECT_NEAR(ticks, 250, 2) << "0.5 m/s at 1 m/s² is 0.5 s = 250 ticks of 2 ms";
  EXPECT_EQ(c.mode, RequestedMode::kStand);
  EXPECT_EQ(c.vx, 0.0);
  EXPECT_EQ(c.yaw_rate, 0.0);
}

TEST(StopRamp, OtherModesAreLeftAlone) {
  for (RequestedMode m : {RequestedMode::kPassive, RequestedMode::kDamp, RequestedMode::kSit,
                          RequestedMode::kStand}) {
    LocomotionCommand c;
    c.mode = m;
    c.vx = 0.3;
    EXPECT_TRUE(StepTowardStand(StopRampSettings{}, 0.002, &c));
    EXPECT_EQ(c.mode, m);
  }
}

}  // namespace
}  // namespace quadmpc::control
