// What the state estimator reports about itself each tick (ControllerStatus's estimation
// fields). With the ground-truth source no estimator runs: health kOff, and the contacts
// are the RobotState's.
#pragma once

#include <array>
#include <cstdint>

namespace quadmpc::estimation {

enum class Health : std::uint8_t {
  kOff,         ///< Ground-truth source: no estimator.
  kConverging,  ///< Started or reset, not yet trusted.
  kOk,          ///< Innovations within bounds.
  kDiverged,    ///< Innovations beyond bounds for too long: the controller damps.
};

struct EstimatorReport {
  bool from_sensors = false;  ///< The estimate comes from SensorState.
  Health health = Health::kOff;
  std::array<bool, 4> contact{false, false, false, false};  ///< Believed foot contacts.
  double innovation_position = 0.0;                         ///< m, RMS over stance legs.
  double innovation_velocity = 0.0;                         ///< m/s, RMS over stance legs.
  std::int64_t resets = 0;                                  ///< Restarts (new session, divergence).
};

}  // namespace quadmpc::estimation
