#include "bridge/core/unitree_conversion.h"

#include "robot/joint_map.h"

namespace quadmpc::bridge {

namespace unitree = robot::unitree;

void PassiveUnitreeLowCmd(unitree::LowCmd* out) {
  *out = unitree::LowCmd{};
  out->crc = unitree::LowCmdCrc(*out);
}

void ToUnitreeLowCmd(const JointTargets& targets, std::uint32_t answered_tick,
                     unitree::LowCmd* out) {
  *out = unitree::LowCmd{};
  for (int j = 0; j < kNumJoints; ++j) {
    unitree::MotorCmd& motor = out->motor_cmd[robot::MotorOfJoint(robot::RobotModel::kGo2, j)];
    motor.mode = kUnitreeServoMode;
    motor.q = targets.kp[j] > 0.0 ? static_cast<float>(targets.q_des[j]) : kUnitreePosStopF;
    motor.dq = static_cast<float>(targets.qd_des[j]);
    motor.tau = static_cast<float>(targets.tau_ff[j]);
    motor.kp = static_cast<float>(targets.kp[j]);
    motor.kd = static_cast<float>(targets.kd[j]);
  }
  out->reserve = answered_tick;
  out->crc = unitree::LowCmdCrc(*out);
}

}  // namespace quadmpc::bridge
