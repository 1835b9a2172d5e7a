// The seam between the simulated robot and its controller's side: where the period's
// sensor measurement goes and where motor commands come from. One implementation per
// interface: DdsRobotPort (SensorState / JointCommand, the default) and A1UdpRobotPort
// (a fake A1 speaking legged_sdk 3.3 low-level UDP, for quadmpc-bridge). RobotState, the
// ground truth, is not part of it: the sim always publishes that on DDS.
// Used by one thread; Send/Take/Wait do not allocate.
#pragma once

#include <chrono>
#include <cstdint>
#include <string>

#include "sim/node/messages.h"
#include "sim/plant/plant_types.h"
#include "sim/sensors/sensor_model.h"

namespace quadmpc::sim {

class RobotPort {
 public:
  virtual ~RobotPort() = default;
  /// SensorState readers matched (they count in SimConfig::wait_readers); 0 off DDS.
  virtual int state_readers() const = 0;
  /// Whether someone is there to command the motors (a JointCommand writer matched; a
  /// first valid LowCmd received).
  virtual bool commander_ready() = 0;
  /// Sends the period's measurement (stamp: the period's sim time); false if not sent.
  [[nodiscard]] virtual bool SendSensors(const SensorMeasurement& measurement, double stamp,
                                         const StateHeader& header) = 0;
  /// Sends the last measurement again, unchanged (lock-step resend); false if not sent.
  [[nodiscard]] virtual bool ResendSensors() = 0;
  /// Takes the oldest pending command into *command and the seq of the state it answers
  /// into *state_seq (0: not known); false when none is pending.
  virtual bool TakeCommand(MotorCommand* command, std::uint64_t* state_seq) = 0;
  /// Waits up to `timeout` for a command to be pending.
  virtual void WaitForCommand(std::chrono::nanoseconds timeout) = 0;
  /// One line for the summary (dropped packets and the like); empty if nothing to say.
  virtual std::string Describe() const = 0;
};

}  // namespace quadmpc::sim
