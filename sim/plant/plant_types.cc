#include "sim/plant/plant_types.h"

namespace quadmpc::sim {

std::string_view ToString(CommandStatus status) {
  switch (status) {
    case CommandStatus::kAccepted:
      return "accepted";
    case CommandStatus::kRejectedNonFinite:
      return "rejected_non_finite";
    case CommandStatus::kRejectedNegativeGain:
      return "rejected_negative_gain";
    case CommandStatus::kRejectedOutOfRange:
      return "rejected_out_of_range";
  }
  return "unknown";
}

std::string_view ToString(MotorMode mode) {
  switch (mode) {
    case MotorMode::kCommanded:
      return "commanded";
    case MotorMode::kDamping:
      return "damping";
  }
  return "unknown";
}

std::string_view ToString(StartPose pose) {
  switch (pose) {
    case StartPose::kStanding:
      return "standing";
    case StartPose::kLying:
      return "lying";
  }
  return "unknown";
}

}  // namespace quadmpc::sim
