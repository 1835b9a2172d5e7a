// The A1's legged_sdk v3.3 low-level messages at byte level: sizes and offsets against a
// packed mirror of comm.h (v3.3.1) that the compiler lays out, round trips, CRC values
// from an independent implementation, corruption and bad commands refused with a reason.
#include "robot/a1_low_level.h"

#include <cmath>
#include <cstddef>
#include <cstring>
#include <limits>

#include <gtest/gtest.h>

#include "tests/robot/crc_reference.h"
#include "tests/support/alloc_counter.h"

namespace quadmpc::robot::a1 {
namespace {

// The v3.3.1 structs as comm.h declares them (pack(1)), written here from the field
// list for the compiler to lay out: an independent check of robot/a1_low_level.h.
#pragma pack(push, 1)
struct MirrorMotorCmd {
  std::uint8_t mode;
  float q, dq, tau, Kp, Kd;
  std::uint32_t reserve[3];
};
struct MirrorLowCmd {
  std::uint8_t levelFlag;
  std::uint16_t commVersion, robotID;
  std::uint32_t SN;
  std::uint8_t bandWidth;
  MirrorMotorCmd motorCmd[20];
  std::uint8_t led[4][3];
  std::uint8_t wirelessRemote[40];
  std::uint32_t reserve, crc;
};
struct MirrorImu {
  float quaternion[4], gyroscope[3], accelerometer[3], rpy[3];
  std::int8_t temperature;
};
struct MirrorMotorState {
  std::uint8_t mode;
  float q, dq, ddq, tauEst, q_raw, dq_raw, ddq_raw;
  std::int8_t temperature;
  std::uint32_t reserve[2];
};
struct MirrorLowState {
  std::uint8_t levelFlag;
  std::uint16_t commVersion, robotID;
  std::uint32_t SN;
  std::uint8_t bandWidth;
  MirrorImu imu;
  MirrorMotorState motorState[20];
  std::int16_t footForce[4], footForceEst[4];
  std::uint32_t tick;
  std::uint8_t wirelessRemote[40];
  std::uint32_t reserve, crc;
};
#pragma pack(pop)

TEST(A1LowLevel, SizesMatchThePackedHeader) {
  EXPECT_EQ(sizeof(MirrorMotorCmd), layout::kMotorCmdSize);
  EXPECT_EQ(sizeof(MirrorLowCmd), kLowCmdSize);
  EXPECT_EQ(kLowCmdSize, 730u);
  EXPECT_EQ(sizeof(MirrorImu), layout::kImuSize);
  EXPECT_EQ(sizeof(MirrorMotorState), layout::kMotorStateSize);
  EXPECT_EQ(sizeof(MirrorLowState), kLowStateSize);
  EXPECT_EQ(kLowStateSize, 891u);
}

TEST(A1LowLevel, OffsetsMatchThePackedHeader) {
  EXPECT_EQ(offsetof(MirrorLowCmd, bandWidth), 9u);
  EXPECT_EQ(offsetof(MirrorLowCmd, motorCmd), layout::kMotorCmd);
  EXPECT_EQ(offsetof(MirrorLowCmd, led), layout::kCmdLed);
  EXPECT_EQ(offsetof(MirrorLowCmd, wirelessRemote), layout::kCmdWireless);
  EXPECT_EQ(offsetof(MirrorLowCmd, reserve), layout::kCmdReserve);
  EXPECT_EQ(offsetof(MirrorLowCmd, crc), layout::kCmdCrc);
  EXPECT_EQ(offsetof(MirrorLowCmd, crc), 726u);
  EXPECT_EQ(offsetof(MirrorLowState, imu), layout::kImu);
  EXPECT_EQ(offsetof(MirrorLowState, motorState), layout::kMotorState);
  EXPECT_EQ(offsetof(MirrorLowState, footForce), layout::kFootForce);
  EXPECT_EQ(offsetof(MirrorLowState, footForceEst), layout::kFootForceEst);
  EXPECT_EQ(offsetof(MirrorLowState, tick), layout::kTick);
  EXPECT_EQ(offsetof(MirrorLowState, wirelessRemote), layout::kStateWireless);
  EXPECT_EQ(offsetof(MirrorLowState, reserve), layout::kStateReserve);
  EXPECT_EQ(offsetof(MirrorLowState, crc), layout::kStateCrc);
  EXPECT_EQ(offsetof(MirrorLowState, crc), 887u);
}

/// A command whose every field is distinct and in range.
LowCmd SampleCommand() {
  LowCmd cmd;
  cmd.commVersion = 0x0102;
  cmd.robotID = 0x0304;
  cmd.SN = 0x05060708;
  cmd.bandWidth = 0x3a;
  for (int i = 0; i < kNumMotors; ++i) {
    MotorCmd& m = cmd.motorCmd[i];
    m.mode = i < 12 ? 0x0A : 0x00;
    m.q = 0.1f * i - 1.0f;
    m.dq = 0.5f * i;
    m.tau = -0.25f * i;
    m.Kp = 20.0f + i;
    m.Kd = 0.5f + 0.01f * i;
    m.reserve = {std::uint32_t(i), std::uint32_t(100 + i), std::uint32_t(200 + i)};
  }
  for (int i = 0; i < 4; ++i)
    cmd.led[i] = {std::uint8_t(i), std::uint8_t(10 + i), std::uint8_t(20 + i)};
  for (int i = 0; i < 40; ++i) cmd.wirelessRemote[i] = static_cast<std::uint8_t>(3 * i);
  cmd.reserve = 0xdeadbeef;
  return cmd;
}

LowState SampleState() {
  LowState s;
  s.commVersion = 7;
  s.robotID = 8;
  s.SN = 9;
  s.bandWidth = 10;
  s.imu.quaternion = {0.99f, 0.01f, -0.02f, 0.1f};
  s.imu.gyroscope = {0.1f, -0.2f, 0.3f};
  s.imu.accelerometer = {0.05f, -0.04f, 9.81f};
  s.imu.rpy = {0.02f, -0.04f, 0.2f};
  s.imu.temperature = -5;
  for (int i = 0; i < kNumMotors; ++i) {
    MotorState& m = s.motorState[i];
    m.mode = 0x0A;
    m.q = 0.01f * i;
    m.dq = -0.1f * i;
    m.ddq = 1.5f * i;
    m.tauEst = 0.3f * i - 2.0f;
    m.q_raw = m.q + 1e-3f;
    m.dq_raw = m.dq + 1e-3f;
    m.ddq_raw = m.ddq + 1e-3f;
    m.temperature = static_cast<std::int8_t>(30 + i);
    m.reserve = {std::uint32_t(i), std::uint32_t(~i)};
  }
  s.footForce = {120, -3, 250, 32000};
  s.footForceEst = {-120, 3, -250, -32000};
  s.tick = 123456789;
  for (int i = 0; i < 40; ++i) s.wirelessRemote[i] = static_cast<std::uint8_t>(255 - i);
  s.reserve = 42;
  return s;
}

TEST(A1LowLevel, CommandRoundTripsAndMatchesTheMirrorBytes) {
  const LowCmd cmd = SampleCommand();
  LowCmdBytes bytes{};
  ASSERT_TRUE(EncodeLowCmd(cmd, &bytes).ok());

  // The host is little-endian, like the robot: the packed mirror's memory is the wire.
  MirrorLowCmd mirror{};
  mirror.levelFlag = cmd.levelFlag;
  mirror.commVersion = cmd.commVersion;
  mirror.robotID = cmd.robotID;
  mirror.SN = cmd.SN;
  mirror.bandWidth = cmd.bandWidth;
  for (int i = 0; i < kNumMotors; ++i) {
    const MotorCmd& m = cmd.motorCmd[i];
    mirror.motorCmd[i] = {
        m.mode, m.q, m.dq, m.tau, m.Kp, m.Kd, {m.reserve[0], m.reserve[1], m.reserve[2]}};
  }
  for (int i = 0; i < 4; ++i) {
    mirror.led[i][0] = cmd.led[i].r;
    mirror.led[i][1] = cmd.led[i].g;
    mirror.led[i][2] = cmd.led[i].b;
  }
  std::memcpy(mirror.wirelessRemote, cmd.wirelessRemote.data(), 40);
  mirror.reserve = cmd.reserve;
  mirror.crc = testing::UnitreeReferenceCrc(reinterpret_cast<const std::uint8_t*>(&mirror),
                                            sizeof(mirror) / 4 - 1);
  EXPECT_EQ(std::memcmp(&mirror, bytes.data(), kLowCmdSize), 0);

  LowCmd decoded;
  const WireResult result = DecodeLowCmd(bytes.data(), bytes.size(), &decoded);
  ASSERT_TRUE(result.ok()) << Describe(result);
  EXPECT_EQ(decoded.crc, mirror.crc);
  EXPECT_EQ(decoded.SN, cmd.SN);
  EXPECT_EQ(decoded.bandWidth, cmd.bandWidth);
  for (int i = 0; i < kNumMotors; ++i) {
    EXPECT_EQ(decoded.motorCmd[i].mode, cmd.motorCmd[i].mode);
    EXPECT_EQ(decoded.motorCmd[i].q, cmd.motorCmd[i].q);
    EXPECT_EQ(decoded.motorCmd[i].Kd, cmd.motorCmd[i].Kd);
    EXPECT_EQ(decoded.motorCmd[i].reserve, cmd.motorCmd[i].reserve);
  }
  EXPECT_EQ(decoded.led[3].b, 23);
  EXPECT_EQ(decoded.wirelessRemote, cmd.wirelessRemote);
  EXPECT_EQ(decoded.reserve, cmd.reserve);
}

TEST(A1LowLevel, StateRoundTripsAndMatchesTheMirrorBytes) {
  const LowState state = SampleState();
  LowStateBytes bytes{};
  ASSERT_TRUE(EncodeLowState(state, &bytes).ok());

  MirrorLowState mirror{};
  mirror.levelFlag = state.levelFlag;
  mirror.commVersion = state.commVersion;
  mirror.robotID = state.robotID;
  mirror.SN = state.SN;
  mirror.bandWidth = state.bandWidth;
  std::memcpy(mirror.imu.quaternion, state.imu.quaternion.data(), 16);
  std::memcpy(mirror.imu.gyroscope, state.imu.gyroscope.data(), 12);
  std::memcpy(mirror.imu.accelerometer, state.imu.accelerometer.data(), 12);
  std::memcpy(mirror.imu.rpy, state.imu.rpy.data(), 12);
  mirror.imu.temperature = state.imu.temperature;
  for (int i = 0; i < kNumMotors; ++i) {
    const MotorState& m = state.motorState[i];
    mirror.motorState[i] = {
        m.mode,  m.q,      m.dq,      m.ddq,         m.tauEst,
        m.q_raw, m.dq_raw, m.ddq_raw, m.temperature, {m.reserve[0], m.reserve[1]}};
  }
  std::memcpy(mirror.footForce, state.footForce.data(), 8);
  std::memcpy(mirror.footForceEst, state.footForceEst.data(), 8);
  mirror.tick = state.tick;
  std::memcpy(mirror.wirelessRemote, state.wirelessRemote.data(), 40);
  mirror.reserve = state.reserve;
  mirror.crc = testing::UnitreeReferenceCrc(reinterpret_cast<const std::uint8_t*>(&mirror),
                                            sizeof(mirror) / 4 - 1);
  EXPECT_EQ(std::memcmp(&mirror, bytes.data(), kLowStateSize), 0);

  LowState decoded;
  const WireResult result = DecodeLowState(bytes.data(), bytes.size(), &decoded);
  ASSERT_TRUE(result.ok()) << Describe(result);
  EXPECT_EQ(decoded.imu.quaternion, state.imu.quaternion);
  EXPECT_EQ(decoded.imu.accelerometer, state.imu.accelerometer);
  EXPECT_EQ(decoded.imu.temperature, -5);
  for (int i = 0; i < kNumMotors; ++i) {
    EXPECT_EQ(decoded.motorState[i].q, state.motorState[i].q);
    EXPECT_EQ(decoded.motorState[i].tauEst, state.motorState[i].tauEst);
    EXPECT_EQ(decoded.motorState[i].temperature, state.motorState[i].temperature);
    EXPECT_EQ(decoded.motorState[i].reserve, state.motorState[i].reserve);
  }
  EXPECT_EQ(decoded.footForce, state.footForce);
  EXPECT_EQ(decoded.footForceEst, state.footForceEst);
  EXPECT_EQ(decoded.tick, 123456789u);
  EXPECT_EQ(decoded.crc, mirror.crc);
}

TEST(A1LowLevel, DefaultMessagesCarryTheReferenceCrc) {
  // Values from the Python reference: all bytes zero but levelFlag 0xff.
  LowCmdBytes cmd_bytes{};
  ASSERT_TRUE(EncodeLowCmd(LowCmd{}, &cmd_bytes).ok());
  EXPECT_EQ(cmd_bytes[0], 0xff);
  EXPECT_EQ(cmd_bytes[726] | cmd_bytes[727] << 8 | cmd_bytes[728] << 16 |
                std::uint32_t(cmd_bytes[729]) << 24,
            0xB0253D4Cu);
  LowStateBytes state_bytes{};
  ASSERT_TRUE(EncodeLowState(LowState{}, &state_bytes).ok());
  EXPECT_EQ(state_bytes[887] | state_bytes[888] << 8 | state_bytes[889] << 16 |
                std::uint32_t(state_bytes[890]) << 24,
            0xBE954E4Bu);
}

TEST(A1LowLevel, EveryCoveredByteFlipIsDetected) {
  LowCmdBytes bytes{};
  ASSERT_TRUE(EncodeLowCmd(SampleCommand(), &bytes).ok());
  LowCmd decoded;
  // Bytes 0..723 are under the CRC; 724, 725 (upper half of reserve) are not (730 is not
  // a multiple of 4), and 726..729 are the crc itself.
  for (std::size_t i = 0; i < kLowCmdSize; ++i) {
    LowCmdBytes corrupt = bytes;
    corrupt[i] ^= 0x10;
    const WireResult r = DecodeLowCmd(corrupt.data(), corrupt.size(), &decoded);
    if (i == 724 || i == 725) {
      EXPECT_TRUE(r.ok()) << "byte " << i;
    } else {
      EXPECT_EQ(r.status, WireStatus::kBadCrc) << "byte " << i;
    }
  }
  LowStateBytes state{};
  ASSERT_TRUE(EncodeLowState(SampleState(), &state).ok());
  LowState decoded_state;
  for (std::size_t i : {std::size_t(0), std::size_t(62), std::size_t(500), std::size_t(883)}) {
    LowStateBytes corrupt = state;
    corrupt[i] ^= 0x01;
    EXPECT_EQ(DecodeLowState(corrupt.data(), corrupt.size(), &decoded_state).status,
              WireStatus::kBadCrc)
        << "byte " << i;
  }
}

TEST(A1LowLevel, ShortLongAndHighLevelPacketsAreRefused) {
  LowStateBytes bytes{};
  ASSERT_TRUE(EncodeLowState(SampleState(), &bytes).ok());
  LowState decoded;
  WireResult r = DecodeLowState(bytes.data(), bytes.size() - 1, &decoded);
  EXPECT_EQ(r.status, WireStatus::kWrongSize);
  EXPECT_EQ(r.value, 890.0);
  std::uint8_t longer[kLowStateSize + 4] = {};
  std::memcpy(longer, bytes.data(), kLowStateSize);
  EXPECT_EQ(DecodeLowState(longer, sizeof longer, &decoded).status, WireStatus::kWrongSize);

  LowState high = SampleState();
  high.levelFlag = kHighLevel;
  ASSERT_TRUE(EncodeLowState(high, &bytes).ok());
  r = DecodeLowState(bytes.data(), bytes.size(), &decoded);
  EXPECT_EQ(r.status, WireStatus::kBadLevelFlag);
  EXPECT_NE(Describe(r).find("levelFlag = 0"), std::string::npos) << Describe(r);
}

TEST(A1LowLevel, BadCommandsAreRefusedWithAReason) {
  struct Case {
    int motor;
    float MotorCmd::*field;
    float value;
    WireStatus status;
    const char* reason;
  };
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  const Case cases[] = {
      {3, &MotorCmd::q, nan, WireStatus::kNonFinite, "non-finite: motor 3 q = nan"},
      {0, &MotorCmd::dq, -inf, WireStatus::kNonFinite, "non-finite: motor 0 dq = -inf"},
      {11, &MotorCmd::tau, 40.0f, WireStatus::kOutOfRange, "out of range: motor 11 tau = 40"},
      {5, &MotorCmd::Kp, -1.0f, WireStatus::kOutOfRange, "out of range: motor 5 Kp = -1"},
      {7, &MotorCmd::Kd, 60.0f, WireStatus::kOutOfRange, "out of range: motor 7 Kd = 60"},
      {19, &MotorCmd::q, 13.0f, WireStatus::kOutOfRange, "out of range: motor 19 q = 13"},
  };
  for (const Case& c : cases) {
    LowCmd cmd = SampleCommand();
    cmd.motorCmd[c.motor].*c.field = c.value;
    LowCmdBytes bytes{};
    bytes.fill(0x5a);
    const WireResult r = EncodeLowCmd(cmd, &bytes);
    EXPECT_EQ(r.status, c.status) << c.reason;
    EXPECT_NE(Describe(r).find(c.reason), std::string::npos) << Describe(r);
    EXPECT_EQ(bytes[0], 0x5a) << "buffer written despite " << c.reason;
  }
}

TEST(A1LowLevel, StopValuesAreAccepted) {
  LowCmd cmd = SampleCommand();
  cmd.motorCmd[2].q = kPosStopF;
  cmd.motorCmd[2].dq = kVelStopF;
  LowCmdBytes bytes{};
  ASSERT_TRUE(EncodeLowCmd(cmd, &bytes).ok());
  LowCmd decoded;
  ASSERT_TRUE(DecodeLowCmd(bytes.data(), bytes.size(), &decoded).ok());
  EXPECT_EQ(decoded.motorCmd[2].q, kPosStopF);
}

TEST(A1LowLevel, DecodeRefusesAnOutOfRangeCommandWithAValidCrc) {
  // A foreign sender with a correct CRC cannot get a negative gain past the fake robot.
  LowCmd cmd = SampleCommand();
  LowCmdBytes bytes{};
  CommandBounds wide;
  wide.max_kp = 1e6f;
  cmd.motorCmd[4].Kp = 900.0f;
  ASSERT_TRUE(EncodeLowCmd(cmd, &bytes, wide).ok());
  LowCmd decoded;
  const WireResult r = DecodeLowCmd(bytes.data(), bytes.size(), &decoded);
  EXPECT_EQ(r.status, WireStatus::kOutOfRange);
  EXPECT_EQ(r.motor, 4);
}

TEST(A1LowLevel, EncodeAndDecodeDoNotAllocate) {
  const LowCmd cmd = SampleCommand();
  const LowState state = SampleState();
  LowCmdBytes cmd_bytes{};
  LowStateBytes state_bytes{};
  LowCmd cmd_out;
  LowState state_out;
  LowCmd bad = cmd;
  bad.motorCmd[0].Kp = -1.0f;
  int failures = 0;
  quadmpc::testing::AllocationCounter counter;
  failures += !EncodeLowCmd(cmd, &cmd_bytes).ok();
  failures += !DecodeLowCmd(cmd_bytes.data(), cmd_bytes.size(), &cmd_out).ok();
  failures += !EncodeLowState(state, &state_bytes).ok();
  failures += !DecodeLowState(state_bytes.data(), state_bytes.size(), &state_out).ok();
  failures += EncodeLowCmd(bad, &cmd_bytes).ok();  // the refusal path too
  EXPECT_EQ(counter.count(), 0);
  EXPECT_EQ(failures, 0);
}

}  // namespace
}  // namespace quadmpc::robot::a1
