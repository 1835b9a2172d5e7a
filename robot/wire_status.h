// Outcome of encoding or decoding one robot wire message (A1 UDP, Unitree DDS).
// Runtime statuses, never exceptions: the bridge counts each kind and drops the message.
#pragma once

#include <string>

namespace quadmpc::robot {

enum class WireStatus {
  kOk,            ///< Encoded / decoded; every check passed.
  kWrongSize,     ///< Buffer size is not the message's size (short or long packet).
  kBadLevelFlag,  ///< levelFlag is not 0xff (low level): a high-level or foreign packet.
  kBadCrc,        ///< CRC32 in the message does not match its bytes.
  kNonFinite,     ///< A float field is NaN or infinite (`field`, `motor` say which).
  kOutOfRange,    ///< A value lies outside its wire bound (`field`, `motor`, `value`).
};

const char* to_string(WireStatus status);

/// Status plus where it was found. `field` is a static string naming the field
/// ("Kp", "q", "crc", ...), `motor` the motor index 0..19 or -1, `value` the offending
/// value (for kBadCrc: the CRC the bytes give; kWrongSize: the size received).
struct WireResult {
  WireStatus status = WireStatus::kOk;
  const char* field = "";
  int motor = -1;
  double value = 0.0;

  bool ok() const { return status == WireStatus::kOk; }
};

/// One line for a log: "out of range: motor 3 Kp = -1". Allocates; not for the hot loop.
std::string Describe(const WireResult& result);

}  // namespace quadmpc::robot
