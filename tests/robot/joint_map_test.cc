// Our joint order (FR, FL, RR, RL × hip, thigh, calf) against the SDKs' motor names.
#include "robot/joint_map.h"

#include <set>

#include <gtest/gtest.h>

namespace quadmpc::robot {
namespace {

using model::JointIndex;

class JointMap : public ::testing::TestWithParam<RobotModel> {};

TEST_P(JointMap, EveryJointMapsToADistinctMotorAndBack) {
  std::set<int> motors;
  for (int joint = 0; joint < model::kNumJoints; ++joint) {
    const int motor = MotorOfJoint(GetParam(), joint);
    ASSERT_GE(motor, 0);
    ASSERT_LT(motor, 20);
    motors.insert(motor);
    EXPECT_EQ(JointOfMotor(GetParam(), motor), joint);
  }
  EXPECT_EQ(motors.size(), 12u);
  for (int motor = 0; motor < 20; ++motor) {
    const int joint = JointOfMotor(GetParam(), motor);
    if (joint >= 0) { EXPECT_EQ(MotorOfJoint(GetParam(), joint), motor); }
  }
}

TEST_P(JointMap, UnusedSlotsAndBadIndicesMapToNothing) {
  for (int motor = 12; motor < 20; ++motor) EXPECT_EQ(JointOfMotor(GetParam(), motor), -1);
  EXPECT_EQ(JointOfMotor(GetParam(), -1), -1);
  EXPECT_EQ(MotorOfJoint(GetParam(), 12), -1);
  EXPECT_EQ(MotorOfJoint(GetParam(), -1), -1);
}

TEST_P(JointMap, NamedJointsLandWhereTheSdkNamesThem) {
  // quadruped.h: FR_0 = 0 (FR hip) ... RL_2 = 11 (RL calf); FL_1 = 4, RR_2 = 8.
  const RobotModel robot = GetParam();
  EXPECT_EQ(MotorOfJoint(robot, JointIndex(model::kFR, model::kHip)), 0);
  EXPECT_EQ(MotorOfJoint(robot, JointIndex(model::kFL, model::kThigh)), 4);
  EXPECT_EQ(MotorOfJoint(robot, JointIndex(model::kRR, model::kCalf)), 8);
  EXPECT_EQ(MotorOfJoint(robot, JointIndex(model::kRL, model::kHip)), 9);
  EXPECT_EQ(MotorOfJoint(robot, JointIndex(model::kRL, model::kCalf)), sdk::RL_2);
  EXPECT_EQ(JointOfMotor(robot, sdk::FL_0), JointIndex(model::kFL, model::kHip));
  EXPECT_STREQ(model::kJointNames[JointOfMotor(robot, sdk::RR_1)], "RR_thigh_joint");
}

INSTANTIATE_TEST_SUITE_P(Robots, JointMap, ::testing::Values(RobotModel::kA1, RobotModel::kGo2),
                         [](const auto& info) {
                           return info.param == RobotModel::kA1 ? "A1" : "Go2";
                         });

}  // namespace
}  // namespace quadmpc::robot
