#include "bridge/node/unitree_dds_link.h"

#include "bridge/core/unitree_conversion.h"
#include "bridge/node/messages.h"
#include "robot/dds/unitree_convert.h"

namespace quadmpc::bridge {

UnitreeDdsLink::UnitreeDdsLink(const dds::DdsOptions& robot_dds)
    : participant_(robot_dds, "quadmpc-bridge-unitree"),
      state_reader_(participant_.MakeReader<unitree_go::msg::dds_::LowState_>()),
      command_writer_(participant_.MakeWriter<unitree_go::msg::dds_::LowCmd_>()) {}

bool UnitreeDdsLink::ReceiveState(std::chrono::milliseconds timeout, RobotSensors* sensors,
                                  std::uint32_t* tick) {
  if (!state_reader_.Take(&state_msg_)) {
    if (!state_reader_.WaitForData(timeout) || !state_reader_.Take(&state_msg_)) return false;
  }
  FromUnitreeLowState(state_msg_, sensors);
  *tick = state_msg_.tick();
  return true;
}

bool UnitreeDdsLink::Write() {
  robot::unitree::ToDds(command_, &command_msg_);
  if (command_writer_.Write(command_msg_)) return true;
  ++send_failures_;
  return false;
}

bool UnitreeDdsLink::SendCommand(const JointTargets& targets, std::uint32_t answered_tick) {
  ToUnitreeLowCmd(targets, answered_tick, &command_);
  return Write();
}

bool UnitreeDdsLink::SendPassive() {
  PassiveUnitreeLowCmd(&command_);
  return Write();
}

LinkCounters UnitreeDdsLink::counters() const {
  LinkCounters c;
  c.send_failures = send_failures_.load();
  return c;
}

std::string UnitreeDdsLink::Describe() const {
  const dds::DdsOptions& o = participant_.options();
  return "unitree-dds, rt/lowstate + rt/lowcmd on domain " + std::to_string(o.domain) +
         (o.interfaces.empty() ? std::string() : ", interfaces " + o.interfaces);
}

}  // namespace quadmpc::bridge
