// Bounds of a joint command that the controller and the simulator share: the
// controller's gain settings are validated against them (ControllerSettings::Validate)
// and the simulator's motor layer refuses commands beyond them (sim PlantSettings
// max_kp / max_kd default to these), so valid settings never produce refused commands.
// The torque bound is the robot's own: each joint's URDF effort limit (A1: 33.5 N·m).
#pragma once

namespace quadmpc::model {

/// Largest position gain of a joint command, N·m/rad.
inline constexpr double kMaxJointKp = 1000.0;
/// Largest velocity gain of a joint command, N·m·s/rad.
inline constexpr double kMaxJointKd = 100.0;

}  // namespace quadmpc::model
