#include "sim/node/dds_robot_port.h"

namespace quadmpc::sim {

DdsRobotPort::DdsRobotPort(dds::Participant& participant)
    : sensor_writer_(participant.MakeWriter<msg::SensorState>()),
      command_reader_(participant.MakeReader<msg::JointCommand>()) {}

bool DdsRobotPort::SendSensors(const SensorMeasurement& measurement, double stamp,
                               const StateHeader& header) {
  ToSensorState(measurement, stamp, header, &sensor_msg_);
  return sensor_writer_.Write(sensor_msg_);
}

bool DdsRobotPort::TakeCommand(MotorCommand* command, std::uint64_t* state_seq) {
  if (!command_reader_.Take(&command_msg_)) return false;
  FromJointCommand(command_msg_, command);
  *state_seq = command_msg_.state_seq();
  return true;
}

void DdsRobotPort::WaitForCommand(std::chrono::nanoseconds timeout) {
  (void)command_reader_.WaitForData(timeout);  // false on timeout: the caller looks at the clock
}

}  // namespace quadmpc::sim
