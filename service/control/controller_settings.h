// Settings of the locomotion controller: MPC, gait, footholds, swing and stance gains,
// stand-up / sit-down, operator limits and state checks. Loaded from YAML
// (settings_yaml.h, deploy/config/a1.yaml); every field has an A1 default that works.
//
// Units SI, angles rad. Leg-joint gain triples are (hip, thigh, calf), applied to all legs.
// Validate() returns one message per bad field ("mpc.mu must be > 0, got -1");
// ValidateForRobot() adds the bounds the robot sets (the motor torque limit, the joint
// limits); the controller constructor throws std::invalid_argument with all of them.
// Gains are bounded by what the motor layer accepts (service/model/motor_limits.h).
#pragma once

#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "service/estimation/estimation_settings.h"
#include "service/gait/foothold_planner.h"
#include "service/gait/gait_pattern.h"
#include "service/gait/gait_scheduler.h"
#include "service/gait/swing_trajectory.h"
#include "service/model/robot_description.h"
#include "service/mpc/mpc_problem.h"
#include "service/mpc/mpc_settings.h"

namespace quadmpc::control {

/// The MPC: the solver's part (mpc::MpcSettings — formulation, solver, horizon_steps, dt,
/// eps_abs, eps_rel, max_iterations, warm_start, warm_start_shift; defaults and bounds are
/// there) and what the controller puts into each problem and does with the plan. A new
/// setup is needed to change the solver's part.
struct MpcSettings : mpc::MpcSettings {
  /// Diagonal state weight (roll, pitch, yaw, x, y, z, ωx, ωy, ωz, vx, vy, vz), >= 0.
  Eigen::Matrix<double, 12, 1> state_weight = mpc::DefaultStateWeight();
  /// Diagonal force weight per stance leg (x, y, z), > 0.
  Eigen::Vector3d force_weight = Eigen::Vector3d::Constant(mpc::kDefaultForceWeight);
  double mu = mpc::kDefaultMu;       ///< Friction coefficient of the pyramid, (0, 2].
  double f_min = mpc::kDefaultFMin;  ///< Minimum normal force of a stance leg, N, > 0.
  double f_max = mpc::kDefaultFMax;  ///< Maximum normal force of a stance leg, N, > f_min.
  /// A plan older than this many MPC periods is stale: reported, and the controller
  /// falls back to the balance force distribution. >= 1.
  double max_plan_age_periods = 4.0;
  /// The MPC's rigid body: composite inertia of the whole robot at the standing pose, times
  /// this factor (> 0). Stance legs do not turn with the trunk and swing legs lag it, so the
  /// inertia the forces meet is less than the rigid composite one (A1: legs are 55 % of the mass).
  double inertia_scale = 0.3;
  /// Integral action on the velocity: the MPC's reference velocity is the command plus
  /// gain × ∫(command − measured) dt (heading frame; vx, vy and yaw rate), bounded by the
  /// limits below and reset whenever the robot is not walking. It removes the steady lag
  /// the rigid-body model leaves (swing-leg impacts, friction). Gain 1/s, >= 0 (0 = off).
  double velocity_integral_gain = 1.0;
  double velocity_integral_limit = 0.3;  ///< |correction| of vx and vy, m/s, >= 0.
  double yaw_rate_integral_limit = 0.5;  ///< |correction| of the yaw rate, rad/s, >= 0.
  /// The same on the body height: the MPC's height reference is the command plus gain ×
  /// ∫(command − measured height) dt while walking, |correction| <= the limit. It removes
  /// the steady sag of the fast and the flight gaits. Gain 1/s, [0, 20] (0 = off); limit
  /// m, [0, 0.1].
  double height_integral_gain = 2.0;
  double height_integral_limit = 0.05;
  /// The reference velocity starts at the measured one and moves to the command at this
  /// rate, m/s², [0, 50] (0 = the command from the first step; mpc/reference_trajectory.h).
  double reference_blend_accel = 5.0;
};

/// Gait timing.
struct GaitSettings {
  /// Default period per gait, s, indexed by GaitType (stand, trot, walk, pace, bound,
  /// pronk, gallop); each in [period_min, period_max] (stand: > 0).
  std::array<double, gait::kNumGaitTypes> period{0.5, 0.28, 0.6, 0.22, 0.24, 0.25, 0.3};
  /// Stance fraction (duty factor) per gait, indexed by GaitType, in [0.2, 0.95] (stand:
  /// always 1, not settable). Default: each gait's own (gait_pattern.h: trot, pace, bound
  /// 0.5, walk 0.75, pronk 0.7, gallop 0.6).
  std::array<double, gait::kNumGaitTypes> duty = gait::kDefaultDuty;
  double step_height = 0.08;  ///< Default swing apex above the foothold, m.
  gait::GaitSchedulerSettings scheduler;
  gait::FootholdSettings foothold;  ///< nominal_foot_B is replaced from the robot model.
  gait::SwingSettings swing;
};

/// Joint gains (per role hip, thigh, calf).
struct GainSettings {
  // Stiffnesses in [0, kMaxJointKp = 1000] N·m/rad, dampings in [0, kMaxJointKd = 100]
  // N·m·s/rad (model/motor_limits.h: what the motor layer accepts).
  Eigen::Vector3d swing_kp{40, 40, 40};      ///< Swing-leg joint stiffness, N·m/rad.
  Eigen::Vector3d swing_kd{1.5, 1.5, 1.5};   ///< Swing-leg joint damping, N·m·s/rad.
  Eigen::Vector3d stance_kd{0.5, 0.5, 0.5};  ///< Stance-leg damping about the consistent qd.
  Eigen::Vector3d stand_kp{80, 80, 80};      ///< Stand-up / sit-down stiffness.
  Eigen::Vector3d stand_kd{2.5, 2.5, 2.5};   ///< Stand-up / sit-down damping.
  double damp_kd = 2.0;                      ///< Damp mode (kd only).
  /// |τ_ff| clamp per joint, N·m, in (0, the robot's smallest joint effort limit] (A1 33.5).
  double torque_limit = 33.5;
  /// A leg that has just touched down takes its planned force over this long, s, [0, 0.1]
  /// (linear from mpc.f_min; 0 = at once). A step from no force to the full planned force
  /// rings the stiff foot contact: the measured normal force overshoots the plan for a few ms.
  double touchdown_force_ramp = 0.01;
  /// Add each leg's own gravity torque to τ_ff (stance and swing): the MPC's rigid body
  /// carries the legs' mass, so the stance feet must push with the planned forces while
  /// the legs hold themselves up (the A1's legs are over half its mass).
  bool leg_gravity_compensation = true;
};

/// Stand-up and sit-down.
struct PostureSettings {
  double stand_up_duration = 1.5;  ///< Joint interpolation to the standing pose, s, (0, 2.5].
  double sit_down_duration = 1.5;  ///< Interpolation to the sitting pose, s, > 0.
  double stand_height = 0.28;      ///< Body height at the end of stand-up, m.
  /// Joint angles of the sitting (folded) pose, per role, within every leg's joint limits;
  /// the hip angle is outward (negated on the right legs). The default is the A1's
  /// power-on pose: hips splayed, so the belly rests on the ground before the motors go
  /// passive (with the hips at 0 the folded legs held the trunk at 0.10 m, and it dropped
  /// and tipped to 13 deg of roll when they went passive).
  Eigen::Vector3d sit_joint{0.6, 1.2, -2.65};
};

/// Operator command limits (clamped and reported) and shaping rates.
struct LimitSettings {
  double vx_max = 2.0;        ///< |vx|, m/s, (0, 5].
  double vy_max = 0.8;        ///< |vy|, m/s, (0, 3].
  double yaw_rate_max = 2.5;  ///< |yaw rate|, rad/s, (0, 10].
  double height_min = 0.18;   ///< Body height range, m, 0 < min < max <= 0.6.
  double height_max = 0.32;
  double step_height_min = 0.02;  ///< Swing apex range, m, 0 <= min < max.
  double step_height_max = 0.15;
  double period_min = 0.2;  ///< Gait period range, s, 0 < min < max.
  double period_max = 1.0;
  double accel_max = 3.0;        ///< Shaping: |dv/dt| of the commanded velocity, m/s², (0, 20].
  double yaw_accel_max = 6.0;    ///< |d(yaw rate)/dt|, rad/s², (0, 50].
  double height_rate_max = 0.2;  ///< |d(height)/dt|, m/s, (0, 2].
};

/// Plausibility bounds of a measured state (beyond: fault → damp).
struct StateCheckSettings {
  double max_speed = 10.0;          ///< |v|, m/s, (0, 20].
  double max_angular_rate = 40.0;   ///< |ω|, rad/s, (0, 100].
  double max_joint_speed = 60.0;    ///< |qd|, rad/s, (0, 100].
  double joint_limit_margin = 0.3;  ///< Allowed excursion beyond the URDF limits, rad, [0, 1].
  double quaternion_norm_tolerance = 0.1;  ///< | |q| − 1 | allowed.
  double max_tilt = 1.2;                   ///< Roll/pitch beyond this in locomotion → fault, rad.
};

struct ControllerSettings {
  MpcSettings mpc;
  GaitSettings gait;
  GainSettings gains;
  PostureSettings posture;
  LimitSettings limits;
  StateCheckSettings state_check;
  estimation::EstimationSettings estimation;

  /// One message per bad field; empty when valid. Allocates.
  std::vector<std::string> Validate() const;
  /// Validate() plus the bounds `robot` sets: gains.torque_limit <= its smallest joint
  /// effort, posture.sit_joint within every leg's joint limits. What the controller and
  /// the service check before start.
  std::vector<std::string> ValidateForRobot(const model::RobotDescription& robot) const;
};

}  // namespace quadmpc::control
