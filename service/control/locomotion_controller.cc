#include "service/control/locomotion_controller.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "service/model/composite_inertia.h"
#include "service/model/leg_kinematics.h"
#include "service/mpc/reference_trajectory.h"

namespace quadmpc::control {

namespace {

constexpr int kLegs = 4;

// Minimum-jerk blend and its derivative.
void Smooth(double s, double* b, double* db) {
  s = std::clamp(s, 0.0, 1.0);
  *b = s * s * s * (10.0 - 15.0 * s + 6.0 * s * s);
  *db = 30.0 * s * s * (1.0 - s) * (1.0 - s);
}

double RateLimit(double current, double target, double max_step) {
  return current + std::clamp(target - current, -max_step, max_step);
}

// Damped least-squares J⁻¹ v.
ControllerSettings WithRobotFeet(ControllerSettings s, const model::RobotDescription& robot) {
  for (int i = 0; i < kLegs; ++i) {
    const model::LegDescription& leg = robot.leg(i);
    s.gait.foothold.nominal_foot_B[i] =
        Eigen::Vector3d(leg.p_BH.x(), leg.p_BH.y() + leg.hip_offset(), 0.0);
  }
  return s;
}

ControllerSettings Validated(const ControllerSettings& s, const model::RobotDescription& robot) {
  const std::vector<std::string> errors = s.ValidateForRobot(robot);
  if (!errors.empty()) {
    std::string all = "invalid controller settings:";
    for (const std::string& e : errors) all += "\n  " + e;
    throw std::invalid_argument(all);
  }
  return s;
}

}  // namespace

LocomotionController::LocomotionController(const model::RobotDescription& robot,
                                           const ControllerSettings& settings,
                                           std::unique_ptr<ForceSolver> solver,
                                           MpcExecution execution)
    : robot_(robot),
      settings_(WithRobotFeet(Validated(settings, robot), robot)),
      execution_(execution),
      solver_(std::move(solver)),
      exchange_(settings.mpc.horizon_steps),
      scheduler_(settings_.gait.scheduler, settings.mpc.horizon_steps),
      footholds_(settings_.gait.foothold),
      legs_(robot_, settings_.gains, mpc::MpcProblem{}.gravity) {
  if (!solver_) solver_ = std::make_unique<BalanceForceSolver>();
  for (int i = 0; i < kLegs; ++i) nominal_foot_B_[i] = settings_.gait.foothold.nominal_foot_B[i];
  mass_ = robot_.total_mass();
  const model::CompositeInertia ci =
      model::CompositeRigidBody(robot_, StandingPose(settings_.posture.stand_height));
  inertia_ = ci.I_Com_B * settings_.mpc.inertia_scale;
  p_BCom_ = ci.p_BCom;

  const MpcSettings& m = settings_.mpc;
  mpc::MpcProblem& p = request_.problem;
  p.Resize(m.horizon_steps);
  p.dt = m.dt;
  p.mass = mass_;
  p.inertia = inertia_;
  p.state_weight = m.state_weight;
  p.force_weight = m.force_weight;
  p.mu = m.mu;
  p.f_min = m.f_min;
  p.f_max = m.f_max;
  plan_.Resize(m.horizon_steps);
  candidate_.Resize(m.horizon_steps);
  scheduler_.PredictHorizon(m.dt, m.horizon_steps, &horizon_);  // sizes horizon_
  Reset();
}

void LocomotionController::Reset() {
  modes_.Reset();
  have_time_ = false;
  last_time_ = 0.0;
  shaped_vx_ = shaped_vy_ = shaped_yaw_rate_ = 0.0;
  velocity_integral_.setZero();
  height_integral_ = 0.0;
  shaped_height_ = settings_.posture.stand_height;
  step_height_ = settings_.gait.step_height;
  scheduler_.Reset(0.0, gait::MakeGaitPattern(gait::GaitType::kStand, settings_.gait.period[0]));
  plan_.steps = 0;
  plan_.seq = 0;
  plan_.info = ForceSolveInfo{};
  request_seq_ = 0;
  taken_seq_ = 0;
  next_mpc_time_ = 0.0;
  ground_z_ = 0.0;
  status_ = ControllerStatus{};
  status_.horizon_steps = settings_.mpc.horizon_steps;
  out_ = ControllerOutput{};
  out_.status = status_;
}

model::JointVector LocomotionController::SittingPose() const {
  model::JointVector q;
  for (int leg = 0; leg < kLegs; ++leg) {
    const bool right = leg == model::kFR || leg == model::kRR;
    q.segment<3>(3 * leg) = settings_.posture.sit_joint;
    if (right) q[3 * leg + model::kHip] = -q[3 * leg + model::kHip];
  }
  return q;
}

model::JointVector LocomotionController::StandingPose(double height) const {
  model::JointVector q;
  for (int i = 0; i < kLegs; ++i) {
    // Foot centres a radius above the ground, `height` below the trunk origin.
    const Eigen::Vector3d target(nominal_foot_B_[i].x(), nominal_foot_B_[i].y(),
                                 -(height - robot_.leg(i).foot_radius));
    model::LegJointVector q_leg;
    const model::IkStatus st =
        model::InverseKinematics(robot_, i, target, model::LegJointVector(0.0, 0.8, -1.6), &q_leg);
    // A target out of reach leaves q_leg at the nearest reachable pose: a fine stand pose.
    static_cast<void>(st);
    q.segment<3>(3 * i) = q_leg;
  }
  return q;
}

void LocomotionController::ComputeKinematics(const RobotStateSample& s) {
  legs_.Update(s);
  const Eigen::Matrix3d& R_WB = legs_.R_WB();
  rpy_.z() = std::atan2(R_WB(1, 0), R_WB(0, 0));
  rpy_.y() = std::asin(std::clamp(-R_WB(2, 0), -1.0, 1.0));
  rpy_.x() = std::atan2(R_WB(2, 1), R_WB(2, 2));
}

const ControllerOutput& LocomotionController::Step(const RobotStateSample& s,
                                                   const LocomotionCommand& command) {
  took_command_ = false;
  if (have_time_ && !(s.time > last_time_)) {
    ++status_.ignored_samples;
    FillStatus();
    return out_;
  }
  StateFault fault = CheckState(s, settings_.state_check, robot_);
  if (fault == StateFault::kNone) {
    ComputeKinematics(s);
    if (modes_.UprightExpected() && (std::abs(rpy_.x()) > settings_.state_check.max_tilt ||
                                     std::abs(rpy_.y()) > settings_.state_check.max_tilt)) {
      fault = StateFault::kTilt;
    }
  }
  if (fault != StateFault::kNone) {
    ++status_.fault_counts[static_cast<int>(fault)];
    status_.last_fault = fault;
    modes_.Fault(s.time);
    if (std::isfinite(s.time)) {
      last_time_ = std::max(last_time_, s.time);
      have_time_ = true;
    }
    DampCommand();
    FillStatus();
    return out_;
  }
  const double dt = have_time_ ? s.time - last_time_ : 0.0;
  last_time_ = s.time;
  have_time_ = true;

  status_.clamp_flags = ClampCommand(command, settings_, &clamped_);
  took_command_ = true;
  if (status_.clamp_flags != 0) ++status_.clamped_commands;

  StartPosture(s, modes_.Request(clamped_.mode, s.time));
  // A fault lasts as long as the damping it caused: once the controller leaves damp
  // (stands up again, goes passive), the fault is over.
  if (modes_.mode() != ControllerMode::kDamp) status_.last_fault = StateFault::kNone;
  out_.foot_force_W.fill(Eigen::Vector3d::Zero());
  switch (modes_.mode()) {
    case ControllerMode::kPassive:
      PassiveCommand();
      out_.joint.q_des = s.q;
      break;
    case ControllerMode::kDamp:
      DampCommand();
      break;
    case ControllerMode::kStandUp:
      PosturePhase(s, settings_.posture.stand_up_duration, true);
      if (modes_.TimeInMode(s.time) >= settings_.posture.stand_up_duration) {
        modes_.StandUpFinished(s.time);
        EnterLocomotion(s);
      }
      break;
    case ControllerMode::kLocomotion:
      ShapeCommand(s, dt, clamped_);
      LocomotionTick(s, clamped_);
      break;
    case ControllerMode::kSitDown:
      if (!modes_.sit_posture()) {
        ShapeCommand(s, dt, clamped_);
        LocomotionTick(s, clamped_);
        const double v = std::hypot(shaped_vx_, shaped_vy_);
        if (scheduler_.AllStance() && scheduler_.pattern().type == gait::GaitType::kStand &&
            v < 1e-3 && std::abs(shaped_yaw_rate_) < 1e-3) {
          modes_.SitStopped(s.time);
          StartPosture(s, PostureStart::kSitting);
        }
      } else {
        PosturePhase(s, settings_.posture.sit_down_duration, true);
        if (modes_.TimeInMode(s.time) >= settings_.posture.sit_down_duration) modes_.SitFinished();
      }
      break;
  }
  FillStatus();
  return out_;
}

const ControllerOutput& LocomotionController::Damp() {
  took_command_ = false;
  modes_.Fault(have_time_ ? last_time_ : std::numeric_limits<double>::quiet_NaN());
  DampCommand();
  FillStatus();
  return out_;
}

void LocomotionController::StartPosture(const RobotStateSample& s, PostureStart posture) {
  if (posture == PostureStart::kNone) return;
  posture_start_q_ = s.q;
  posture_target_q_ = posture == PostureStart::kStanding
                          ? StandingPose(settings_.posture.stand_height)
                          : SittingPose();
}

void LocomotionController::ShapeCommand(const RobotStateSample& s, double dt,
                                        const LocomotionCommand& cmd) {
  const LimitSettings& l = settings_.limits;
  const bool moving = modes_.mode() == ControllerMode::kLocomotion &&
                      cmd.mode == RequestedMode::kLocomotion && cmd.gait != gait::GaitType::kStand;
  const double vx = moving ? cmd.vx : 0.0;
  const double vy = moving ? cmd.vy : 0.0;
  const double wz = moving ? cmd.yaw_rate : 0.0;
  shaped_vx_ = RateLimit(shaped_vx_, vx, l.accel_max * dt);
  shaped_vy_ = RateLimit(shaped_vy_, vy, l.accel_max * dt);
  shaped_yaw_rate_ = RateLimit(shaped_yaw_rate_, wz, l.yaw_accel_max * dt);
  shaped_height_ = RateLimit(shaped_height_, cmd.height, l.height_rate_max * dt);
  step_height_ = cmd.step_height;
  UpdateHeightIntegral(s, dt, moving);
  // Integral of the velocity error, heading frame, only while walking.
  const MpcSettings& m = settings_.mpc;
  if (!moving || m.velocity_integral_gain <= 0.0) {
    velocity_integral_.setZero();
    return;
  }
  const double c = std::cos(rpy_.z()), sn = std::sin(rpy_.z());
  const Eigen::Vector3d measured(c * s.v_WB_W.x() + sn * s.v_WB_W.y(),
                                 -sn * s.v_WB_W.x() + c * s.v_WB_W.y(), s.w_WB_W.z());
  const Eigen::Vector3d error =
      Eigen::Vector3d(shaped_vx_, shaped_vy_, shaped_yaw_rate_) - measured;
  const Eigen::Vector3d limit(m.velocity_integral_limit, m.velocity_integral_limit,
                              m.yaw_rate_integral_limit);
  velocity_integral_ =
      (velocity_integral_ + m.velocity_integral_gain * dt * error).cwiseMax(-limit).cwiseMin(limit);
}

void LocomotionController::UpdateHeightIntegral(const RobotStateSample& s, double dt, bool moving) {
  const MpcSettings& m = settings_.mpc;
  if (!moving || m.height_integral_gain <= 0.0) {
    height_integral_ = 0.0;
    return;
  }
  const double error = shaped_height_ - (s.p_WB.z() - ground_z_);
  height_integral_ = std::clamp(height_integral_ + m.height_integral_gain * dt * error,
                                -m.height_integral_limit, m.height_integral_limit);
}

void LocomotionController::EnterLocomotion(const RobotStateSample& s) {
  scheduler_.Reset(s.time, gait::MakeGaitPattern(gait::GaitType::kStand, settings_.gait.period[0]));
  double ground = 0.0;
  for (int i = 0; i < kLegs; ++i) ground += legs_.foot_W(i).z() - robot_.leg(i).foot_radius;
  ground_z_ = ground / kLegs;
  shaped_vx_ = shaped_vy_ = shaped_yaw_rate_ = 0.0;
  velocity_integral_.setZero();
  height_integral_ = 0.0;
  shaped_height_ =
      std::clamp(s.p_WB.z() - ground_z_, settings_.limits.height_min, settings_.limits.height_max);
  plan_.steps = 0;
  plan_is_fallback_ = false;
  next_mpc_time_ = s.time;
}

void LocomotionController::PosturePhase(const RobotStateSample& s, double duration,
                                        bool feed_forward) {
  double b, db;
  Smooth(modes_.TimeInMode(s.time) / duration, &b, &db);
  JointCommand& j = out_.joint;
  j.q_des = posture_start_q_ + (posture_target_q_ - posture_start_q_) * b;
  j.qd_des = (posture_target_q_ - posture_start_q_) * (db / duration);
  const GainSettings& g = settings_.gains;
  for (int i = 0; i < kLegs; ++i) {
    j.kp.segment<3>(3 * i) = g.stand_kp;
    j.kd.segment<3>(3 * i) = g.stand_kd;
    out_.stance[i] = true;
    out_.foothold_W[i] = legs_.foot_W(i);
  }
  j.tau_ff.setZero();
  if (feed_forward) {
    // Carry the weight: standing up it grows with the blend, sitting down it fades.
    const bool standing_up = modes_.mode() == ControllerMode::kStandUp;
    const double share = (standing_up ? b : 1.0 - b) * mass_ * 9.81 / kLegs;
    for (int i = 0; i < kLegs; ++i) {
      const Eigen::Vector3d f_W(0.0, 0.0, share);
      j.tau_ff.segment<3>(3 * i) = legs_.ForceTorque(i, f_W);
      out_.foot_force_W[i] = f_W;
    }
    j.tau_ff = j.tau_ff.cwiseMax(-g.torque_limit).cwiseMin(g.torque_limit);
  }
}

void LocomotionController::LocomotionTick(const RobotStateSample& s, const LocomotionCommand& cmd) {
  // The gait: stand while stopping or when asked to stand, else the commanded one.
  gait::GaitType type = cmd.gait;
  double period = cmd.period;
  if (modes_.mode() != ControllerMode::kLocomotion || cmd.mode != RequestedMode::kLocomotion) {
    type = gait::GaitType::kStand;
    period = settings_.gait.period[0];
  }
  scheduler_.Request(
      gait::MakeGaitPattern(type, period, settings_.gait.duty[static_cast<int>(type)]));
  scheduler_.Update(s.time, s.contact, s.contact_age);

  // Ground height from the feet that are down.
  double ground = 0.0;
  int down = 0;
  for (int i = 0; i < kLegs; ++i) {
    if (scheduler_.leg(i).mode == gait::LegMode::kStance && s.contact[i]) {
      ground += legs_.foot_W(i).z() - robot_.leg(i).foot_radius;
      ++down;
    }
  }
  if (down > 0) ground_z_ += 0.02 * (ground / down - ground_z_);

  const gait::FootholdInput in = FootholdInputFor(s);

  const double stance_duration = scheduler_.pattern().stance_duration();
  for (int i = 0; i < kLegs; ++i) {
    const gait::LegState& leg = scheduler_.leg(i);
    if (leg.lifted_off) {
      swing_[i].p0_W = legs_.foot_W(i);
      swing_[i].liftoff_time = leg.liftoff_time;
      swing_[i].touchdown_time = leg.touchdown_time;
      swing_[i].apex_height = step_height_;
    }
    if (leg.mode == gait::LegMode::kSwing) {
      swing_[i].p1_W = footholds_.Plan(i, leg.touchdown_time - s.time, stance_duration, in);
    }
  }

  // A touchdown or liftoff re-plans at once: the plan in force was made for the old
  // stance set, and between MPC ticks a new stance leg would get no force (and the legs
  // left in stance would carry only their old share).
  bool stance_changed = false;
  for (int i = 0; i < kLegs; ++i) {
    stance_changed |= (scheduler_.leg(i).mode == gait::LegMode::kStance) != planned_stance_[i];
  }
  if (stance_changed) {
    next_mpc_time_ = s.time;
    ++status_.event_replans;
  }
  RunMpcIfDue(s);
  AdoptPlans(s);

  for (int i = 0; i < kLegs; ++i) {
    const bool stance = scheduler_.leg(i).mode == gait::LegMode::kStance;
    out_.stance[i] = stance;
    if (stance) {
      Eigen::Vector3d f_W = PlannedForce(i, s.time);
      f_W *= TouchdownForceShare(i, s.time, f_W.z());
      StanceLeg(i, s, f_W);
      out_.foothold_W[i] = legs_.foot_W(i);
    } else {
      SwingLeg(i, s);
      out_.foothold_W[i] = swing_[i].p1_W;
    }
  }
}

gait::FootholdInput LocomotionController::FootholdInputFor(const RobotStateSample& s) const {
  gait::FootholdInput in;
  in.p_WB = s.p_WB;
  in.yaw = rpy_.z();
  in.v_WB_W = s.v_WB_W;
  const double c = std::cos(rpy_.z()), sn = std::sin(rpy_.z());
  in.v_cmd_W = Eigen::Vector2d(c * shaped_vx_ - sn * shaped_vy_, sn * shaped_vx_ + c * shaped_vy_);
  in.yaw_rate_cmd = shaped_yaw_rate_;
  in.height = shaped_height_;
  in.ground_z = ground_z_ + robot_.leg(0).foot_radius;
  return in;
}

double LocomotionController::TouchdownForceShare(int leg, double t, double planned_fz) const {
  const double ramp = settings_.gains.touchdown_force_ramp;
  if (!(ramp > 0.0) || !(planned_fz > 0.0)) return 1.0;
  const double share = std::clamp((t - scheduler_.leg(leg).stance_start_time) / ramp, 0.0, 1.0);
  // Never below the MPC's least normal force: a stance foot always pushes.
  return std::max(share, std::min(1.0, settings_.mpc.f_min / planned_fz));
}

Eigen::Vector3d LocomotionController::PlannedForce(int leg, double t) const {
  const int row = plan_.RowAt(t);
  if (row < 0) return Eigen::Vector3d::Zero();
  // A leg the plan still has in swing at this row (it touched down early, or the re-plan
  // is not in yet) takes the force planned for its touchdown: the first row with force.
  for (int k = row; k < plan_.steps; ++k) {
    const Eigen::Vector3d f = plan_.forces.row(k).segment<3>(3 * leg).transpose();
    if (f.z() > 0.0) return f;
  }
  return Eigen::Vector3d::Zero();
}

void LocomotionController::BuildProblem(const RobotStateSample& s, bool new_request) {
  mpc::MpcProblem& p = request_.problem;
  const int n = settings_.mpc.horizon_steps;
  p.x0.segment<3>(mpc::kOrientation) = rpy_;
  // The single rigid body is the whole robot: its point is the composite COM, not the
  // trunk origin (≈ 1 cm apart on the A1; the difference is a constant pitch torque).
  const Eigen::Vector3d c_W = legs_.R_WB() * p_BCom_;
  p.x0.segment<3>(mpc::kPosition) = s.p_WB + c_W;
  p.x0.segment<3>(mpc::kAngularVelocity) = s.w_WB_W;
  p.x0.segment<3>(mpc::kLinearVelocity) = s.v_WB_W + s.w_WB_W.cross(c_W);
  mpc::MotionCommand mc;
  // Command plus the integral correction. The operator limits bound the command (clamped
  // already), not the correction (bounded by its own mpc.*_integral_limit): clamping the
  // sum stopped the tracking short at the speed limit.
  mc.vx = shaped_vx_ + velocity_integral_.x();
  mc.vy = shaped_vy_ + velocity_integral_.y();
  mc.yaw_rate = shaped_yaw_rate_ + velocity_integral_.z();
  // COM height of a level trunk, plus the integral correction of a steady sag.
  mc.body_height = ground_z_ + shaped_height_ + height_integral_ + p_BCom_.z();
  mc.blend_accel = settings_.mpc.reference_blend_accel;
  mpc::GenerateReference(p.x0, mc, p.dt, n, &p.x_ref);

  scheduler_.PredictHorizon(p.dt, n, &horizon_);
  for (int k = 0; k < n; ++k) {
    for (int i = 0; i < kLegs; ++i) p.contact(k, i) = horizon_.contact(k, i);
  }
  const gait::FootholdInput in = FootholdInputFor(s);
  footholds_.PredictFootholds(horizon_, legs_.feet_W(), in, &p.foot_positions);
  if (new_request) {
    request_.seq = ++request_seq_;
    request_.time = s.time;
    for (int i = 0; i < kLegs; ++i)
      planned_stance_[i] = scheduler_.leg(i).mode == gait::LegMode::kStance;
  }
}

void LocomotionController::RunMpcIfDue(const RobotStateSample& s) {
  if (s.time + 1e-9 < next_mpc_time_) return;
  const double dt_mpc = settings_.mpc.dt;
  while (next_mpc_time_ <= s.time + 1e-9) next_mpc_time_ += dt_mpc;
  BuildProblem(s, true);
  if (execution_ == MpcExecution::kSynchronous) {
    SolvePlan(*solver_, request_, &candidate_);
    ++status_.mpc_solves;
    Adopt(&candidate_);
  } else if (!exchange_.TryPostRequest(request_)) {
    ++status_.mpc_requests_dropped;
  }
}

void LocomotionController::Adopt(PlanResult* candidate) {
  status_.mpc_status = candidate->info.status;
  status_.mpc_solve_time_s = candidate->info.solve_time_s;
  status_.mpc_iterations = candidate->info.iterations;
  status_.qp_ran = candidate->info.qp_ran;
  status_.qp_status = candidate->info.qp_status;
  if (IsUsable(candidate->info.status) && candidate->steps > 0) {
    std::swap(plan_, *candidate);  // moves the buffers, no allocation
    plan_is_fallback_ = false;
  } else {
    ++status_.mpc_failures;
  }
}

void LocomotionController::AdoptPlans(const RobotStateSample& s) {
  if (execution_ == MpcExecution::kExternal && exchange_.TryTakeResult(taken_seq_, &candidate_)) {
    taken_seq_ = candidate_.seq;
    ++status_.mpc_solves;
    Adopt(&candidate_);
  }
  const double max_age = settings_.mpc.max_plan_age_periods * settings_.mpc.dt;
  const double age = s.time - plan_.start_time;
  if (plan_.steps == 0 || age > max_age || (plan_is_fallback_ && age >= settings_.mpc.dt - 1e-9)) {
    // No plan, or too old to trust even shifted: balance the body on the spot.
    BuildProblem(s, false);
    PlanRequest& r = request_;
    const double saved_time = r.time;
    const std::uint64_t saved_seq = r.seq;
    r.time = s.time;
    r.seq = 0;
    SolvePlan(balance_, r, &plan_);
    r.time = saved_time;
    r.seq = saved_seq;
    plan_is_fallback_ = true;
    ++status_.fallback_plans;
  }
  status_.using_fallback = plan_is_fallback_;
  if (plan_is_fallback_) ++status_.fallback_ticks;
  status_.plan_age_s = s.time - plan_.start_time;
}

void LocomotionController::StanceLeg(int i, const RobotStateSample& s, const Eigen::Vector3d& f_W) {
  legs_.Stance(i, s, f_W, &out_.joint);
  out_.foot_force_W[i] = f_W;
}

void LocomotionController::SwingLeg(int i, const RobotStateSample& s) {
  const gait::SwingPoint pt = gait::EvaluateSwing(swing_[i], settings_.gait.swing, s.time);
  if (legs_.Swing(i, s, pt, &out_.joint) != model::IkStatus::kOk) ++status_.ik_failures;
  out_.foot_force_W[i].setZero();
}

void LocomotionController::PassiveCommand() {
  out_.joint = JointCommand{};
  for (int i = 0; i < kLegs; ++i) {
    out_.stance[i] = false;
    out_.foothold_W[i] = legs_.foot_W(i);
    out_.foot_force_W[i].setZero();
  }
}

void LocomotionController::DampCommand() {
  out_.joint = JointCommand{};
  out_.joint.kd.setConstant(settings_.gains.damp_kd);
  for (int i = 0; i < kLegs; ++i) {
    out_.stance[i] = false;
    out_.foot_force_W[i].setZero();
  }
}

void LocomotionController::FillStatus() {
  status_.mode = modes_.mode();
  status_.gait = scheduler_.pattern().type;
  status_.phase = scheduler_.phase();
  for (int i = 0; i < kLegs; ++i) {
    const gait::LegState& leg = scheduler_.leg(i);
    status_.leg_mode[i] = leg.mode;
    status_.swing_progress[i] = scheduler_.SwingProgress(i);
    status_.early_touchdown[i] = leg.early_touchdown;
    status_.late[i] = leg.mode == gait::LegMode::kLate;
  }
  status_.contact_counters = scheduler_.counters();
  status_.horizon_steps = settings_.mpc.horizon_steps;
  status_.ground_z = ground_z_;
  out_.status = status_;
}

}  // namespace quadmpc::control
