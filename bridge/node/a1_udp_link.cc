#include "bridge/node/a1_udp_link.h"

#include <algorithm>
#include <cstdio>

#include "bridge/core/a1_conversion.h"

namespace quadmpc::bridge {

namespace a1 = robot::a1;

A1UdpLink::A1UdpLink(const std::string& robot_address, int robot_port,
                     const std::string& local_address, int local_port)
    : robot_(robot::ParseEndpoint(robot_address, robot_port)), socket_(local_address, local_port) {}

void A1UdpLink::CountDropped(const robot::WireResult& result, long size) {
  std::uint64_t n = 0;
  switch (result.status) {
    case robot::WireStatus::kWrongSize:
      n = ++wrong_size_;
      break;
    case robot::WireStatus::kBadCrc:
      n = ++bad_crc_;
      break;
    default:
      n = ++bad_flag_;
      break;
  }
  if (n <= 3 || n % 1000 == 0) {
    std::fprintf(stderr, "quadmpc-bridge: dropped a %ld-byte packet: %s (%llu of this kind)\n",
                 size, robot::Describe(result).c_str(), static_cast<unsigned long long>(n));
  }
}

bool A1UdpLink::ReceiveState(std::chrono::milliseconds timeout, RobotSensors* sensors,
                             std::uint32_t* tick) {
  robot::UdpEndpoint from;
  const long size = socket_.Receive(packet_.data(), packet_.size(), timeout, &from);
  if (size < 0) return false;
  // A datagram longer than the buffer reports its full size: still the wrong size.
  const std::size_t length = std::min(static_cast<std::size_t>(size), packet_.size());
  const robot::WireResult result = a1::DecodeLowState(packet_.data(), length, &state_);
  if (!result.ok()) {
    CountDropped(result, size);
    return false;
  }
  FromA1LowState(state_, sensors);
  *tick = state_.tick;
  return true;
}

bool A1UdpLink::SendEncoded() {
  if (socket_.SendTo(robot_, command_bytes_.data(), command_bytes_.size())) return true;
  ++send_failures_;
  return false;
}

bool A1UdpLink::SendCommand(const JointTargets& targets, std::uint32_t answered_tick) {
  ToA1LowCmd(targets, answered_tick, &command_);
  if (!a1::EncodeLowCmd(command_, &command_bytes_).ok()) return false;
  return SendEncoded();
}

bool A1UdpLink::SendPassive() {
  PassiveA1LowCmd(&command_);
  if (!a1::EncodeLowCmd(command_, &command_bytes_).ok()) return false;
  return SendEncoded();
}

LinkCounters A1UdpLink::counters() const {
  LinkCounters c;
  c.wrong_size = wrong_size_.load();
  c.bad_crc = bad_crc_.load();
  c.bad_flag = bad_flag_.load();
  c.send_failures = send_failures_.load();
  return c;
}

std::string A1UdpLink::Describe() const {
  return "a1-udp, robot " + robot_.ToString() + ", local port " +
         std::to_string(socket_.local_port());
}

}  // namespace quadmpc::bridge
