// The A1's legged_sdk 3.3 low-level messages (robot/a1_low_level.h) ⇄ the bridge's plain
// structs. Motor m of the message ⇄ our joint JointOfMotor(kA1, m) (robot/joint_map.h:
// the A1 numbers FR_0..RL_2 = 0..11 as we do, so it is the identity; slots 12..19 unused).
// No allocation; thread-compatible.
#pragma once

#include <cstdint>

#include "bridge/core/joint_targets.h"
#include "robot/a1_low_level.h"

namespace quadmpc::bridge {

/// Servo mode of a commanded motor (comm.h: 0x0A closed loop; 0x00 off).
inline constexpr std::uint8_t kA1ServoMode = 0x0A;

/// LowState → RobotSensors: IMU as is (w, x, y, z), motor q / dq / tauEst per joint,
/// footForce as raw counts.
void FromA1LowState(const robot::a1::LowState& state, RobotSensors* out);

/// JointTargets → LowCmd: the 12 motors in servo mode with q, dq, tau, Kp, Kd (q =
/// PosStopF where kp is 0: no position loop, as the SDK's damping examples send); slots
/// 12..19 off and zero. `answered_tick` goes into `reserve` (0: none): the tick of the
/// LowState this command answers, which the fake robot uses to time the loop (legged_sdk
/// sends 0 there; the robot does not read it).
void ToA1LowCmd(const JointTargets& targets, std::uint32_t answered_tick, robot::a1::LowCmd* out);

/// Every motor off (mode 0, all zero): what a dry run sends, so that the robot keeps
/// answering with its state while nothing drives a motor.
void PassiveA1LowCmd(robot::a1::LowCmd* out);

}  // namespace quadmpc::bridge
