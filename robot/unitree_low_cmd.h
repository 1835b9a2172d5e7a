// Unitree's low-level DDS command (Go2, B2: topic rt/lowcmd, type
// unitree_go::msg::dds_::LowCmd_) as a plain struct, and the CRC32 it must carry.
//
// Fields: idl/unitree/LowCmd_.idl (from unitreerobotics/unitree_ros2
// cyclonedds_ws/src/unitree/unitree_go/msg/LowCmd.msg and unitree_sdk2
// include/unitree/idl/go2/LowCmd_.hpp).
//
// The CRC is not over the DDS (CDR) serialisation: unitree_sdk2 computes
// `crc32_core((uint32_t*)&low_cmd, (sizeof(LowCmd_) >> 2) - 1)` over the generated C++
// class as it lies in memory (example/go2/go2_low_level.cpp, commit 21d0a3b), and
// unitree_ros2 copies the message into a plain, naturally aligned struct of the same
// members first (example/src/src/common/motor_crc.cpp, commit eea2719). Both are the
// natural (not packed) layout on 64-bit little-endian Linux: 812 bytes, padding after
// bandwidth (2), inside each MotorCmd after mode (3) and after gpio (1). The CRC covers
// the first 202 words, bytes [0, 808): everything but the crc itself. We lay the
// members out explicitly at those offsets with zero padding, as unitree_ros2's
// value-initialised copy (`LowCmd raw{}`) has it.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

namespace quadmpc::robot::unitree {

inline constexpr int kNumMotors = 20;
inline constexpr std::uint8_t kLowLevel = 0xff;
/// head bytes of a Go2 low-level command (unitree_sdk2 example/go2/go2_low_level.cpp).
inline constexpr std::uint8_t kHead0 = 0xFE, kHead1 = 0xEF;

struct MotorCmd {
  std::uint8_t mode = 0;  ///< 0x01 servo (FOC), 0x00 off
  float q = 0.0f, dq = 0.0f, tau = 0.0f, kp = 0.0f, kd = 0.0f;
  std::array<std::uint32_t, 3> reserve{};
};

struct BmsCmd {
  std::uint8_t off = 0;
  std::array<std::uint8_t, 3> reserve{};
};

struct LowCmd {
  std::array<std::uint8_t, 2> head{kHead0, kHead1};
  std::uint8_t level_flag = kLowLevel;
  std::uint8_t frame_reserve = 0;
  std::array<std::uint32_t, 2> sn{};
  std::array<std::uint32_t, 2> version{};
  std::uint16_t bandwidth = 0;
  std::array<MotorCmd, kNumMotors> motor_cmd{};
  BmsCmd bms_cmd;
  std::array<std::uint8_t, 40> wireless_remote{};
  std::array<std::uint8_t, 12> led{};
  std::array<std::uint8_t, 2> fan{};
  std::uint8_t gpio = 0;
  std::uint32_t reserve = 0;
  std::uint32_t crc = 0;
};

/// Offsets of the naturally aligned in-memory layout the CRC runs over.
namespace crc_layout {
inline constexpr std::size_t kSn = 4, kVersion = 12, kBandwidth = 20;
inline constexpr std::size_t kMotorCmd = 24, kMotorCmdSize = 36;  ///< mode, 3 pad, 8 words
inline constexpr std::size_t kBmsCmd = kMotorCmd + kNumMotors * kMotorCmdSize;  // 744
inline constexpr std::size_t kWirelessRemote = kBmsCmd + 4;                     // 748
inline constexpr std::size_t kLed = kWirelessRemote + 40;                       // 788
inline constexpr std::size_t kFan = kLed + 12;                                  // 800
inline constexpr std::size_t kGpio = kFan + 2;                                  // 802
inline constexpr std::size_t kReserve = 804;  ///< after 1 pad byte
inline constexpr std::size_t kCrc = 808;
inline constexpr std::size_t kSize = 812;
}  // namespace crc_layout

using LowCmdCrcBytes = std::array<std::uint8_t, crc_layout::kSize>;

/// The 812 bytes the CRC covers (plus the crc word itself, from `cmd.crc`).
void LayOutForCrc(const LowCmd& cmd, LowCmdCrcBytes* bytes);
/// CRC32 (robot/crc32.h) of `cmd` as unitree_sdk2 computes it; `cmd.crc` is not covered.
std::uint32_t LowCmdCrc(const LowCmd& cmd);

}  // namespace quadmpc::robot::unitree
