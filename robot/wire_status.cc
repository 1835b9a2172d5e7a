#include "robot/wire_status.h"

#include <sstream>

namespace quadmpc::robot {

const char* to_string(WireStatus status) {
  switch (status) {
    case WireStatus::kOk:
      return "ok";
    case WireStatus::kWrongSize:
      return "wrong size";
    case WireStatus::kBadLevelFlag:
      return "bad level flag";
    case WireStatus::kBadCrc:
      return "bad crc";
    case WireStatus::kNonFinite:
      return "non-finite";
    case WireStatus::kOutOfRange:
      return "out of range";
  }
  return "unknown";
}

std::string Describe(const WireResult& result) {
  std::ostringstream out;
  out << to_string(result.status);
  if (result.ok()) return out.str();
  out << ":";
  if (result.motor >= 0) out << " motor " << result.motor;
  out << " " << result.field << " = " << result.value;
  return out.str();
}

}  // namespace quadmpc::robot
