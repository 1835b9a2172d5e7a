#include "service/control/state_gate.h"

#include <cmath>

namespace quadmpc::control {

std::string_view ToString(Rejection rejection) {
  switch (rejection) {
    case Rejection::kNone:
      return "none";
    case Rejection::kNonFinite:
      return "non_finite";
    case Rejection::kBadQuaternion:
      return "bad_quaternion";
    case Rejection::kJointOutOfRange:
      return "joint_out_of_range";
    case Rejection::kJointSpeed:
      return "joint_speed";
    case Rejection::kBaseSpeed:
      return "base_speed";
    case Rejection::kPosition:
      return "position";
    case Rejection::kTorque:
      return "torque";
    case Rejection::kFootForce:
      return "foot_force";
    case Rejection::kStuckSensor:
      return "stuck_sensor";
    case Rejection::kImu:
      return "imu";
    case Rejection::kTimeBackwards:
      return "time_backwards";
    case Rejection::kTimeJump:
      return "time_jump";
    case Rejection::kSeqJump:
      return "seq_jump";
  }
  return "unknown";
}

StateGate::StateGate(const StateGateSettings& settings, const StateCheckSettings& check,
                     const model::RobotDescription& robot)
    : settings_(settings), check_(check), robot_(robot) {}

Rejection StateGate::Plausibility(const RobotStateSample& s) const {
  const bool finite = std::isfinite(s.time) && s.w_WB_B.allFinite() && s.tau.allFinite() &&
                      std::isfinite(s.foot_force[0]) && std::isfinite(s.foot_force[1]) &&
                      std::isfinite(s.foot_force[2]) && std::isfinite(s.foot_force[3]) &&
                      s.imu_gyro.allFinite() && s.imu_accel.allFinite();
  if (!finite) return Rejection::kNonFinite;
  switch (CheckState(s, check_, robot_)) {
    case StateFault::kNone:
      break;
    case StateFault::kBadQuaternion:
      return Rejection::kBadQuaternion;
    case StateFault::kJointOutOfRange:
      return Rejection::kJointOutOfRange;
    case StateFault::kJointSpeed:
      return Rejection::kJointSpeed;
    case StateFault::kBaseSpeed:
      return Rejection::kBaseSpeed;
    default:
      return Rejection::kNonFinite;
  }
  const StateGateSettings& g = settings_;
  if (std::abs(s.p_WB.x()) > g.max_horizontal_position ||
      std::abs(s.p_WB.y()) > g.max_horizontal_position || s.p_WB.z() < g.min_height ||
      s.p_WB.z() > g.max_height) {
    return Rejection::kPosition;
  }
  if (s.tau.cwiseAbs().maxCoeff() > g.max_torque) return Rejection::kTorque;
  for (double f : s.foot_force) {
    if (f < g.min_foot_force || f > g.max_foot_force) return Rejection::kFootForce;
  }
  if (s.imu_gyro.norm() > g.max_gyro || s.w_WB_B.norm() > g.max_gyro ||
      s.imu_accel.norm() > g.max_accel) {
    return Rejection::kImu;
  }
  return Rejection::kNone;
}

Rejection StateGate::Ordering(const RobotStateSample& s) const {
  if (!have_anchor_) return Rejection::kNone;
  if (!(s.time > last_time_)) return Rejection::kTimeBackwards;
  if (s.time - last_time_ > settings_.max_time_jump) return Rejection::kTimeJump;
  if (s.seq <= last_seq_ || s.seq - last_seq_ > settings_.max_seq_jump) return Rejection::kSeqJump;
  return Rejection::kNone;
}

bool StateGate::ContinuesCandidate(const RobotStateSample& s) const {
  return have_candidate_ && s.seq == candidate_seq_ + 1 && s.time > candidate_time_ &&
         s.time - candidate_time_ <= settings_.max_time_jump;
}

bool StateGate::ImuStuck(const RobotStateSample& s) {
  const bool same =
      s.imu_gyro == last_gyro_ && s.imu_accel == last_accel_ && s.q_WB.coeffs() == last_q_.coeffs();
  imu_repeats_ = same ? imu_repeats_ + 1 : 0;
  last_gyro_ = s.imu_gyro;
  last_accel_ = s.imu_accel;
  last_q_ = s.q_WB;
  return settings_.stuck_imu_samples > 0 && imu_repeats_ >= settings_.stuck_imu_samples;
}

StateGate::Verdict StateGate::Check(const RobotStateSample& s) {
  Rejection why = Plausibility(s);
  if (ImuStuck(s) && why == Rejection::kNone) why = Rejection::kStuckSensor;
  const bool plausible = why == Rejection::kNone;
  if (plausible) why = Ordering(s);
  if (why != Rejection::kNone && plausible && ContinuesCandidate(s)) why = Rejection::kNone;
  have_candidate_ = plausible && why != Rejection::kNone;
  if (have_candidate_) {
    candidate_time_ = s.time;
    candidate_seq_ = s.seq;
  }
  current_ = why;
  if (why == Rejection::kNone) {
    have_anchor_ = true;
    last_time_ = s.time;
    last_seq_ = s.seq;
    held_ = 0;
    return Verdict::kAccept;
  }
  ++counts_[static_cast<int>(why)];
  ++total_;
  ++held_;
  return held_ >= settings_.max_held_samples ? Verdict::kDamp : Verdict::kHold;
}

}  // namespace quadmpc::control
