#include "robot/udp_socket.h"

#include <arpa/inet.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <stdexcept>

namespace quadmpc::robot {

std::string UdpEndpoint::ToString() const {
  char text[INET_ADDRSTRLEN] = "";
  inet_ntop(AF_INET, &address.sin_addr, text, sizeof text);
  return std::string(text) + ":" + std::to_string(ntohs(address.sin_port));
}

UdpEndpoint ParseEndpoint(const std::string& address, int port) {
  UdpEndpoint endpoint;
  endpoint.address.sin_family = AF_INET;
  if (port < 0 || port > 65535) {
    throw std::invalid_argument("port must be in [0, 65535], got " + std::to_string(port));
  }
  endpoint.address.sin_port = htons(static_cast<std::uint16_t>(port));
  if (inet_pton(AF_INET, address.c_str(), &endpoint.address.sin_addr) != 1) {
    throw std::invalid_argument("not an IPv4 address: '" + address + "'");
  }
  return endpoint;
}

UdpSocket::UdpSocket(const std::string& local_address, int local_port) {
  const UdpEndpoint local = ParseEndpoint(local_address, local_port);
  fd_ = socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd_ < 0) throw std::runtime_error(std::string("UDP socket: ") + std::strerror(errno));
  const int on = 1;
  (void)setsockopt(fd_, SOL_SOCKET, SO_TIMESTAMPNS, &on, sizeof on);  // optional: arrival times
  if (bind(fd_, reinterpret_cast<const sockaddr*>(&local.address), sizeof local.address) != 0) {
    const int error = errno;
    close(fd_);
    throw std::runtime_error("cannot bind UDP " + local.ToString() + ": " + std::strerror(error));
  }
}

UdpSocket::~UdpSocket() {
  if (fd_ >= 0) close(fd_);
}

bool UdpSocket::SendTo(const UdpEndpoint& to, const std::uint8_t* bytes, std::size_t size) {
  const ssize_t sent = sendto(fd_, bytes, size, 0, reinterpret_cast<const sockaddr*>(&to.address),
                              sizeof to.address);
  return sent == static_cast<ssize_t>(size);
}

long UdpSocket::Receive(std::uint8_t* buffer, std::size_t capacity,
                        std::chrono::microseconds timeout, UdpEndpoint* from, double* arrival) {
  if (!WaitReadable(timeout)) return -1;
  iovec data{buffer, capacity};
  alignas(cmsghdr) char control[CMSG_SPACE(sizeof(timespec))];
  msghdr message{};
  message.msg_name = &from->address;
  message.msg_namelen = sizeof from->address;
  message.msg_iov = &data;
  message.msg_iovlen = 1;
  message.msg_control = control;
  message.msg_controllen = sizeof control;
  const ssize_t size = recvmsg(fd_, &message, MSG_TRUNC);
  if (size < 0) return -1;
  if (arrival != nullptr) {
    *arrival = 0.0;
    for (cmsghdr* c = CMSG_FIRSTHDR(&message); c != nullptr; c = CMSG_NXTHDR(&message, c)) {
      if (c->cmsg_level != SOL_SOCKET || c->cmsg_type != SCM_TIMESTAMPNS) continue;
      timespec stamp;
      std::memcpy(&stamp, CMSG_DATA(c), sizeof stamp);
      *arrival = static_cast<double>(stamp.tv_sec) + 1e-9 * static_cast<double>(stamp.tv_nsec);
    }
  }
  return static_cast<long>(size);
}

bool UdpSocket::WaitReadable(std::chrono::microseconds timeout) {
  pollfd waiting{fd_, POLLIN, 0};
  const long long us = std::max<long long>(0, timeout.count());
  const timespec wait{static_cast<time_t>(us / 1000000), static_cast<long>(us % 1000000) * 1000};
  return ppoll(&waiting, 1, &wait, nullptr) > 0;
}

int UdpSocket::local_port() const {
  sockaddr_in bound{};
  socklen_t length = sizeof bound;
  getsockname(fd_, reinterpret_cast<sockaddr*>(&bound), &length);
  return ntohs(bound.sin_port);
}

}  // namespace quadmpc::robot
