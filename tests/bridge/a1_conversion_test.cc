#include "bridge/core/a1_conversion.h"

#include <gtest/gtest.h>

#include "robot/joint_map.h"

namespace quadmpc::bridge {
namespace {

namespace a1 = robot::a1;
namespace sdk = robot::sdk;

// Our joint index → the SDK's motor name (quadruped.h), written out by hand: FR, FL, RR,
// RL × hip (_0), thigh (_1), calf (_2).
constexpr int kMotorOfOurJoint[kNumJoints] = {sdk::FR_0, sdk::FR_1, sdk::FR_2, sdk::FL_0,
                                              sdk::FL_1, sdk::FL_2, sdk::RR_0, sdk::RR_1,
                                              sdk::RR_2, sdk::RL_0, sdk::RL_1, sdk::RL_2};

TEST(A1Conversion, EachMotorsStateLandsOnOurJointOfTheSameName) {
  a1::LowState state;
  for (int m = 0; m < a1::kNumMotors; ++m) {
    state.motorState[m].q = 0.1f * m;
    state.motorState[m].dq = 1.0f + m;
    state.motorState[m].tauEst = -2.0f * m;
  }
  state.imu.quaternion = {0.5f, 0.5f, -0.5f, 0.5f};
  state.imu.gyroscope = {0.1f, 0.2f, 0.3f};
  state.imu.accelerometer = {0.0f, 0.0f, 9.81f};
  state.footForce = {10, -3, 300, 32767};
  RobotSensors sensors;
  FromA1LowState(state, &sensors);
  for (int j = 0; j < kNumJoints; ++j) {
    const int m = kMotorOfOurJoint[j];
    EXPECT_EQ(sensors.q[j], state.motorState[m].q) << "joint " << j;
    EXPECT_EQ(sensors.qd[j], state.motorState[m].dq) << "joint " << j;
    EXPECT_EQ(sensors.tau_est[j], state.motorState[m].tauEst) << "joint " << j;
  }
  EXPECT_EQ(sensors.imu_orientation[0], 0.5);  // w first in both
  EXPECT_EQ(sensors.imu_orientation[2], -0.5);
  EXPECT_FLOAT_EQ(sensors.imu_accel[2], 9.81f);
  EXPECT_EQ(sensors.foot_force_raw[1], -3.0);  // FL
  EXPECT_EQ(sensors.foot_force_raw[3], 32767.0);
}

TEST(A1Conversion, EachJointsCommandGoesToTheMotorOfTheSameNameInServoMode) {
  JointTargets t;
  for (int j = 0; j < kNumJoints; ++j) {
    t.q_des[j] = 0.01 * j;
    t.qd_des[j] = 0.5 * j;
    t.tau_ff[j] = -0.25 * j;
    t.kp[j] = 10.0 + j;
    t.kd[j] = 0.5 + j;
  }
  t.kp[7] = 0.0;  // RR thigh: no position loop
  a1::LowCmd cmd;
  ToA1LowCmd(t, 123456u, &cmd);
  for (int j = 0; j < kNumJoints; ++j) {
    const a1::MotorCmd& motor = cmd.motorCmd[kMotorOfOurJoint[j]];
    EXPECT_EQ(motor.mode, kA1ServoMode);
    if (j != 7) { EXPECT_FLOAT_EQ(motor.q, static_cast<float>(t.q_des[j])) << "joint " << j; }
    EXPECT_FLOAT_EQ(motor.dq, static_cast<float>(t.qd_des[j]));
    EXPECT_FLOAT_EQ(motor.tau, static_cast<float>(t.tau_ff[j]));
    EXPECT_FLOAT_EQ(motor.Kp, static_cast<float>(t.kp[j]));
    EXPECT_FLOAT_EQ(motor.Kd, static_cast<float>(t.kd[j]));
  }
  EXPECT_EQ(cmd.motorCmd[sdk::RR_1].q, a1::kPosStopF);
  for (int m = 12; m < a1::kNumMotors; ++m) {
    EXPECT_EQ(cmd.motorCmd[m].mode, 0) << "slot " << m;
    EXPECT_EQ(cmd.motorCmd[m].Kp, 0.0f);
  }
  EXPECT_EQ(cmd.levelFlag, a1::kLowLevel);
  EXPECT_EQ(cmd.reserve, 123456u);
}

TEST(A1Conversion, ACommandSurvivesTheWireAndTheDampingCommandIsEncodable) {
  JointTargets damping;
  damping.kd.fill(2.0);
  a1::LowCmd cmd;
  ToA1LowCmd(damping, 0, &cmd);
  a1::LowCmdBytes bytes{};
  ASSERT_TRUE(a1::EncodeLowCmd(cmd, &bytes).ok());
  a1::LowCmd decoded;
  ASSERT_TRUE(a1::DecodeLowCmd(bytes.data(), bytes.size(), &decoded).ok());
  EXPECT_EQ(decoded.motorCmd[sdk::RL_2].Kd, 2.0f);
  EXPECT_EQ(decoded.motorCmd[sdk::RL_2].q, a1::kPosStopF);
  PassiveA1LowCmd(&cmd);
  ASSERT_TRUE(a1::EncodeLowCmd(cmd, &bytes).ok());
  for (const a1::MotorCmd& motor : cmd.motorCmd) EXPECT_EQ(motor.mode, 0);
}

}  // namespace
}  // namespace quadmpc::bridge
