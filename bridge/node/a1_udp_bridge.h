// The A1 UDP backend of quadmpc-bridge: legged_sdk 3.3 LowState from the robot's board →
// SensorState (quadmpc/sensor_state); JointCommand (quadmpc/joint_command) → the safety
// layer → LowCmd to the board; EStop (quadmpc/estop) latches damping; BridgeStatus
// (quadmpc/bridge_status) at status_period.
//
// Two threads. The receiver decodes every datagram (wrong size, bad CRC, not low level:
// dropped and counted by kind) and publishes each good one at once as SensorState with
// seq +1 and stamp = the bridge's steady clock at reception (seconds since the bridge
// started: monotonic, whatever the robot's tick does; the robot's tick goes back in the
// command, see bridge/core/a1_conversion.h). The commander sends a LowCmd for every
// fresh JointCommand at once (the latency state received → command sent is timed by the
// command's state_seq) and, when none came, the safety layer's current output every
// 1.25 periods, since the board answers commands with state: damping while waiting,
// stale or e-stopped. Nothing is sent before the controller is there (a SensorState
// reader and a JointCommand writer matched), so a robot is never driven by a bridge
// alone. Dry run: everything is decoded, checked and encoded as usual, but only the
// passive command (every motor off) is sent.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>

#include "bridge/node/bridge_options.h"

namespace quadmpc::bridge {

struct BridgeSummary {
  std::uint64_t states_received = 0;
  std::uint64_t packets_dropped = 0;  ///< wrong size + bad CRC + bad level flag
  std::uint64_t commands_received = 0;
  std::uint64_t commands_sent = 0;
  std::uint64_t damping_sent = 0;
  double latency_p50 = 0.0;  ///< s, NaN without answered states
  double latency_p99 = 0.0;
};

class A1UdpBridge {
 public:
  /// Binds the socket and joins DDS; throws std::runtime_error / std::invalid_argument.
  A1UdpBridge(const BridgeOptions& options, const SafetySettings& safety);
  ~A1UdpBridge();
  A1UdpBridge(const A1UdpBridge&) = delete;
  A1UdpBridge& operator=(const A1UdpBridge&) = delete;

  /// Runs until *stop or options.duration; prints status lines and returns the totals.
  BridgeSummary Run(const std::atomic<bool>& stop);

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace quadmpc::bridge
