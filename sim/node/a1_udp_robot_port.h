// RobotPort as a fake A1: the plant behind the A1's legged_sdk 3.3 low-level UDP
// protocol (robot/a1_low_level.h), so that quadmpc-bridge --robot-interface a1-udp can be
// tested against it on loopback.
// - Binds a1_address:a1_port (the real board: 192.168.123.10:8007) and answers whoever
//   sent it the last valid LowCmd: each period one LowState (IMU, the 12 motors, raw foot
//   force as int16, tick = seq × period in µs, CRC) goes to that peer. Nothing is sent
//   before a first valid LowCmd came.
// - A LowCmd that is short, long, not low level, fails its CRC or carries a non-finite or
//   out-of-range motor field (robot/a1_low_level.h CommandBounds) is dropped and counted,
//   never applied. A motor not in servo mode (0x0A) is off (zero command); q = PosStopF
//   turns its position loop off (kp 0), dq = VelStopF its velocity loop (kd 0).
// - The LowCmd's `reserve` word carries the tick of the state it answers (the bridge puts
//   it there, bridge/core/a1_conversion.h); the port turns it back into the state's seq
//   so the sim times its answer latency as it does over DDS.
// - When the commands turn into damping (kp 0, τ 0, kd > 0 on every motor, after commands
//   that were not), it prints one line with the packet's arrival time (kernel stamp, wall
//   clock), so that a test can time the bridge's staleness reaction. The plant's own
//   watchdog damps when LowCmds stop altogether.
#pragma once

#include <array>
#include <cstdint>

#include "robot/a1_low_level.h"
#include "robot/udp_socket.h"
#include "sim/node/robot_port.h"

namespace quadmpc::sim {

class A1UdpRobotPort final : public RobotPort {
 public:
  /// Binds the socket (throws std::runtime_error / std::invalid_argument). `rate` [Hz]
  /// sets the tick per period.
  A1UdpRobotPort(const std::string& address, int port, double rate);

  int state_readers() const override { return 0; }
  bool commander_ready() override;
  bool SendSensors(const SensorMeasurement& measurement, double stamp,
                   const StateHeader& header) override;
  bool ResendSensors() override;
  bool TakeCommand(MotorCommand* command, std::uint64_t* state_seq) override;
  void WaitForCommand(std::chrono::nanoseconds timeout) override;
  std::string Describe() const override;

 private:
  void CountDropped(const robot::WireResult& result, long size);
  /// `arrival`: the kernel's arrival time of the packet (wall clock, s), 0 if unknown.
  void NoteDamping(const MotorCommand& command, double arrival);

  robot::UdpSocket socket_;
  robot::UdpEndpoint peer_;
  std::uint32_t period_us_;
  std::array<std::uint8_t, 2048> packet_{};
  robot::a1::LowState state_;
  robot::a1::LowStateBytes state_bytes_{};
  robot::a1::LowCmd command_;
  std::uint64_t commands_ = 0;
  std::uint64_t dropped_ = 0;
  std::uint64_t dropped_size_ = 0, dropped_crc_ = 0, dropped_flag_ = 0, dropped_range_ = 0;
  std::uint64_t send_failures_ = 0;
  std::uint64_t damping_events_ = 0;
  bool driving_seen_ = false;  // the last command was not damping
};

}  // namespace quadmpc::sim
