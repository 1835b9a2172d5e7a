// RobotPort as a fake Go2-class robot on Unitree's low-level DDS contract, so that
// quadmpc-bridge --robot-interface unitree-dds can be tested against the plant: one
// LowState_ a period on rt/lowstate (IMU, the 12 motors, foot force as int16, tick = seq ×
// period in µs), LowCmd_ taken from rt/lowcmd (idl/dds/unitree_topics.h, best effort), on
// its own participant (the robot's domain).
// - A LowCmd_ whose CRC is not unitree_sdk2's (robot/unitree_low_cmd.h LowCmdCrc), or with
//   a non-finite value or a negative gain, is dropped and counted, never applied. A motor
//   not in servo mode (0x01) is off; q = PosStopF turns its position loop off.
// - `reserve` carries the tick of the state a command answers (the bridge puts it there),
//   turned back into its seq for the sim's answer latency.
// - Damping commands after driving ones are logged with the wall clock (as A1UdpRobotPort).
#pragma once

#include <cstdint>

#include "idl/dds/participant.h"
#include "idl/dds/unitree_topics.h"
#include "robot/unitree_low_cmd.h"
#include "sim/node/robot_port.h"

namespace quadmpc::sim {

class UnitreeDdsRobotPort final : public RobotPort {
 public:
  /// Joins `robot_dds` (throws std::runtime_error); `rate` [Hz] sets the tick per period.
  UnitreeDdsRobotPort(const dds::DdsOptions& robot_dds, double rate);

  int state_readers() const override { return 0; }
  bool commander_ready() override {
    return command_reader_.matched() >= 1 && state_writer_.matched() >= 1;
  }
  bool SendSensors(const SensorMeasurement& measurement, double stamp,
                   const StateHeader& header) override;
  bool ResendSensors() override { return state_writer_.Write(state_msg_); }
  bool TakeCommand(MotorCommand* command, std::uint64_t* state_seq) override;
  void WaitForCommand(std::chrono::nanoseconds timeout) override;
  std::string Describe() const override;

 private:
  void NoteDamping(const MotorCommand& command);

  dds::Participant participant_;
  dds::Writer<unitree_go::msg::dds_::LowState_> state_writer_;
  dds::Reader<unitree_go::msg::dds_::LowCmd_> command_reader_;
  unitree_go::msg::dds_::LowState_ state_msg_;
  unitree_go::msg::dds_::LowCmd_ command_msg_;
  robot::unitree::LowCmd command_;
  std::uint32_t period_us_;
  std::uint64_t commands_ = 0, bad_crc_ = 0, bad_values_ = 0, damping_events_ = 0;
  bool driving_seen_ = false;
};

}  // namespace quadmpc::sim
