#include "bridge/node/messages.h"

#include "robot/joint_map.h"

namespace quadmpc::bridge {
namespace {

template <class To, class From>
void Copy(const From& from, To& to) {
  for (std::size_t i = 0; i < to.size(); ++i) to[i] = from[i];
}

}  // namespace

void ToSensorState(const RobotSensors& s, const SensorHeader& h, msg::SensorState* out) {
  out->seq(h.seq);
  out->stamp(h.stamp);
  out->sim_session(h.session);
  Copy(s.imu_orientation, out->imu_orientation());
  Copy(s.imu_gyro, out->imu_gyro());
  Copy(s.imu_accel, out->imu_accel());
  Copy(s.q, out->q());
  Copy(s.qd, out->qd());
  Copy(s.tau_est, out->tau_est());
  Copy(s.foot_force_raw, out->foot_force_raw());
  out->missed_commands(0);
  out->rejected_commands(h.rejected_commands);
  out->watchdog_trips(h.stale_trips);
}

void FromJointCommand(const msg::JointCommand& in, JointTargets* out) {
  Copy(in.tau_ff(), out->tau_ff);
  Copy(in.q_des(), out->q_des);
  Copy(in.qd_des(), out->qd_des);
  Copy(in.kp(), out->kp);
  Copy(in.kd(), out->kd);
}

void FromUnitreeLowState(const unitree_go::msg::dds_::LowState_& in, RobotSensors* out) {
  Copy(in.imu_state().quaternion(), out->imu_orientation);
  Copy(in.imu_state().gyroscope(), out->imu_gyro);
  Copy(in.imu_state().accelerometer(), out->imu_accel);
  for (int j = 0; j < kNumJoints; ++j) {
    const auto& motor = in.motor_state()[robot::MotorOfJoint(robot::RobotModel::kGo2, j)];
    out->q[j] = motor.q();
    out->qd[j] = motor.dq();
    out->tau_est[j] = motor.tau_est();
  }
  Copy(in.foot_force(), out->foot_force_raw);
}

msg::BridgeMode ToBridgeMode(SafetyMode mode) {
  switch (mode) {
    case SafetyMode::kWaiting:
      return msg::BRIDGE_WAITING;
    case SafetyMode::kSoftStart:
      return msg::BRIDGE_SOFT_START;
    case SafetyMode::kActive:
      return msg::BRIDGE_ACTIVE;
    case SafetyMode::kStale:
      return msg::BRIDGE_STALE;
    case SafetyMode::kEStop:
      return msg::BRIDGE_ESTOP;
  }
  return msg::BRIDGE_WAITING;
}

void FillSafetyStatus(const SafetyLayer& safety, msg::BridgeStatus* out) {
  const SafetyCounters& c = safety.counters();
  out->mode(ToBridgeMode(safety.mode()));
  out->soft_start_fraction(safety.soft_start_fraction());
  out->commands_received(c.commands_received);
  out->commands_rejected(c.commands_rejected);
  out->commands_clamped(c.commands_clamped);
  out->position_clamps(c.position_clamps);
  out->torque_clamps(c.torque_clamps);
  out->velocity_clamps(c.velocity_clamps);
  out->gain_clamps(c.gain_clamps);
  out->stale_trips(c.stale_trips);
  out->estop_engagements(c.estop_engagements);
  out->soft_starts(c.soft_starts);
}

}  // namespace quadmpc::bridge
