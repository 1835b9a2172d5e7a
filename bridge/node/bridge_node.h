// quadmpc-bridge's participant, the same for every robot interface (RobotLink): the
// robot's state → SensorState (quadmpc/sensor_state); JointCommand
// (quadmpc/joint_command) → the safety layer → the robot's command; EStop (quadmpc/estop)
// latches damping; BridgeStatus (quadmpc/bridge_status) at status_period.
//
// Two threads. The receiver takes each state the link accepts (the link drops and counts
// bad packets) and publishes it at once as SensorState with seq +1 and stamp = the
// robot's own clock, its tick unwrapped (bridge/core/robot_clock.h: strictly increasing,
// on the reception clock where the tick is implausible); the tick also goes back in the
// command, see bridge/core/a1_conversion.h. The commander sends a command for every fresh
// JointCommand at once (the latency state received → command sent is timed by the
// command's state_seq) and, when none came, the safety layer's current output every
// 1.25 periods (the A1's board answers commands with state): damping while waiting,
// stale or e-stopped. Nothing is sent before the controller is there (a SensorState
// reader and a JointCommand writer matched), so a robot is never driven by a bridge
// alone. Dry run: everything is decoded, checked and encoded as usual, but only the
// passive command (every motor off) is sent.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>

#include "bridge/node/bridge_options.h"
#include "bridge/node/robot_link.h"

namespace quadmpc::bridge {

struct BridgeSummary {
  std::uint64_t states_received = 0;
  std::uint64_t packets_dropped = 0;  ///< wrong size + bad CRC + bad level flag
  std::uint64_t commands_received = 0;
  std::uint64_t commands_sent = 0;
  std::uint64_t damping_sent = 0;
  std::uint32_t stale_trips = 0;
  double latency_p50 = 0.0;  ///< s, NaN without answered states
  double latency_p99 = 0.0;
};

class BridgeNode {
 public:
  /// Joins DDS; throws std::runtime_error / std::invalid_argument.
  BridgeNode(const BridgeOptions& options, const SafetySettings& safety,
             std::unique_ptr<RobotLink> link);
  ~BridgeNode();
  BridgeNode(const BridgeNode&) = delete;
  BridgeNode& operator=(const BridgeNode&) = delete;

  /// Runs until *stop or options.duration; prints status lines and returns the totals.
  BridgeSummary Run(const std::atomic<bool>& stop);

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

/// The link options.robot_interface names; throws like its constructor.
std::unique_ptr<RobotLink> MakeRobotLink(const BridgeOptions& options);

}  // namespace quadmpc::bridge
