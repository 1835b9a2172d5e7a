// The Unitree A1 as a Simbody multibody plant, built from the URDF.
//
// Model: floating trunk (Free mobilizer) and 12 revolute joints (Pin) with limit stops;
// links joined by fixed joints are lumped into their moving parent. Compliant Hertz contact
// (CompliantContactSubsystem) between a ground half-space (z = 0) and sphere feet, plus
// spheres at the trunk corners, knees and shoulders so a lying or fallen robot rests on
// its body. Motors as on the A1: every physics step
//   tau = clamp(tau_ff + kp (q_des - q) + kd (qd_des - qd), -effort, +effort)
// with the URDF effort limit; while the torque drives the joint (tau qd > 0) it is further
// limited to effort (1 - |qd| / velocity) (a DC motor's torque-speed line, URDF velocity
// limit), so joints cannot spin up beyond the motor speed. Plus URDF joint damping and
// smoothed Coulomb friction.
// Optionally a raised platform (PlantSettings::platform): its top, sides and edges push
// the feet with the same contact law, so stepping up touches down early, stepping down late.
// Fixed-step semi-explicit Euler: the same settings, start pose and command sequence give
// a bit-identical trajectory.
//
// Commands are validated (SetCommand); a motor watchdog switches to damping
// (tau = -watchdog_damping qd) when no command was accepted for watchdog_timeout of sim
// time; it returns to kCommanded on the next accepted command.
//
// Threading: not thread-safe; use from one thread. Allocation: Simbody's contact tracking
// allocates inside Advance(); the plant is a simulator, not part of the real-time controller.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "sim/plant/plant_settings.h"
#include "sim/plant/plant_types.h"

namespace quadmpc::sim {

/// Static facts about the built model.
struct PlantInfo {
  double total_mass = 0.0;                         ///< [kg], all links
  int num_mobilized_bodies = 0;                    ///< excluding Ground
  int num_q = 0;                                   ///< generalized coordinates (19 for the A1)
  int num_u = 0;                                   ///< generalized speeds (18 for the A1)
  JointVector lower_limit = JointVector::Zero();   ///< [rad]
  JointVector upper_limit = JointVector::Zero();   ///< [rad]
  JointVector effort_limit = JointVector::Zero();  ///< [N m]
  JointVector velocity_limit =
      JointVector::Zero();                     ///< motor no-load speed [rad/s] (inf: no derating)
  JointVector damping = JointVector::Zero();   ///< URDF damping [N m s / rad]
  JointVector friction = JointVector::Zero();  ///< URDF Coulomb friction [N m]
  std::array<double, kNumLegs> foot_radius{};  ///< [m]
  std::vector<std::string> joint_names;        ///< URDF names in plant order
};

class A1Plant {
 public:
  /// Parses the URDF and builds the multibody system, then Reset(StartPose::kStanding).
  /// Throws std::invalid_argument (bad settings, listing every bad field) or
  /// std::runtime_error (URDF missing/unparsable, a joint or link not found).
  explicit A1Plant(const PlantSettings& settings);
  ~A1Plant();
  A1Plant(const A1Plant&) = delete;
  A1Plant& operator=(const A1Plant&) = delete;

  /// Restarts at t = 0 at a start pose: trunk level at x = y = 0, joints at the pose,
  /// zero velocity, the trunk placed so the lowest collision sphere just touches z = 0.
  /// Motors start in kDamping until a command is accepted (this is not a watchdog trip).
  void Reset(StartPose pose);
  /// Restarts at t = 0 with an explicit trunk pose and joint positions, zero velocity.
  void Reset(const Eigen::Vector3d& p_WB, const Eigen::Quaterniond& quat_WB, const JointVector& q);

  /// Validates and, if valid, takes the command for the following physics steps and feeds
  /// the watchdog. An invalid command is counted and leaves the previous one in force.
  [[nodiscard]] CommandStatus SetCommand(const MotorCommand& command);

  /// Takes num_steps physics steps (each of step_size), then updates sample().
  void Advance(int num_steps);

  /// State at the end of the last Advance() (or Reset()).
  const PlantSample& sample() const;
  const PlantCounters& counters() const;
  const PlantInfo& info() const;
  const PlantSettings& settings() const;
  /// Sim time [s].
  double time() const;
  /// Whether a visualizer window is open (settings.visualize and a display available).
  bool visualizer_active() const;

  /// Trunk origin height above the ground when the feet touch at a joint pose with
  /// a level trunk (kinematics only, no penetration) [m].
  double StandingHeight(const JointVector& q) const;

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

/// The 12-joint vector of a per-leg pose (hip, thigh, calf), the same on every leg except
/// that the hip angle counts outward abduction: it is negated on the right legs (FR, RR).
JointVector JointPoseFromLeg(const std::array<double, kJointsPerLeg>& leg_pose);

/// A command holding a joint pose with PD gains (no feed-forward).
MotorCommand PoseHoldCommand(const JointVector& q_des, double kp, double kd);

}  // namespace quadmpc::sim
