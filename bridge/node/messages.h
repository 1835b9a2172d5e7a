// The one place where the bridge converts between our DDS messages and its core structs.
#pragma once

#include <cstdint>

#include "bridge/core/joint_targets.h"
#include "bridge/core/safety_layer.h"
#include "idl/bridge_status.h"
#include "idl/joint_command.h"
#include "idl/sensor_state.h"
#include "unitree/LowState_.h"

namespace quadmpc::bridge {

/// What SensorState carries besides the sensors.
struct SensorHeader {
  std::uint64_t seq = 0;
  double stamp = 0.0;  ///< s, the bridge's monotonic clock at reception
  std::uint32_t session = 0;
  std::uint32_t rejected_commands = 0;
  std::uint32_t stale_trips = 0;  ///< sent as watchdog_trips
};

void ToSensorState(const RobotSensors& sensors, const SensorHeader& header, msg::SensorState* out);
void FromJointCommand(const msg::JointCommand& in, JointTargets* out);
/// Unitree's LowState_ (rt/lowstate) → RobotSensors: IMU as is (w, x, y, z), motor q / dq /
/// tau_est of our joint JointOfMotor(kGo2, m), foot_force as raw counts.
void FromUnitreeLowState(const unitree_go::msg::dds_::LowState_& in, RobotSensors* out);
msg::BridgeMode ToBridgeMode(SafetyMode mode);
/// The safety layer's counters and mode into *out (the transport fills the rest).
void FillSafetyStatus(const SafetyLayer& safety, msg::BridgeStatus* out);

}  // namespace quadmpc::bridge
