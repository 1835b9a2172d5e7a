// RobotPort over DDS: SensorState (quadmpc/sensor_state) out, JointCommand
// (quadmpc/joint_command) in — the sim's default interface.
#pragma once

#include "idl/dds/participant.h"
#include "sim/node/robot_port.h"

namespace quadmpc::sim {

class DdsRobotPort final : public RobotPort {
 public:
  explicit DdsRobotPort(dds::Participant& participant);

  int state_readers() const override { return sensor_writer_.matched(); }
  bool commander_ready() override { return command_reader_.matched() >= 1; }
  bool SendSensors(const SensorMeasurement& measurement, double stamp,
                   const StateHeader& header) override;
  bool ResendSensors() override { return sensor_writer_.Write(sensor_msg_); }
  bool TakeCommand(MotorCommand* command, std::uint64_t* state_seq) override;
  void WaitForCommand(std::chrono::nanoseconds timeout) override;
  std::string Describe() const override { return ""; }

 private:
  dds::Writer<msg::SensorState> sensor_writer_;
  dds::Reader<msg::JointCommand> command_reader_;
  msg::SensorState sensor_msg_;
  msg::JointCommand command_msg_;
};

}  // namespace quadmpc::sim
