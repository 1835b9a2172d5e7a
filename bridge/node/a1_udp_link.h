// RobotLink to an A1's low-level board over UDP (legged_sdk 3.3, robot/a1_low_level.h):
// LowState datagrams decoded (wrong size, bad CRC, not low level: dropped, counted),
// LowCmd encoded with its CRC. Defaults of the A1's wired network: bridge_options.h.
#pragma once

#include <array>
#include <atomic>

#include "bridge/node/robot_link.h"
#include "robot/a1_low_level.h"
#include "robot/udp_socket.h"

namespace quadmpc::bridge {

class A1UdpLink final : public RobotLink {
 public:
  /// Binds local_address:local_port; commands go to robot_address:robot_port. Throws
  /// std::runtime_error / std::invalid_argument naming the address.
  A1UdpLink(const std::string& robot_address, int robot_port, const std::string& local_address,
            int local_port);

  bool ReceiveState(std::chrono::milliseconds timeout, RobotSensors* sensors,
                    std::uint32_t* tick) override;
  bool SendCommand(const JointTargets& targets, std::uint32_t answered_tick) override;
  bool SendPassive() override;
  LinkCounters counters() const override;
  std::string Describe() const override;

 private:
  void CountDropped(const robot::WireResult& result, long size);
  bool SendEncoded();

  robot::UdpEndpoint robot_;
  robot::UdpSocket socket_;
  // Receiver thread.
  std::array<std::uint8_t, 2048> packet_{};
  robot::a1::LowState state_;
  // Commander thread.
  robot::a1::LowCmd command_;
  robot::a1::LowCmdBytes command_bytes_{};
  std::atomic<std::uint64_t> wrong_size_{0}, bad_crc_{0}, bad_flag_{0}, send_failures_{0};
};

}  // namespace quadmpc::bridge
