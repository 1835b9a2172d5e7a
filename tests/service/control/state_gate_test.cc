#include "service/control/state_gate.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "plants.h"
#include "tests/support/alloc_counter.h"

namespace quadmpc::control {
namespace {

using testing::A1;
using Verdict = StateGate::Verdict;

/// A plausible standing sample number k (seq k, 2 ms apart).
RobotStateSample Sample(std::uint64_t k) {
  RobotStateSample s;
  s.seq = k;
  s.time = 0.002 * static_cast<double>(k);
  s.p_WB = Eigen::Vector3d(0.1, 0.0, 0.28);
  s.q = testing::KinematicPlant(
            LocomotionController(A1(), ControllerSettings{}, nullptr).StandingPose(0.28))
            .state()
            .q;
  s.foot_force = {30.0, 30.0, 30.0, 30.0};
  s.imu_accel = Eigen::Vector3d(0, 0, 9.81);
  return s;
}

StateGate Gate(const StateGateSettings& settings = {}) {
  return StateGate(settings, StateCheckSettings{}, A1());
}

TEST(StateGate, PlausibleSamplesInOrderAreAccepted) {
  StateGate gate = Gate();
  for (std::uint64_t k = 1; k <= 10; ++k) EXPECT_EQ(gate.Check(Sample(k)), Verdict::kAccept) << k;
  EXPECT_EQ(gate.total(), 0u);
  EXPECT_EQ(gate.current(), Rejection::kNone);
}

TEST(StateGate, OneSampleFromTheFutureIsSkippedAndDoesNotBecomeTheNewNormal) {
  StateGate gate = Gate();
  ASSERT_EQ(gate.Check(Sample(1)), Verdict::kAccept);
  RobotStateSample future = Sample(2);
  future.time += 1000.0;
  EXPECT_EQ(gate.Check(future), Verdict::kHold);
  EXPECT_EQ(gate.current(), Rejection::kTimeJump);
  EXPECT_EQ(gate.Check(Sample(3)), Verdict::kAccept) << "the stream goes on after it";
  EXPECT_EQ(gate.current(), Rejection::kNone) << "and the fault clears with it";
  EXPECT_EQ(gate.counts()[static_cast<int>(Rejection::kTimeJump)], 1u);
}

TEST(StateGate, OneHugeSeqIsSkippedAndTheRealStatesAfterItAreAccepted) {
  StateGate gate = Gate();
  ASSERT_EQ(gate.Check(Sample(1)), Verdict::kAccept);
  RobotStateSample huge = Sample(2);
  huge.seq = std::numeric_limits<std::uint64_t>::max() - 10;
  EXPECT_EQ(gate.Check(huge), Verdict::kHold);
  EXPECT_EQ(gate.current(), Rejection::kSeqJump);
  for (std::uint64_t k = 3; k < 100; ++k) EXPECT_EQ(gate.Check(Sample(k)), Verdict::kAccept) << k;
}

TEST(StateGate, ARealGapIsToldApartByTheSamplesThatContinueIt) {
  StateGate gate = Gate();
  ASSERT_EQ(gate.Check(Sample(1)), Verdict::kAccept);
  // 2..1000 lost (2 s): the first sample after the gap is rejected, the next continues it.
  EXPECT_EQ(gate.Check(Sample(1001)), Verdict::kHold);
  EXPECT_EQ(gate.current(), Rejection::kTimeJump);
  EXPECT_EQ(gate.Check(Sample(1002)), Verdict::kAccept);
  EXPECT_EQ(gate.Check(Sample(1003)), Verdict::kAccept);
  // Whereas after a lone sample from the future the stream goes on from before it.
  RobotStateSample future = Sample(1004);
  future.time += 1000.0;
  EXPECT_EQ(gate.Check(future), Verdict::kHold);
  EXPECT_EQ(gate.Check(Sample(1005)), Verdict::kAccept);
  RobotStateSample continuing_the_future = Sample(1007);
  continuing_the_future.time += 1000.0;
  EXPECT_EQ(gate.Check(continuing_the_future), Verdict::kHold)
      << "a candidate is only the sample rejected just before";
}

TEST(StateGate, EveryFieldIsCheckedWithItsReason) {
  struct Case {
    const char* what;
    void (*spoil)(RobotStateSample*);
    Rejection expected;
  };
  const Case cases[] = {
      {"NaN gyro", [](RobotStateSample* s) { s->imu_gyro.x() = std::nan(""); },
       Rejection::kNonFinite},
      {"NaN body rate", [](RobotStateSample* s) { s->w_WB_B.y() = std::nan(""); },
       Rejection::kNonFinite},
      {"NaN torque", [](RobotStateSample* s) { s->tau[7] = std::nan(""); }, Rejection::kNonFinite},
      {"NaN foot force", [](RobotStateSample* s) { s->foot_force[2] = std::nan(""); },
       Rejection::kNonFinite},
      {"NaN accel", [](RobotStateSample* s) { s->imu_accel.z() = std::nan(""); },
       Rejection::kNonFinite},
      {"NaN stamp", [](RobotStateSample* s) { s->time = std::nan(""); }, Rejection::kNonFinite},
      {"NaN joint", [](RobotStateSample* s) { s->q[1] = std::nan(""); }, Rejection::kNonFinite},
      {"z 100 m", [](RobotStateSample* s) { s->p_WB.z() = 100.0; }, Rejection::kPosition},
      {"z -5 m", [](RobotStateSample* s) { s->p_WB.z() = -5.0; }, Rejection::kPosition},
      {"x 1e12", [](RobotStateSample* s) { s->p_WB.x() = 1e12; }, Rejection::kPosition},
      {"not unit", [](RobotStateSample* s) { s->q_WB.coeffs() *= 2.0; }, Rejection::kBadQuaternion},
      {"torque 1e4", [](RobotStateSample* s) { s->tau[0] = 1e4; }, Rejection::kTorque},
      {"foot 1e6 N", [](RobotStateSample* s) { s->foot_force[0] = 1e6; }, Rejection::kFootForce},
      {"gyro 1e3", [](RobotStateSample* s) { s->imu_gyro.z() = 1e3; }, Rejection::kImu},
      {"v 1e3", [](RobotStateSample* s) { s->v_WB_W.x() = 1e3; }, Rejection::kBaseSpeed},
      {"stamp back", [](RobotStateSample* s) { s->time -= 0.1; }, Rejection::kTimeBackwards},
  };
  for (const Case& c : cases) {
    StateGate gate = Gate();
    ASSERT_EQ(gate.Check(Sample(1)), Verdict::kAccept);
    RobotStateSample bad = Sample(2);
    c.spoil(&bad);
    EXPECT_EQ(gate.Check(bad), Verdict::kHold) << c.what;
    EXPECT_EQ(gate.current(), c.expected) << c.what << ": " << ToString(gate.current());
    EXPECT_EQ(gate.counts()[static_cast<int>(c.expected)], 1u) << c.what;
  }
}

TEST(StateGate, RejectionsInARowEndInDampUntilAGoodSampleComes) {
  StateGateSettings settings;
  settings.max_held_samples = 5;
  StateGate gate = Gate(settings);
  ASSERT_EQ(gate.Check(Sample(1)), Verdict::kAccept);
  RobotStateSample bad = Sample(2);
  bad.p_WB.z() = std::nan("");
  for (int i = 1; i < 5; ++i) EXPECT_EQ(gate.Check(bad), Verdict::kHold) << i;
  EXPECT_EQ(gate.Check(bad), Verdict::kDamp);
  EXPECT_EQ(gate.held(), 5);
  EXPECT_EQ(gate.Check(Sample(3)), Verdict::kAccept);
  EXPECT_EQ(gate.held(), 0);
}

TEST(StateGate, AfterResetTheNextPlausibleSampleAnchorsTimeAndSeq) {
  StateGate gate = Gate();
  ASSERT_EQ(gate.Check(Sample(5000)), Verdict::kAccept);  // e.g. a bad anchor
  EXPECT_EQ(gate.Check(Sample(3)), Verdict::kHold);
  gate.Reset();  // the stream went stale (or a new session)
  EXPECT_EQ(gate.Check(Sample(3)), Verdict::kAccept);
  EXPECT_EQ(gate.Check(Sample(4)), Verdict::kAccept);
}

TEST(StateGate, AnImuRepeatingItselfIsStuck) {
  StateGateSettings settings;
  settings.stuck_imu_samples = 10;
  StateGate gate = Gate(settings);
  std::uint64_t k = 1;
  for (; k <= 10; ++k) EXPECT_EQ(gate.Check(Sample(k)), Verdict::kAccept) << k;
  EXPECT_EQ(gate.Check(Sample(k++)), Verdict::kHold) << "the 11th identical reading";
  EXPECT_EQ(gate.current(), Rejection::kStuckSensor);
  RobotStateSample moving = Sample(k++);
  moving.imu_gyro.x() = 1e-9;
  EXPECT_EQ(gate.Check(moving), Verdict::kAccept) << "a reading that changes is not stuck";
  // Off (the default): the same readings pass.
  StateGate unchecked = Gate();
  for (std::uint64_t j = 1; j <= 100; ++j) EXPECT_EQ(unchecked.Check(Sample(j)), Verdict::kAccept);
}

TEST(StateGate, CheckDoesNotAllocate) {
  StateGate gate = Gate();
  RobotStateSample good = Sample(1), bad = Sample(2);
  bad.imu_gyro.x() = std::nan("");
  quadmpc::testing::AllocationCounter counter;
  (void)gate.Check(good);
  (void)gate.Check(bad);
  EXPECT_EQ(counter.count(), 0);
}

}  // namespace
}  // namespace quadmpc::control
