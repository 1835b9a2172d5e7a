#include "robot/udp_socket.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <stdexcept>

namespace quadmpc::robot {
namespace {

using std::chrono::milliseconds;

TEST(UdpSocket, ADatagramArrivesWholeWithItsSenderAndArrivalTime) {
  UdpSocket robot("127.0.0.1", 0);
  UdpSocket bridge("127.0.0.1", 0);
  const UdpEndpoint to = ParseEndpoint("127.0.0.1", robot.local_port());
  std::array<std::uint8_t, 891> sent{};
  for (std::size_t i = 0; i < sent.size(); ++i) sent[i] = static_cast<std::uint8_t>(i * 7);
  const double before =
      std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
  ASSERT_TRUE(bridge.SendTo(to, sent.data(), sent.size()));
  std::array<std::uint8_t, 2048> got{};
  UdpEndpoint from;
  double arrival = 0.0;
  ASSERT_EQ(robot.Receive(got.data(), got.size(), milliseconds(1000), &from, &arrival), 891);
  EXPECT_TRUE(std::equal(sent.begin(), sent.end(), got.begin()));
  EXPECT_EQ(from.ToString(), "127.0.0.1:" + std::to_string(bridge.local_port()));
  EXPECT_GE(arrival, before - 1e-3);
  EXPECT_LT(arrival, before + 1.0);
}

TEST(UdpSocket, ALongDatagramReportsItsFullLengthAndNothingTimesOut) {
  UdpSocket robot("127.0.0.1", 0);
  UdpSocket bridge("127.0.0.1", 0);
  std::array<std::uint8_t, 1500> big{};
  ASSERT_TRUE(
      bridge.SendTo(ParseEndpoint("127.0.0.1", robot.local_port()), big.data(), big.size()));
  std::array<std::uint8_t, 891> small{};
  UdpEndpoint from;
  EXPECT_EQ(robot.Receive(small.data(), small.size(), milliseconds(1000), &from), 1500);
  EXPECT_EQ(robot.Receive(small.data(), small.size(), milliseconds(20), &from), -1);
  EXPECT_FALSE(robot.WaitReadable(std::chrono::microseconds(500)));
}

TEST(UdpSocket, BadAddressesAndPortsNameTheValue) {
  try {
    ParseEndpoint("192.168.123", 8007);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("not an IPv4 address: '192.168.123'"), std::string::npos);
  }
  EXPECT_THROW(ParseEndpoint("127.0.0.1", 70000), std::invalid_argument);
  UdpSocket taken("127.0.0.1", 0);
  try {
    UdpSocket again("127.0.0.1", taken.local_port());
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("cannot bind UDP 127.0.0.1:"), std::string::npos);
  }
}

}  // namespace
}  // namespace quadmpc::robot
