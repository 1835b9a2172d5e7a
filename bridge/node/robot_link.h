// The seam between the bridge and one robot interface: how the robot's state arrives
// and how a command leaves. One final implementation per interface: A1UdpLink (legged_sdk
// 3.3 low-level UDP) and UnitreeDdsLink (Unitree's rt/lowstate, rt/lowcmd). The bridge
// (bridge/node/bridge_node.h) does the rest, the same for every robot.
// Threading: ReceiveState on one thread, SendCommand/SendPassive on another, counters()
// from either.
#pragma once

#include <chrono>
#include <cstdint>
#include <string>

#include "bridge/core/joint_targets.h"

namespace quadmpc::bridge {

/// What a link dropped, by kind (totals since start).
struct LinkCounters {
  std::uint64_t wrong_size = 0;     ///< packets of the wrong length
  std::uint64_t bad_crc = 0;        ///< packets whose CRC does not match
  std::uint64_t bad_flag = 0;       ///< packets that are not low-level messages
  std::uint64_t send_failures = 0;  ///< commands the transport refused
};

class RobotLink {
 public:
  virtual ~RobotLink() = default;
  /// Waits up to `timeout` for the robot's next state: true with *sensors (our joint
  /// order) and the robot's *tick; false on timeout or a dropped packet (counted).
  virtual bool ReceiveState(std::chrono::milliseconds timeout, RobotSensors* sensors,
                            std::uint32_t* tick) = 0;
  /// Sends `targets` (our joint order) as the robot's command, carrying `answered_tick`
  /// (0: none); false if it could not be encoded or sent.
  [[nodiscard]] virtual bool SendCommand(const JointTargets& targets,
                                         std::uint32_t answered_tick) = 0;
  /// Sends the passive command: every motor off (the dry run's only command).
  [[nodiscard]] virtual bool SendPassive() = 0;
  virtual LinkCounters counters() const = 0;
  /// One line for the log: interface and addresses.
  virtual std::string Describe() const = 0;
};

}  // namespace quadmpc::bridge
