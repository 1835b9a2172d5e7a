// RobotLink to a Unitree robot that speaks low-level DDS (Go2, B2, unitree_mujoco):
// LowState_ from rt/lowstate, LowCmd_ (with unitree_sdk2's CRC) to rt/lowcmd, best effort
// (idl/dds/unitree_topics.h), on its own participant: the robot's domain and network
// interface, not ours. Nothing to drop on the state side (DDS delivers whole samples;
// unitree_sdk2 does not check LowState's crc either).
#pragma once

#include <atomic>

#include "bridge/node/robot_link.h"
#include "idl/dds/participant.h"
#include "idl/dds/unitree_topics.h"
#include "robot/unitree_low_cmd.h"

namespace quadmpc::bridge {

class UnitreeDdsLink final : public RobotLink {
 public:
  /// Joins `robot_dds` (domain, interfaces); throws std::runtime_error.
  explicit UnitreeDdsLink(const dds::DdsOptions& robot_dds);

  bool ReceiveState(std::chrono::milliseconds timeout, RobotSensors* sensors,
                    std::uint32_t* tick) override;
  bool SendCommand(const JointTargets& targets, std::uint32_t answered_tick) override;
  bool SendPassive() override;
  LinkCounters counters() const override;
  std::string Describe() const override;

 private:
  bool Write();

  dds::Participant participant_;
  dds::Reader<unitree_go::msg::dds_::LowState_> state_reader_;
  dds::Writer<unitree_go::msg::dds_::LowCmd_> command_writer_;
  unitree_go::msg::dds_::LowState_ state_msg_;  // receiver thread
  robot::unitree::LowCmd command_;              // commander thread
  unitree_go::msg::dds_::LowCmd_ command_msg_;  // commander thread
  std::atomic<std::uint64_t> send_failures_{0};
};

}  // namespace quadmpc::bridge
