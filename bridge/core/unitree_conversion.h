// Our joint targets → Unitree's low-level DDS command (Go2/B2, robot/unitree_low_cmd.h)
// as a plain struct, CRC included. Motor m ⇄ our joint JointOfMotor(kGo2, m)
// (robot/joint_map.h: FR_0..RL_2 = 0..11, the identity; slots 12..19 off and zero).
// The state side (LowState_ → RobotSensors) reads the generated DDS type, so it lives in
// the bridge's one conversion unit (bridge/node/messages.h). No allocation.
#pragma once

#include <cstdint>

#include "bridge/core/joint_targets.h"
#include "robot/unitree_low_cmd.h"

namespace quadmpc::bridge {

/// Servo (FOC) mode of a commanded Go2 motor (unitree_sdk2's go2_low_level example: 0x01).
inline constexpr std::uint8_t kUnitreeServoMode = 0x01;
/// "No position target" of Unitree's SDKs (PosStopF), sent where kp is 0.
inline constexpr float kUnitreePosStopF = 2.146e9f;

/// The 12 motors in servo mode with q, dq, tau, kp, kd; `answered_tick` in `reserve`
/// (as for the A1, bridge/core/a1_conversion.h); crc = robot::unitree::LowCmdCrc.
void ToUnitreeLowCmd(const JointTargets& targets, std::uint32_t answered_tick,
                     robot::unitree::LowCmd* out);
/// Every motor off (mode 0, all zero), with its CRC.
void PassiveUnitreeLowCmd(robot::unitree::LowCmd* out);

}  // namespace quadmpc::bridge
