// The A1's low-level UDP messages (Unitree legged_sdk v3.3.x): LowCmd (PC → robot) and
// LowState (robot → PC), one each per control period, as plain structs plus explicit
// little-endian encode/decode into the exact packed byte layout.
//
// Layout source: unitreerobotics/unitree_legged_sdk, tag v3.3.1 (commit 20929b5; the
// release its README names for the A1; 3.3.3/3.3.4 have the same LowCmd/LowState),
// include/unitree_legged_sdk/comm.h: `#pragma pack(1)` structs, so no padding anywhere.
// v3.3 has no `head`/`frameReserve`/BMS fields: those came with the Go1 SDK (v3.4+) and
// are the Go2 DDS layout (robot/unitree_low_cmd.h), not the A1's.
// Transport facts (same tag, udp.h): robot (low level) at 192.168.123.10:8007, the SDK's
// local port 8080.
//
// CRC: the SDK computes and checks it inside its closed binary, so which words it covers
// is not in the public source. We use the rule of every public Unitree CRC
// (robot/crc32.h): the first size/4 − 1 words, i.e. bytes [0, 4·⌊size/4⌋ − 4). For
// LowCmd (730 bytes) that is bytes 0..723 (the last 2 bytes of `reserve` are not
// covered); for LowState (891 bytes) bytes 0..883. To confirm on a real A1 (issue 18).
//
// Units as the SDK: rad, rad/s, N·m, N·m/rad, N·m·s/rad. Motor indices are the SDK's
// (robot/joint_map.h); 12..19 are unused on the A1 and sent as zeros.
// Encode/Decode do not allocate and are thread-compatible.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "robot/wire_status.h"

namespace quadmpc::robot::a1 {

inline constexpr std::uint8_t kLowLevel = 0xff;   ///< levelFlag of low-level messages
inline constexpr std::uint8_t kHighLevel = 0x00;  ///< levelFlag of high-level (v3.3)
inline constexpr int kNumMotors = 20;             ///< motor slots in every message
/// q / dq "no position / velocity loop" values of the SDK (comm.h PosStopF, VelStopF).
inline constexpr float kPosStopF = 2.146e9f;
inline constexpr float kVelStopF = 16000.0f;
inline constexpr char kRobotAddress[] = "192.168.123.10";  ///< udp.h UDP_SERVER_IP_BASIC
inline constexpr int kRobotPort = 8007;                    ///< udp.h UDP_SERVER_PORT
inline constexpr int kLocalPort = 8080;                    ///< udp.h UDP_CLIENT_PORT

struct MotorCmd {
  std::uint8_t mode = 0;  ///< 0x0A servo (closed loop), 0x00 off
  float q = 0.0f;         ///< rad, or kPosStopF
  float dq = 0.0f;        ///< rad/s, or kVelStopF
  float tau = 0.0f;       ///< N·m feed-forward
  float Kp = 0.0f;        ///< N·m/rad
  float Kd = 0.0f;        ///< N·m·s/rad
  std::array<std::uint32_t, 3> reserve{};
};

struct Led {
  std::uint8_t r = 0, g = 0, b = 0;
};

struct LowCmd {
  std::uint8_t levelFlag = kLowLevel;
  std::uint16_t commVersion = 0;
  std::uint16_t robotID = 0;
  std::uint32_t SN = 0;
  std::uint8_t bandWidth = 0;
  std::array<MotorCmd, kNumMotors> motorCmd{};
  std::array<Led, 4> led{};
  std::array<std::uint8_t, 40> wirelessRemote{};
  std::uint32_t reserve = 0;
  std::uint32_t crc = 0;  ///< Encode writes it; Decode returns the received one
};

struct Imu {
  std::array<float, 4> quaternion{};     ///< w, x, y, z
  std::array<float, 3> gyroscope{};      ///< rad/s, body frame
  std::array<float, 3> accelerometer{};  ///< m/s², body frame
  std::array<float, 3> rpy{};            ///< rad
  std::int8_t temperature = 0;           ///< °C
};

struct MotorState {
  std::uint8_t mode = 0;
  float q = 0.0f;       ///< rad
  float dq = 0.0f;      ///< rad/s
  float ddq = 0.0f;     ///< rad/s²
  float tauEst = 0.0f;  ///< N·m, from the motor current
  float q_raw = 0.0f;
  float dq_raw = 0.0f;
  float ddq_raw = 0.0f;
  std::int8_t temperature = 0;  ///< °C
  std::array<std::uint32_t, 2> reserve{};
};

struct LowState {
  std::uint8_t levelFlag = kLowLevel;
  std::uint16_t commVersion = 0;
  std::uint16_t robotID = 0;
  std::uint32_t SN = 0;
  std::uint8_t bandWidth = 0;
  Imu imu;
  std::array<MotorState, kNumMotors> motorState{};
  std::array<std::int16_t, 4> footForce{};  ///< raw foot sensor readings
  std::array<std::int16_t, 4> footForceEst{};
  std::uint32_t tick = 0;  ///< µs, the motion controller's clock
  std::array<std::uint8_t, 40> wirelessRemote{};
  std::uint32_t reserve = 0;
  std::uint32_t crc = 0;
};

/// Byte offsets of the packed layout (comm.h v3.3.1, pack(1)).
namespace layout {
inline constexpr std::size_t kHeader = 10;         ///< levelFlag..bandWidth: 1+2+2+4+1
inline constexpr std::size_t kMotorCmdSize = 33;   ///< 1 + 5·4 + 3·4
inline constexpr std::size_t kMotorCmd = kHeader;  ///< motorCmd[0]
inline constexpr std::size_t kCmdLed = kMotorCmd + kNumMotors * kMotorCmdSize;  // 670
inline constexpr std::size_t kCmdWireless = kCmdLed + 4 * 3;                    // 682
inline constexpr std::size_t kCmdReserve = kCmdWireless + 40;                   // 722
inline constexpr std::size_t kCmdCrc = kCmdReserve + 4;                         // 726
inline constexpr std::size_t kLowCmdSize = kCmdCrc + 4;                         // 730

inline constexpr std::size_t kImu = kHeader;  ///< 4+3+3+3 floats + int8 = 53
inline constexpr std::size_t kImuSize = 53;
inline constexpr std::size_t kMotorStateSize = 38;           ///< 1 + 7·4 + 1 + 2·4
inline constexpr std::size_t kMotorState = kImu + kImuSize;  // 63
inline constexpr std::size_t kFootForce = kMotorState + kNumMotors * kMotorStateSize;  // 823
inline constexpr std::size_t kFootForceEst = kFootForce + 8;                           // 831
inline constexpr std::size_t kTick = kFootForceEst + 8;                                // 839
inline constexpr std::size_t kStateWireless = kTick + 4;                               // 843
inline constexpr std::size_t kStateReserve = kStateWireless + 40;                      // 883
inline constexpr std::size_t kStateCrc = kStateReserve + 4;                            // 887
inline constexpr std::size_t kLowStateSize = kStateCrc + 4;                            // 891
}  // namespace layout

inline constexpr std::size_t kLowCmdSize = layout::kLowCmdSize;
inline constexpr std::size_t kLowStateSize = layout::kLowStateSize;
static_assert(kLowCmdSize == 730 && kLowStateSize == 891);

using LowCmdBytes = std::array<std::uint8_t, kLowCmdSize>;
using LowStateBytes = std::array<std::uint8_t, kLowStateSize>;

/// Bounds a LowCmd must satisfy to be encoded (or accepted by a fake robot). Wire
/// sanity, not the robot's joint limits (those are the bridge's safety layer).
struct CommandBounds {
  float max_abs_q = 12.6f;    ///< rad (4π), unless q == kPosStopF
  float max_abs_dq = 100.0f;  ///< rad/s, unless dq == kVelStopF
  float max_abs_tau = 33.5f;  ///< N·m, the A1 motor's peak torque
  float max_kp = 500.0f;      ///< N·m/rad, Kp in [0, max_kp]
  float max_kd = 50.0f;       ///< N·m·s/rad, Kd in [0, max_kd]
};

/// First non-finite or out-of-range motor field of `cmd` (all 20 motors), or kOk.
WireResult CheckLowCmd(const LowCmd& cmd, const CommandBounds& bounds = {});

/// Checks `cmd`, then writes it into `bytes` with the CRC of those bytes (`cmd.crc` is
/// ignored); `bytes` is untouched unless kOk.
[[nodiscard]] WireResult EncodeLowCmd(const LowCmd& cmd, LowCmdBytes* bytes,
                                      const CommandBounds& bounds = {});
/// Parses `size` bytes: kWrongSize, kBadCrc, kBadLevelFlag, then CheckLowCmd; `cmd`
/// is written only when kOk.
[[nodiscard]] WireResult DecodeLowCmd(const std::uint8_t* bytes, std::size_t size, LowCmd* cmd,
                                      const CommandBounds& bounds = {});

/// Writes `state` with its CRC into `bytes` (the fake robot's side). Always kOk: a robot
/// reports what it measures, NaN included; the receiver's sensor check judges it.
[[nodiscard]] WireResult EncodeLowState(const LowState& state, LowStateBytes* bytes);
/// Parses `size` bytes: kWrongSize, kBadCrc, kBadLevelFlag; `state` written only when kOk.
/// Values are not judged here (the service's sensor check does).
[[nodiscard]] WireResult DecodeLowState(const std::uint8_t* bytes, std::size_t size,
                                        LowState* state);

}  // namespace quadmpc::robot::a1
