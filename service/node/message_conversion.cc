#include "service/node/message_conversion.h"

#include <algorithm>
#include <cmath>

namespace quadmpc::node {
namespace {

template <std::size_t N, class Vec>
void CopyArray(const std::array<double, N>& in, Vec* out) {
  for (std::size_t i = 0; i < N; ++i) (*out)[static_cast<int>(i)] = in[i];
}

}  // namespace

void ToCore(const msg::SensorState& in, estimation::SensorSample* out) {
  out->seq = in.seq();
  out->time = in.stamp();
  const auto& q = in.imu_orientation();
  out->imu_orientation = Eigen::Quaterniond(q[0], q[1], q[2], q[3]);
  CopyArray(in.imu_gyro(), &out->imu_gyro);
  CopyArray(in.imu_accel(), &out->imu_accel);
  CopyArray(in.q(), &out->q);
  CopyArray(in.qd(), &out->qd);
  CopyArray(in.tau_est(), &out->tau);
  out->foot_force_raw = in.foot_force_raw();
}

namespace {

control::RequestedMode ToCore(msg::Mode mode) {
  switch (mode) {
    case msg::MODE_PASSIVE:
      return control::RequestedMode::kPassive;
    case msg::MODE_STAND:
      return control::RequestedMode::kStand;
    case msg::MODE_LOCOMOTION:
      return control::RequestedMode::kLocomotion;
    case msg::MODE_SIT:
      return control::RequestedMode::kSit;
    case msg::MODE_DAMP:
      return control::RequestedMode::kDamp;
  }
  return control::RequestedMode::kDamp;
}

gait::GaitType ToCore(msg::Gait gait) {
  switch (gait) {
    case msg::GAIT_STAND:
      return gait::GaitType::kStand;
    case msg::GAIT_TROT:
      return gait::GaitType::kTrot;
    case msg::GAIT_WALK:
      return gait::GaitType::kWalk;
    case msg::GAIT_PACE:
      return gait::GaitType::kPace;
    case msg::GAIT_BOUND:
      return gait::GaitType::kBound;
    case msg::GAIT_PRONK:
      return gait::GaitType::kPronk;
    case msg::GAIT_GALLOP:
      return gait::GaitType::kGallop;
  }
  return gait::GaitType::kStand;
}

msg::Gait ToMessage(gait::GaitType gait) {
  switch (gait) {
    case gait::GaitType::kStand:
      return msg::GAIT_STAND;
    case gait::GaitType::kTrot:
      return msg::GAIT_TROT;
    case gait::GaitType::kWalk:
      return msg::GAIT_WALK;
    case gait::GaitType::kPace:
      return msg::GAIT_PACE;
    case gait::GaitType::kBound:
      return msg::GAIT_BOUND;
    case gait::GaitType::kPronk:
      return msg::GAIT_PRONK;
    case gait::GaitType::kGallop:
      return msg::GAIT_GALLOP;
  }
  return msg::GAIT_STAND;
}

msg::ControllerState ToMessage(const control::ControllerStatus& status) {
  switch (status.mode) {
    case control::ControllerMode::kPassive:
      return msg::STATE_PASSIVE;
    case control::ControllerMode::kStandUp:
      return msg::STATE_STANDING_UP;
    case control::ControllerMode::kLocomotion:
      return status.gait == gait::GaitType::kStand ? msg::STATE_STANDING : msg::STATE_LOCOMOTION;
    case control::ControllerMode::kSitDown:
      return msg::STATE_SITTING_DOWN;
    case control::ControllerMode::kDamp:
      return status.last_fault == control::StateFault::kNone ? msg::STATE_DAMP : msg::STATE_FAULT;
  }
  return msg::STATE_FAULT;
}

msg::MpcStatus ToMessage(control::PlanStatus status) {
  switch (status) {
    case control::PlanStatus::kNone:
      return msg::MPC_NOT_RUN;
    case control::PlanStatus::kSolved:
      return msg::MPC_SOLVED;
    case control::PlanStatus::kSolvedInaccurate:
      return msg::MPC_INACCURATE;
    case control::PlanStatus::kFailed:
      return msg::MPC_FAILED;
    case control::PlanStatus::kInvalidInput:
      return msg::MPC_INVALID_PROBLEM;
    case control::PlanStatus::kNonFiniteInput:
      return msg::MPC_NON_FINITE_INPUT;
    case control::PlanStatus::kNonFiniteOutput:
      return msg::MPC_NON_FINITE_OUTPUT;
  }
  return msg::MPC_FAILED;
}

// The QP's own outcome; a solved QP whose plan was not usable broke the constraints (or
// returned non-finite forces, which the MPC status says).
msg::QpStatus ToMessage(bool qp_ran, qp::SolveStatus status, control::PlanStatus plan) {
  if (!qp_ran) return msg::QP_NOT_RUN;
  if (qp::IsSolved(status) && !control::IsUsable(plan) &&
      plan != control::PlanStatus::kNonFiniteOutput) {
    return msg::QP_CONSTRAINTS_VIOLATED;
  }
  switch (status) {
    case qp::SolveStatus::kSolved:
      return msg::QP_SOLVED;
    case qp::SolveStatus::kSolvedInaccurate:
      return msg::QP_SOLVED_INACCURATE;
    case qp::SolveStatus::kMaxIterations:
      return msg::QP_MAX_ITERATIONS;
    case qp::SolveStatus::kPrimalInfeasible:
      return msg::QP_PRIMAL_INFEASIBLE;
    case qp::SolveStatus::kDualInfeasible:
      return msg::QP_DUAL_INFEASIBLE;
    case qp::SolveStatus::kNonFiniteInput:
      return msg::QP_NON_FINITE_INPUT;
    case qp::SolveStatus::kNonFiniteSolution:
      return msg::QP_NON_FINITE_SOLUTION;
    case qp::SolveStatus::kInvalidInput:
      return msg::QP_INVALID_INPUT;
    case qp::SolveStatus::kUnsupported:
      return msg::QP_UNSUPPORTED;
  }
  return msg::QP_INVALID_INPUT;
}

msg::Fault ToMessage(control::StateFault fault) {
  switch (fault) {
    case control::StateFault::kNone:
    case control::StateFault::kTimeNotIncreasing:
      return msg::FAULT_NONE;
    case control::StateFault::kTilt:
      return msg::FAULT_FALLEN;
    case control::StateFault::kNonFinite:
    case control::StateFault::kBadQuaternion:
    case control::StateFault::kJointOutOfRange:
    case control::StateFault::kJointSpeed:
    case control::StateFault::kBaseSpeed:
      return msg::FAULT_INVALID_STATE;
  }
  return msg::FAULT_INVALID_STATE;
}

msg::StateRejection ToMessage(control::Rejection r) {
  switch (r) {
    case control::Rejection::kNone:
      return msg::REJECT_NONE;
    case control::Rejection::kNonFinite:
      return msg::REJECT_NON_FINITE;
    case control::Rejection::kBadQuaternion:
      return msg::REJECT_BAD_QUATERNION;
    case control::Rejection::kJointOutOfRange:
      return msg::REJECT_JOINT_RANGE;
    case control::Rejection::kJointSpeed:
      return msg::REJECT_JOINT_SPEED;
    case control::Rejection::kBaseSpeed:
      return msg::REJECT_BASE_SPEED;
    case control::Rejection::kPosition:
      return msg::REJECT_POSITION;
    case control::Rejection::kTorque:
      return msg::REJECT_TORQUE;
    case control::Rejection::kFootForce:
      return msg::REJECT_FOOT_FORCE;
    case control::Rejection::kImu:
      return msg::REJECT_IMU;
    case control::Rejection::kTimeBackwards:
      return msg::REJECT_TIME_BACKWARDS;
    case control::Rejection::kTimeJump:
      return msg::REJECT_TIME_JUMP;
    case control::Rejection::kSeqJump:
      return msg::REJECT_SEQ_JUMP;
    case control::Rejection::kStuckSensor:
      return msg::REJECT_STUCK_SENSOR;
  }
  return msg::REJECT_NON_FINITE;
}

msg::EstimatorHealth ToMessage(estimation::Health h) {
  switch (h) {
    case estimation::Health::kOff:
      return msg::ESTIMATOR_OFF;
    case estimation::Health::kConverging:
      return msg::ESTIMATOR_CONVERGING;
    case estimation::Health::kOk:
      return msg::ESTIMATOR_OK;
    case estimation::Health::kDiverged:
      return msg::ESTIMATOR_DIVERGED;
  }
  return msg::ESTIMATOR_DIVERGED;
}

std::uint32_t Saturate(std::int64_t v) {
  return v < 0 ? 0u : v > 0xffffffffLL ? 0xffffffffu : static_cast<std::uint32_t>(v);
}

/// The estimation fields: the state stepped on and what the estimator says of itself.
void ToMessage(const control::RobotStateSample& state, const estimation::EstimatorReport& est,
               msg::ControllerStatus* status) {
  status->estimation_source(est.from_sensors ? msg::ESTIMATION_SENSORS
                                             : msg::ESTIMATION_GROUND_TRUTH);
  status->estimator_health(ToMessage(est.health));
  for (int k = 0; k < 3; ++k) {
    status->estimated_position()[k] = state.p_WB[k];
    status->estimated_velocity()[k] = state.v_WB_W[k];
  }
  status->estimated_orientation() = {state.q_WB.w(), state.q_WB.x(), state.q_WB.y(),
                                     state.q_WB.z()};
  for (int leg = 0; leg < 4; ++leg) {
    status->contact_believed()[leg] = est.from_sensors ? est.contact[leg] : state.contact[leg];
  }
  status->innovation_position(est.innovation_position);
  status->innovation_velocity(est.innovation_velocity);
  status->estimator_resets(Saturate(est.resets));
}

/// The authority fields (AuthorityReport).
void ToMessage(const AuthorityReport& a, msg::ControllerStatus* status) {
  status->authority_held(a.held);
  status->authority_source(node::ToMessage(a.source));
  status->authority_id(a.id);
  status->authority_changes(Saturate(static_cast<std::int64_t>(a.changes)));
  status->commands_ignored(Saturate(static_cast<std::int64_t>(a.ignored)));
  status->lease_expired(a.lease_expired);
  status->lease_expirations(Saturate(static_cast<std::int64_t>(a.lease_expirations)));
  status->estop_latched(a.estop_latched);
  status->estops_engaged(Saturate(static_cast<std::int64_t>(a.estops_engaged)));
  status->estops_cleared(Saturate(static_cast<std::int64_t>(a.estops_cleared)));
}

}  // namespace

control::SourceKind ToCore(msg::CommandSource source) {
  switch (source) {
    case msg::SOURCE_OTHER:
      return control::SourceKind::kOther;
    case msg::SOURCE_MISSION:
      return control::SourceKind::kMission;
    case msg::SOURCE_TELEOP:
      return control::SourceKind::kTeleop;
  }
  return control::SourceKind::kOther;
}

msg::CommandSource ToMessage(control::SourceKind kind) {
  switch (kind) {
    case control::SourceKind::kOther:
      return msg::SOURCE_OTHER;
    case control::SourceKind::kMission:
      return msg::SOURCE_MISSION;
    case control::SourceKind::kTeleop:
      return msg::SOURCE_TELEOP;
  }
  return msg::SOURCE_OTHER;
}

void ToCore(const msg::RobotState& in, control::RobotStateSample* out) {
  out->seq = in.seq();
  out->time = in.stamp();
  CopyArray(in.position(), &out->p_WB);
  const auto& q = in.orientation();
  out->q_WB = Eigen::Quaterniond(q[0], q[1], q[2], q[3]);  // w, x, y, z
  CopyArray(in.linear_velocity(), &out->v_WB_W);
  CopyArray(in.angular_velocity_world(), &out->w_WB_W);
  CopyArray(in.q(), &out->q);
  CopyArray(in.qd(), &out->qd);
  for (int leg = 0; leg < 4; ++leg) out->contact[leg] = in.foot_contact()[leg];
  out->contact_age = 0.0;  // the simulator's contacts are of now
  CopyArray(in.angular_velocity_body(), &out->w_WB_B);
  CopyArray(in.tau(), &out->tau);
  for (int leg = 0; leg < 4; ++leg) out->foot_force[leg] = in.foot_normal_force()[leg];
  CopyArray(in.imu_gyro(), &out->imu_gyro);
  CopyArray(in.imu_accel(), &out->imu_accel);
}

void ToCore(const msg::GaitCommand& in, double default_height, control::LocomotionCommand* out) {
  out->mode = ToCore(in.mode());
  out->gait = ToCore(in.gait());
  out->vx = in.vx();
  out->vy = in.vy();
  out->yaw_rate = in.yaw_rate();
  out->height = in.body_height() > 0.0 ? in.body_height() : default_height;
  out->step_height = in.step_height();
  out->period = in.gait_period();
}

void ToMessage(const control::ControllerOutput& out, std::uint64_t seq, std::uint64_t state_seq,
               double stamp, msg::JointCommand* joint, msg::FootForces* forces) {
  joint->seq(seq);
  joint->state_seq(state_seq);
  joint->stamp(stamp);
  for (int j = 0; j < 12; ++j) {
    joint->tau_ff()[j] = out.joint.tau_ff[j];
    joint->q_des()[j] = out.joint.q_des[j];
    joint->qd_des()[j] = out.joint.qd_des[j];
    joint->kp()[j] = out.joint.kp[j];
    joint->kd()[j] = out.joint.kd[j];
  }
  forces->seq(seq);
  forces->state_seq(state_seq);
  forces->stamp(stamp);
  for (int leg = 0; leg < 4; ++leg) {
    forces->stance()[leg] = out.stance[leg];
    for (int k = 0; k < 3; ++k) {
      forces->force()[leg][k] = out.foot_force_W[leg][k];
      forces->foothold()[leg][k] = out.foothold_W[leg][k];
    }
  }
}

void ToMessage(const control::ControllerOutput& out, const control::LocomotionCommand& applied,
               const control::RobotStateSample& state, const estimation::EstimatorReport& estimator,
               msg::Mode commanded_mode, const NodeCounters& counters, std::uint64_t seq,
               std::uint64_t state_seq, double stamp, msg::ControllerStatus* status) {
  const control::ControllerStatus& s = out.status;
  status->seq(seq);
  status->state_seq(state_seq);
  status->stamp(stamp);
  status->state(counters.stale ? msg::STATE_DAMP : ToMessage(s));
  status->mode(commanded_mode);
  status->gait(ToMessage(s.gait));
  status->phase(s.phase);
  for (int leg = 0; leg < 4; ++leg) {
    status->stance()[leg] = out.stance[leg];
    status->early_contact()[leg] = s.early_touchdown[leg];
    status->late_contact()[leg] = s.late[leg];
  }
  status->vx(applied.vx);
  status->vy(applied.vy);
  status->yaw_rate(applied.yaw_rate);
  status->body_height(applied.height);
  status->step_height(applied.step_height);
  status->command_clamped(counters.command_clamped);

  // Measured motion in the heading frame (world rotated by the trunk's yaw).
  const Eigen::Matrix3d R_WB = state.q_WB.normalized().toRotationMatrix();
  const double yaw = std::atan2(R_WB(1, 0), R_WB(0, 0));
  const double c = std::cos(yaw), sn = std::sin(yaw);
  status->measured_vx(c * state.v_WB_W.x() + sn * state.v_WB_W.y());
  status->measured_vy(-sn * state.v_WB_W.x() + c * state.v_WB_W.y());
  status->measured_yaw_rate(state.w_WB_W.z());
  status->measured_height(state.p_WB.z() - s.ground_z);  // above the estimated ground

  status->mpc_status(ToMessage(s.mpc_status));
  status->mpc_solve_time(s.mpc_solve_time_s);
  status->mpc_iterations(Saturate(s.mpc_iterations));
  status->horizon_steps(Saturate(s.horizon_steps));
  status->mpc_dt(0.0);
  status->mpc_solves(static_cast<std::uint64_t>(std::max<std::int64_t>(s.mpc_solves, 0)));
  status->qp_status(ToMessage(s.qp_ran, s.qp_status, s.mpc_status));
  status->ik_failures(Saturate(s.ik_failures));

  // The current fault: the input's first, then the controller's own.
  msg::Fault fault = ToMessage(s.last_fault);
  if (counters.refusing) fault = msg::FAULT_COMMANDS_REFUSED;
  if (counters.estimator_diverged) fault = msg::FAULT_ESTIMATOR;
  if (counters.rejection != control::Rejection::kNone) fault = msg::FAULT_INVALID_STATE;
  if (counters.stale) fault = msg::FAULT_STALE_STATE;
  status->fault(fault);
  std::int64_t rejected = 0;
  for (int f = 0; f < control::kNumStateFaults; ++f) {
    const auto fault = static_cast<control::StateFault>(f);
    if (fault != control::StateFault::kNone && fault != control::StateFault::kTimeNotIncreasing) {
      rejected += s.fault_counts[f];
    }
  }
  status->rejected_states(Saturate(rejected + static_cast<std::int64_t>(counters.rejected_states)));
  status->stale_state_events(counters.stale_state_events);
  status->clamped_commands(counters.clamped_commands);
  status->mpc_failures(Saturate(s.mpc_failures));
  status->mpc_late(counters.mpc_late + Saturate(s.mpc_requests_dropped));
  std::int64_t early = 0, late = 0;
  for (int leg = 0; leg < 4; ++leg) {
    early += s.contact_counters.early[leg];
    late += s.contact_counters.late[leg];
  }
  status->early_contacts(Saturate(early));
  status->late_contacts(Saturate(late));
  status->rejection(ToMessage(counters.rejection));
  static_assert(control::kNumRejections == msg::kNumStateRejections);
  for (int r = 0; r < control::kNumRejections; ++r) {
    status->rejections()[r] = Saturate(static_cast<std::int64_t>(counters.rejections[r]));
  }
  status->commands_refused(counters.commands_refused);
  status->commands_rejected(counters.commands_rejected);
  ToMessage(counters.authority, status);
  ToMessage(state, estimator, status);
}

}  // namespace quadmpc::node
