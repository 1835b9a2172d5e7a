// Unitree's low-level DDS types (idl/unitree/) through our Fast DDS participant helper on
// the loopback profile: rt/lowstate and rt/lowcmd written and read back in one process
// (two participants), the LowCmd_ CRC surviving the trip. Fast DDS may hand samples
// between participants of one process without serialising them, so the CDR bytes of
// LowCmd_ (what Cyclone DDS on the robot reads) are checked on their own, at the offsets
// the XCDR1 alignment rules give.
#include <chrono>
#include <cstring>

#include <fastdds/rtps/common/SerializedPayload.h>
#include <gtest/gtest.h>

#include "idl/dds/participant.h"
#include "idl/dds/unitree_topics.h"
#include "robot/dds/unitree_convert.h"
#include "tests/support/test_domain.h"

namespace quadmpc {
namespace {

using unitree_go::msg::dds_::LowCmd_;
using unitree_go::msg::dds_::LowState_;

dds::DdsOptions LoopbackOptions() {
  dds::DdsOptions options;
  options.domain = testing::TestDomainId();
  options.profile = "loopback";
  return options;
}

LowState_ SampleState() {
  LowState_ s;
  s.head({0xFE, 0xEF});
  s.level_flag(0xFF);
  s.sn({1, 2});
  s.version({3, 4});
  s.bandwidth(5);
  s.imu_state().quaternion({0.99f, 0.01f, 0.02f, 0.03f});
  s.imu_state().gyroscope({0.1f, 0.2f, 0.3f});
  s.imu_state().accelerometer({0.0f, 0.1f, 9.8f});
  s.imu_state().temperature(40);
  for (int i = 0; i < 20; ++i) {
    auto& m = s.motor_state()[i];
    m.mode(1);
    m.q(0.01f * i);
    m.dq(-0.02f * i);
    m.tau_est(0.5f * i);
    m.temperature(static_cast<uint8_t>(30 + i));
    m.lost(static_cast<uint32_t>(i));
  }
  s.bms_state().soc(87);
  s.bms_state().current(-1200);
  s.bms_state().cell_vol()[14] = 4100;
  s.foot_force({10, 20, -30, 40});
  s.tick(123456);
  s.wireless_remote()[39] = 0x77;
  s.power_v(25.2f);
  s.fan_frequency({1, 2, 3, 4});
  s.crc(0xabcdef01);
  return s;
}

template <class T>
bool WriteUntilRead(dds::Writer<T>& writer, dds::Reader<T>& reader, const T& sample, T* out) {
  if (!writer.WaitForMatch(std::chrono::seconds(10)) ||
      !reader.WaitForMatch(std::chrono::seconds(10))) {
    return false;
  }
  for (int i = 0; i < 100; ++i) {  // best effort: write again until one arrives (≤ 10 s)
    if (!writer.Write(sample)) return false;
    if (reader.WaitForData(std::chrono::milliseconds(100)) && reader.Take(out)) return true;
  }
  return false;
}

TEST(UnitreeDds, LowStateRoundTripsOnRtLowstate) {
  dds::Participant robot(LoopbackOptions(), "fake_robot");
  dds::Participant bridge(LoopbackOptions(), "bridge");
  auto writer = robot.MakeWriter<LowState_>();
  auto reader = bridge.MakeReader<LowState_>();
  EXPECT_STREQ(writer.get()->get_topic()->get_name().c_str(), "rt/lowstate");
  EXPECT_STREQ(writer.get()->get_topic()->get_type_name().c_str(),
               "unitree_go::msg::dds_::LowState_");
  const LowState_ sample = SampleState();
  LowState_ received;
  ASSERT_TRUE(WriteUntilRead(writer, reader, sample, &received));
  EXPECT_TRUE(received == sample);
  EXPECT_EQ(received.motor_state()[19].tau_est(), 9.5f);
  EXPECT_EQ(received.bms_state().cell_vol()[14], 4100);
  EXPECT_EQ(received.crc(), 0xabcdef01u);
}

robot::unitree::LowCmd SampleCommand() {
  robot::unitree::LowCmd cmd;
  for (int i = 0; i < 12; ++i) {
    cmd.motor_cmd[i].mode = 0x01;
    cmd.motor_cmd[i].q = 0.1f * i;
    cmd.motor_cmd[i].kp = 40.0f;
    cmd.motor_cmd[i].kd = 1.0f;
    cmd.motor_cmd[i].tau = -0.5f * i;
  }
  cmd.gpio = 3;
  cmd.reserve = 99;
  cmd.crc = robot::unitree::LowCmdCrc(cmd);
  return cmd;
}

TEST(UnitreeDds, LowCmdKeepsItsCrcOnRtLowcmd) {
  dds::Participant bridge(LoopbackOptions(), "bridge");
  dds::Participant robot(LoopbackOptions(), "fake_robot");
  auto writer = bridge.MakeWriter<LowCmd_>();
  auto reader = robot.MakeReader<LowCmd_>();
  EXPECT_STREQ(writer.get()->get_topic()->get_name().c_str(), "rt/lowcmd");
  LowCmd_ sample;
  robot::unitree::ToDds(SampleCommand(), &sample);
  LowCmd_ received;
  ASSERT_TRUE(WriteUntilRead(writer, reader, sample, &received));
  EXPECT_TRUE(received == sample);
  const robot::unitree::LowCmd plain = robot::unitree::FromDds(received);
  EXPECT_EQ(robot::unitree::LowCmdCrc(plain), received.crc());
  EXPECT_EQ(plain.motor_cmd[11].tau, -5.5f);
}

TEST(UnitreeDds, LowCmdCdrBytesSitAtTheXcdr1Offsets) {
  LowCmd_ sample;
  robot::unitree::ToDds(SampleCommand(), &sample);
  sample.motor_cmd()[1].q(1.25f);
  unitree_go::msg::dds_::LowCmd_PubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&sample)());
  ASSERT_TRUE(type.serialize(&sample, &payload));
  // XCDR1 body (after the 4-byte encapsulation header), each primitive aligned to its
  // size from the body's start: head 0, level_flag 2, frame_reserve 3, sn 4, version 12,
  // bandwidth 20; motor_cmd[0].mode 22 and q 24 (34 bytes), then 36 per motor from 56
  // (mode 56, q 60); bms_cmd 740, wireless_remote 744, led 784, fan 796, gpio 798,
  // reserve 800, crc 804; 808 bytes. Not the CRC's in-memory layout (812 bytes, motors
  // at 24 + 36·i): the CRC is over the struct, never over these bytes.
  ASSERT_EQ(payload.length, 4u + 808u);
  const std::uint8_t* body = payload.data + 4;
  EXPECT_EQ(payload.data[1], 0x01);  // CDR_LE
  EXPECT_EQ(body[0], 0xFE);
  EXPECT_EQ(body[1], 0xEF);
  EXPECT_EQ(body[2], 0xFF);
  auto u32 = [&](std::size_t o) {
    std::uint32_t v;
    std::memcpy(&v, body + o, 4);
    return v;
  };
  float q1;
  std::memcpy(&q1, body + 60, 4);
  EXPECT_EQ(body[22], 0x01);  // motor_cmd[0].mode
  EXPECT_EQ(body[56], 0x01);  // motor_cmd[1].mode
  EXPECT_EQ(q1, 1.25f);
  EXPECT_EQ(body[798], 3);   // gpio
  EXPECT_EQ(u32(800), 99u);  // reserve
  EXPECT_EQ(u32(804), sample.crc());
}

}  // namespace
}  // namespace quadmpc
