// A bound IPv4 UDP socket for the A1's low-level protocol (POSIX, no allocation after
// construction): the robot bridge talks to the robot's board with it, the fake robot
// (quadmpc-sim --robot-interface a1-udp) answers with it. Kept out of quadmpc_robot,
// which stays free of sockets.
// Threading: one thread may Receive while another Sends (the kernel serialises them).
#pragma once

#include <netinet/in.h>

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <string>

namespace quadmpc::robot {

/// An IPv4 address and port.
struct UdpEndpoint {
  sockaddr_in address{};
  bool valid() const { return address.sin_port != 0; }
  std::string ToString() const;
};

/// "192.168.123.10" and 8007 → endpoint; throws std::invalid_argument naming the text.
UdpEndpoint ParseEndpoint(const std::string& address, int port);

class UdpSocket {
 public:
  /// Binds to `local_address`:`local_port` (port 0: any free port). Throws
  /// std::runtime_error naming the address, port and errno text.
  UdpSocket(const std::string& local_address, int local_port);
  ~UdpSocket();
  UdpSocket(const UdpSocket&) = delete;
  UdpSocket& operator=(const UdpSocket&) = delete;

  /// Sends `size` bytes to `to`; false when the kernel refused (counted by the caller).
  [[nodiscard]] bool SendTo(const UdpEndpoint& to, const std::uint8_t* bytes, std::size_t size);
  /// Waits up to `timeout` for one datagram; returns its size (0..capacity; a longer one
  /// is reported with its full length, truncated in `buffer`) or −1 on timeout. `from`
  /// receives the sender; `arrival`, if given, the kernel's time of its arrival (wall
  /// clock, s since the epoch; SO_TIMESTAMPNS), which a busy receiver does not delay.
  long Receive(std::uint8_t* buffer, std::size_t capacity, std::chrono::microseconds timeout,
               UdpEndpoint* from, double* arrival = nullptr);
  /// Waits up to `timeout` (µs precision) until a datagram is there; false on timeout.
  bool WaitReadable(std::chrono::microseconds timeout);
  /// The port actually bound.
  int local_port() const;

 private:
  int fd_ = -1;
};

}  // namespace quadmpc::robot
