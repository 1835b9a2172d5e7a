// The locomotion controller: one Step() per state sample → one joint command.
//
//   state check → command clamp + shaping → state machine
//     locomotion: gait schedule → footholds → MPC (every dt_mpc) → stance τ = −J_Bᵀ R_WBᵀ f_W
//                 + swing trajectory → IK → q_des, qd_des with kp/kd
//
// Modes (ModeMachine, mode_machine.h has the rules): passive → stand-up (joint
// interpolation from whatever pose, incl. lying, to the standing pose in
// posture.stand_up_duration ≤ 2.5 s) → locomotion (stand gait or the commanded gait; MPC
// balancing) → sit-down (stop, stand gait, then interpolate to the sitting pose) → passive.
// Any rejected state sample (non-finite, implausible, tilt beyond state_check.max_tilt while
// standing/walking) → damp, counted by reason. A locomotion command that arrives during
// stand-up takes effect once standing.
//
// MPC execution (MpcExecution):
//  - kSynchronous: Step() solves with the owned ForceSolver at the tick the MPC is due
//    (deterministic; lock-step sims).
//  - kExternal: Step() never solves. When the MPC is due it posts a snapshot (PlanRequest)
//    to plan_exchange() and carries on with the plan it has, shifted in time; a worker
//    thread solves it (SolvePlan) and posts the result, which the next Step() adopts.
// In both modes a failed solve keeps the previous plan (shifted) and is counted; a plan
// older than mpc.max_plan_age_periods MPC periods (or none) is replaced by the
// BalanceForceSolver's distribution (counted as fallback).
//
// Frames: W world (z up), B trunk. Joint order 3·leg + role (model/leg_index.h).
// Allocation: the constructor allocates; Step(), Damp() and the accessors do not (with
// the riccati_ipm backend, see convex_mpc.h's exception: its solves in a walking gait do)
// (tests/service/control proves it). Not thread-safe except through plan_exchange().
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <string_view>

#include <Eigen/Core>

#include "service/control/balance_force_solver.h"
#include "service/control/command.h"
#include "service/control/controller_settings.h"
#include "service/control/force_plan.h"
#include "service/control/leg_control.h"
#include "service/control/mode_machine.h"
#include "service/control/plan_exchange.h"
#include "service/control/robot_state.h"
#include "service/gait/foothold_planner.h"
#include "service/gait/gait_scheduler.h"
#include "service/gait/swing_trajectory.h"
#include "service/model/robot_description.h"
#include "service/mpc/mpc_problem.h"

namespace quadmpc::control {

enum class MpcExecution : std::uint8_t { kSynchronous, kExternal };

/// What the controller reports (ControllerStatus + parts of FootForces).
struct ControllerStatus {
  ControllerMode mode = ControllerMode::kPassive;
  gait::GaitType gait = gait::GaitType::kStand;  ///< Active pattern.
  double phase = 0.0;                            ///< Global gait phase, [0, 1).
  std::array<gait::LegMode, 4> leg_mode{};       ///< Per leg FR, FL, RR, RL.
  std::array<double, 4> swing_progress{};        ///< [0, 1].
  // MPC
  PlanStatus mpc_status = PlanStatus::kNone;  ///< Of the latest solve adopted or failed.
  bool qp_ran = false;                        ///< That solve ran a QP (ForceSolveInfo).
  qp::SolveStatus qp_status = qp::SolveStatus::kInvalidInput;  ///< The QP's own outcome.
  double mpc_solve_time_s = 0.0;                               ///< Of the latest solve.
  int mpc_iterations = 0;
  int horizon_steps = 0;
  double plan_age_s = 0.0;          ///< Now − start time of the plan in force.
  double ground_z = 0.0;            ///< Estimated ground height under the stance feet, m (world z).
  bool using_fallback = false;      ///< The balance fallback plan is in force.
  std::int64_t mpc_solves = 0;      ///< Solves done (sync) or results adopted (external).
  std::int64_t mpc_failures = 0;    ///< Unusable results (previous plan kept).
  std::int64_t fallback_ticks = 0;  ///< Ticks on the balance fallback.
  std::int64_t fallback_plans = 0;  ///< Balance fallback plans computed.
  std::int64_t event_replans = 0;   ///< MPC runs brought forward by a touchdown / liftoff.
  std::int64_t mpc_requests_dropped = 0;  ///< External: post refused (lock busy).
  /// Leg ticks whose IK target was out of reach or beyond a joint limit (swing legs and
  /// the stand-up pose): the nearest pose was commanded instead.
  std::int64_t ik_failures = 0;
  // Commands
  std::uint32_t clamp_flags = 0;      ///< ClampFlag bits of the latest command.
  std::int64_t clamped_commands = 0;  ///< Steps whose command was clamped.
  // Faults
  StateFault last_fault =
      StateFault::kNone;  ///< The fault that caused the damping now; kNone otherwise.
  std::array<std::int64_t, kNumStateFaults> fault_counts{};  ///< Indexed by StateFault.
  std::int64_t ignored_samples = 0;                          ///< Time not increasing.
  // Contact events (from the gait scheduler)
  gait::ContactCounters contact_counters;
  std::array<bool, 4> early_touchdown{};  ///< This tick.
  std::array<bool, 4> late{};             ///< Leg currently late.
};

/// Everything one Step() produces.
struct ControllerOutput {
  JointCommand joint;
  std::array<Eigen::Vector3d, 4>
      foot_force_W{};            ///< Applied reaction forces on the robot, N (0 in swing).
  std::array<bool, 4> stance{};  ///< Leg treated as stance this tick.
  std::array<Eigen::Vector3d, 4>
      foothold_W{};  ///< Planned touchdown (swing) / current foot (stance).
  ControllerStatus status;
};

class LocomotionController {
 public:
  /// Minimum time of valid samples in damp before a stand command is obeyed, s.
  static constexpr double kFaultHoldTime = ModeMachine::kFaultHoldTime;

  /// Throws std::invalid_argument listing ControllerSettings::Validate()'s messages.
  /// `solver`: the MPC for kSynchronous (null = BalanceForceSolver stand-in); unused in
  /// kExternal (the worker owns its solver).
  LocomotionController(const model::RobotDescription& robot, const ControllerSettings& settings,
                       std::unique_ptr<ForceSolver> solver,
                       MpcExecution execution = MpcExecution::kSynchronous);

  /// Back to passive, counters zeroed, schedule reset (e.g. the sim restarted).
  void Reset();

  /// One control tick. `state.time` must increase; a sample that does not is ignored
  /// (the previous output is returned). Never throws, never allocates.
  const ControllerOutput& Step(const RobotStateSample& state, const LocomotionCommand& command);

  /// Stale input (no state): switches to damp and returns the kd-only command.
  const ControllerOutput& Damp();

  /// kExternal: the hand-off the worker thread uses.
  PlanExchange& plan_exchange() { return exchange_; }
  /// Seq of the latest request posted (kExternal) or solved (kSynchronous).
  std::uint64_t last_request_seq() const { return request_seq_; }

  const ControllerOutput& output() const { return out_; }
  /// The command of the latest Step that took one, clamped to the limits (what it obeyed).
  const LocomotionCommand& clamped_command() const { return clamped_; }
  /// The latest Step took its command (false: the sample was ignored or rejected, or Damp).
  bool took_command() const { return took_command_; }
  ControllerMode mode() const { return modes_.mode(); }
  const ControllerSettings& settings() const { return settings_; }
  const gait::GaitScheduler& scheduler() const { return scheduler_; }
  /// The problem built at the last MPC tick (for tests and logging).
  const mpc::MpcProblem& last_problem() const { return request_.problem; }
  /// The plan in force.
  const PlanResult& plan() const { return plan_; }
  /// Robot mass and composite inertia (standing pose) the MPC uses.
  double mass() const { return mass_; }
  const Eigen::Matrix3d& inertia() const { return inertia_; }
  /// The standing pose for body height h (feet under the hips), rad.
  model::JointVector StandingPose(double height) const;
  /// The sitting pose: posture.sit_joint on every leg, the hip mirrored on the right legs.
  model::JointVector SittingPose() const;

 private:
  void ComputeKinematics(const RobotStateSample& s);
  /// Takes the pose at s as the start of the posture a mode transition began.
  void StartPosture(const RobotStateSample& s, PostureStart posture);
  void ShapeCommand(const RobotStateSample& s, double dt, const LocomotionCommand& cmd);
  /// Integrates the body height error while walking (mpc.height_integral_gain, _limit).
  void UpdateHeightIntegral(const RobotStateSample& s, double dt, bool moving);
  void EnterLocomotion(const RobotStateSample& s);
  void PosturePhase(const RobotStateSample& s, double duration, bool feed_forward);
  void LocomotionTick(const RobotStateSample& s, const LocomotionCommand& cmd);
  void RunMpcIfDue(const RobotStateSample& s);
  /// The foothold planner's input from the sample and the shaped command.
  gait::FootholdInput FootholdInputFor(const RobotStateSample& s) const;
  /// Force of stance leg `leg` from the plan at time t (see LocomotionTick).
  Eigen::Vector3d PlannedForce(int leg, double t) const;
  // The share of its planned force a stance leg takes at time t: ramps from f_min to 1
  // over gains.touchdown_force_ramp after its stance began.
  double TouchdownForceShare(int leg, double t, double planned_fz) const;
  void BuildProblem(const RobotStateSample& s, bool new_request);
  void Adopt(PlanResult* candidate);
  void AdoptPlans(const RobotStateSample& s);
  void StanceLeg(int leg, const RobotStateSample& s, const Eigen::Vector3d& f_W);
  void SwingLeg(int leg, const RobotStateSample& s);
  void PassiveCommand();
  void DampCommand();
  void FillStatus();

  const model::RobotDescription& robot_;
  ControllerSettings settings_;
  MpcExecution execution_;
  std::unique_ptr<ForceSolver> solver_;
  BalanceForceSolver balance_;
  PlanExchange exchange_;
  gait::GaitScheduler scheduler_;
  gait::FootholdPlanner footholds_;
  gait::HorizonSchedule horizon_;
  double mass_ = 0.0;
  Eigen::Matrix3d inertia_ = Eigen::Matrix3d::Identity();
  /// Whole-robot COM in the trunk frame at the standing pose; the MPC's body point.
  Eigen::Vector3d p_BCom_ = Eigen::Vector3d::Zero();
  std::array<Eigen::Vector3d, 4> nominal_foot_B_{};

  // Modes and the posture being interpolated
  ModeMachine modes_;
  bool have_time_ = false;
  double last_time_ = 0.0;
  model::JointVector posture_start_q_ = model::JointVector::Zero();
  model::JointVector posture_target_q_ = model::JointVector::Zero();

  // Shaped command (what the MPC and footholds track), heading frame.
  double shaped_vx_ = 0.0, shaped_vy_ = 0.0, shaped_yaw_rate_ = 0.0, shaped_height_ = 0.28;
  Eigen::Vector3d velocity_integral_ = Eigen::Vector3d::Zero();  // (vx, vy, yaw rate) correction
  double height_integral_ = 0.0;  // body height correction, m (mpc.height_integral_*)
  double step_height_ = 0.08;
  LocomotionCommand clamped_;
  bool took_command_ = false;

  // Per-tick kinematics and the legs' joint commands
  LegControl legs_;
  Eigen::Vector3d rpy_ = Eigen::Vector3d::Zero();

  // Swing
  std::array<gait::SwingSpec, 4> swing_{};

  // MPC
  PlanRequest request_;
  PlanResult plan_;       // in force
  PlanResult candidate_;  // sync solve target / external take target
  std::uint64_t request_seq_ = 0;
  std::uint64_t taken_seq_ = 0;  // external: newest result taken
  bool plan_is_fallback_ = false;
  double ground_z_ = 0.0;  // estimated ground height under the feet, m
  double next_mpc_time_ = 0.0;
  std::array<bool, 4> planned_stance_{};  // stance set the latest MPC request was built for
  ControllerStatus status_;
  ControllerOutput out_;
};

}  // namespace quadmpc::control
