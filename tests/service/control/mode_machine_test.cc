#include "service/control/mode_machine.h"

#include <limits>

#include <gtest/gtest.h>

namespace quadmpc::control {
namespace {

using M = ControllerMode;
using R = RequestedMode;

TEST(ModeMachine, StartsPassiveAndStandsUpOnAStandOrWalkCommand) {
  for (R r : {R::kStand, R::kLocomotion}) {
    ModeMachine m;
    EXPECT_EQ(m.mode(), M::kPassive);
    EXPECT_EQ(m.Request(R::kSit, 0.1), PostureStart::kNone);
    EXPECT_EQ(m.mode(), M::kPassive);
    EXPECT_EQ(m.Request(r, 0.2), PostureStart::kStanding);
    EXPECT_EQ(m.mode(), M::kStandUp);
    EXPECT_DOUBLE_EQ(m.TimeInMode(1.2), 1.0);
    EXPECT_EQ(m.Request(r, 0.3), PostureStart::kNone) << "a repeated request restarts nothing";
  }
}

TEST(ModeMachine, StandUpFinishesIntoLocomotion) {
  ModeMachine m;
  (void)m.Request(R::kStand, 0.0);
  m.StandUpFinished(2.5);
  EXPECT_EQ(m.mode(), M::kLocomotion);
  EXPECT_TRUE(m.UprightExpected());
  EXPECT_DOUBLE_EQ(m.TimeInMode(3.0), 0.5);
}

TEST(ModeMachine, SitStopsFirstThenInterpolatesThenGoesPassive) {
  ModeMachine m;
  (void)m.Request(R::kStand, 0.0);
  m.StandUpFinished(2.0);
  EXPECT_EQ(m.Request(R::kSit, 3.0), PostureStart::kNone) << "stopping comes first";
  EXPECT_EQ(m.mode(), M::kSitDown);
  EXPECT_FALSE(m.sit_posture());
  EXPECT_TRUE(m.UprightExpected()) << "still standing while it stops";
  m.SitStopped(3.5);
  EXPECT_TRUE(m.sit_posture());
  EXPECT_FALSE(m.UprightExpected());
  EXPECT_DOUBLE_EQ(m.TimeInMode(4.0), 0.5);
  m.SitFinished();
  EXPECT_EQ(m.mode(), M::kPassive);
  EXPECT_FALSE(m.sit_posture());
}

TEST(ModeMachine, AStandCommandWhileSittingWalksOnOrStandsUpAgain) {
  ModeMachine stopping;
  (void)stopping.Request(R::kStand, 0.0);
  stopping.StandUpFinished(2.0);
  (void)stopping.Request(R::kSit, 3.0);
  EXPECT_EQ(stopping.Request(R::kLocomotion, 3.1), PostureStart::kNone);
  EXPECT_EQ(stopping.mode(), M::kLocomotion) << "not yet sitting: carry on walking";
  EXPECT_DOUBLE_EQ(stopping.TimeInMode(3.0), 1.0) << "locomotion did not restart";

  ModeMachine sitting;
  (void)sitting.Request(R::kStand, 0.0);
  sitting.StandUpFinished(2.0);
  (void)sitting.Request(R::kSit, 3.0);
  sitting.SitStopped(3.5);
  EXPECT_EQ(sitting.Request(R::kStand, 3.8), PostureStart::kStanding);
  EXPECT_EQ(sitting.mode(), M::kStandUp);
  EXPECT_FALSE(sitting.sit_posture());
}

TEST(ModeMachine, SitDuringStandUpInterpolatesToTheSittingPoseAtOnce) {
  ModeMachine m;
  (void)m.Request(R::kStand, 0.0);
  EXPECT_EQ(m.Request(R::kSit, 1.0), PostureStart::kSitting);
  EXPECT_EQ(m.mode(), M::kSitDown);
  EXPECT_TRUE(m.sit_posture());
  EXPECT_DOUBLE_EQ(m.TimeInMode(1.0), 0.0);
}

TEST(ModeMachine, PassiveAndDampApplyFromEveryMode) {
  ModeMachine m;
  (void)m.Request(R::kStand, 0.0);
  m.StandUpFinished(2.0);
  EXPECT_EQ(m.Request(R::kDamp, 3.0), PostureStart::kNone);
  EXPECT_EQ(m.mode(), M::kDamp);
  EXPECT_EQ(m.Request(R::kPassive, 3.1), PostureStart::kNone);
  EXPECT_EQ(m.mode(), M::kPassive);
}

TEST(ModeMachine, DampIsLeftOnlyAfterTheHoldTimeOfValidSamples) {
  ModeMachine m;
  (void)m.Request(R::kStand, 0.0);
  m.StandUpFinished(2.0);
  m.Fault(3.0);
  EXPECT_EQ(m.mode(), M::kDamp);
  EXPECT_FALSE(m.UprightExpected());
  const double hold = ModeMachine::kFaultHoldTime;
  EXPECT_EQ(m.Request(R::kStand, 3.0 + 0.9 * hold), PostureStart::kNone);
  EXPECT_EQ(m.mode(), M::kDamp);
  m.Fault(3.0 + 0.9 * hold);  // another bad sample restarts the count
  EXPECT_EQ(m.Request(R::kStand, 3.0 + 1.5 * hold), PostureStart::kNone);
  EXPECT_EQ(m.Request(R::kStand, 3.0 + 1.9 * hold), PostureStart::kStanding);
  EXPECT_EQ(m.mode(), M::kStandUp);
}

TEST(ModeMachine, AFaultWithoutAKnownTimeKeepsTheValidCount) {
  ModeMachine m;
  m.Fault(1.0);
  m.Fault(std::numeric_limits<double>::quiet_NaN());
  EXPECT_EQ(m.mode(), M::kDamp);
  EXPECT_EQ(m.Request(R::kStand, 1.0 + ModeMachine::kFaultHoldTime), PostureStart::kStanding);
}

TEST(ModeMachine, ACommandedDampCountsFromWhenItBegan) {
  ModeMachine m;
  (void)m.Request(R::kDamp, 1.0);
  (void)m.Request(R::kDamp, 1.4);  // still damp: the count is not restarted
  EXPECT_EQ(m.Request(R::kStand, 1.0 + ModeMachine::kFaultHoldTime), PostureStart::kStanding);
}

TEST(ModeMachine, ResetGoesBackToPassive) {
  ModeMachine m;
  (void)m.Request(R::kStand, 0.0);
  m.Reset();
  EXPECT_EQ(m.mode(), M::kPassive);
  EXPECT_DOUBLE_EQ(m.TimeInMode(1.0), 1.0);
}

}  // namespace
}  // namespace quadmpc::control
