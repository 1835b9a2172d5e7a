#include "bridge/core/a1_conversion.h"

#include "robot/joint_map.h"

namespace quadmpc::bridge {

namespace a1 = robot::a1;

void FromA1LowState(const a1::LowState& state, RobotSensors* out) {
  for (int i = 0; i < 4; ++i) out->imu_orientation[i] = state.imu.quaternion[i];
  for (int i = 0; i < 3; ++i) {
    out->imu_gyro[i] = state.imu.gyroscope[i];
    out->imu_accel[i] = state.imu.accelerometer[i];
  }
  for (int j = 0; j < kNumJoints; ++j) {
    const a1::MotorState& motor = state.motorState[robot::MotorOfJoint(robot::RobotModel::kA1, j)];
    out->q[j] = motor.q;
    out->qd[j] = motor.dq;
    out->tau_est[j] = motor.tauEst;
  }
  for (int leg = 0; leg < 4; ++leg) out->foot_force_raw[leg] = state.footForce[leg];
}

void ToA1LowCmd(const JointTargets& targets, std::uint32_t answered_tick, a1::LowCmd* out) {
  PassiveA1LowCmd(out);
  for (int j = 0; j < kNumJoints; ++j) {
    a1::MotorCmd& motor = out->motorCmd[robot::MotorOfJoint(robot::RobotModel::kA1, j)];
    motor.mode = kA1ServoMode;
    motor.q = targets.kp[j] > 0.0 ? static_cast<float>(targets.q_des[j]) : a1::kPosStopF;
    motor.dq = static_cast<float>(targets.qd_des[j]);
    motor.tau = static_cast<float>(targets.tau_ff[j]);
    motor.Kp = static_cast<float>(targets.kp[j]);
    motor.Kd = static_cast<float>(targets.kd[j]);
  }
  out->reserve = answered_tick;
}

void PassiveA1LowCmd(a1::LowCmd* out) {
  *out = a1::LowCmd{};
  out->levelFlag = a1::kLowLevel;
}

}  // namespace quadmpc::bridge
