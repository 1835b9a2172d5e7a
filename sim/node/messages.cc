#include "sim/node/messages.h"

namespace quadmpc::sim {
namespace {

template <class Array, class Vector>
void Copy(const Vector& v, Array& a) {
  for (std::size_t i = 0; i < a.size(); ++i) a[i] = v[static_cast<int>(i)];
}

}  // namespace

void ToRobotState(const PlantSample& s, const StateHeader& h, msg::RobotState* out) {
  out->seq(h.seq);
  out->stamp(s.time);
  out->sim_session(h.sim_session);
  Copy(s.p_WB, out->position());
  out->orientation() = {s.quat_WB.w(), s.quat_WB.x(), s.quat_WB.y(), s.quat_WB.z()};
  Copy(s.v_WB_W, out->linear_velocity());
  Copy(s.w_WB_B, out->angular_velocity_body());
  Copy(s.w_WB_W, out->angular_velocity_world());
  Copy(s.q, out->q());
  Copy(s.qd, out->qd());
  Copy(s.tau, out->tau());
  for (int leg = 0; leg < kNumLegs; ++leg) {
    out->foot_contact()[leg] = s.foot_contact[leg];
    out->foot_normal_force()[leg] = s.foot_normal_force[leg];
  }
  Copy(s.imu_gyro_B, out->imu_gyro());
  Copy(s.imu_accel_B, out->imu_accel());
  out->missed_commands(h.missed_commands);
  out->rejected_commands(h.rejected_commands);
  out->watchdog_trips(h.watchdog_trips);
}

void ToSensorState(const SensorMeasurement& m, double stamp, const StateHeader& h,
                   msg::SensorState* out) {
  out->seq(h.seq);
  out->stamp(stamp);
  out->sim_session(h.sim_session);
  out->imu_orientation() = {m.imu_quat_WI.w(), m.imu_quat_WI.x(), m.imu_quat_WI.y(),
                            m.imu_quat_WI.z()};
  Copy(m.imu_gyro_B, out->imu_gyro());
  Copy(m.imu_accel_B, out->imu_accel());
  Copy(m.q, out->q());
  Copy(m.qd, out->qd());
  Copy(m.tau_est, out->tau_est());
  Copy(m.foot_force_raw, out->foot_force_raw());
  out->missed_commands(h.missed_commands);
  out->rejected_commands(h.rejected_commands);
  out->watchdog_trips(h.watchdog_trips);
}

void FromJointCommand(const msg::JointCommand& in, MotorCommand* out) {
  for (int j = 0; j < kNumJoints; ++j) {
    out->tau_ff[j] = in.tau_ff()[j];
    out->q_des[j] = in.q_des()[j];
    out->qd_des[j] = in.qd_des()[j];
    out->kp[j] = in.kp()[j];
    out->kd[j] = in.kd()[j];
  }
}

}  // namespace quadmpc::sim
