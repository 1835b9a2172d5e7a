// One sample of every message type with every field set to a distinct value, and a
// field-by-field comparison. `seed` shifts every value, so two samples differ everywhere.
#pragma once

#include <gtest/gtest.h>

#include "idl/dds/topics.h"

namespace quadmpc::testing {

/// Hands out distinct values: 1.5, 2.5, 3.5, ... (+ seed).
class DistinctValues {
 public:
  explicit DistinctValues(int seed) : next_(seed * 1000.0 + 1.5) {}
  double Next() { return next_ += 1.0; }
  unsigned long long NextInt() { return static_cast<unsigned long long>(Next()); }
  template <std::size_t N>
  std::array<double, N> Array() {
    std::array<double, N> a{};
    for (double& v : a) v = Next();
    return a;
  }
  template <std::size_t N, std::size_t M>
  std::array<std::array<double, M>, N> Array2() {
    std::array<std::array<double, M>, N> a{};
    for (auto& row : a) row = Array<M>();
    return a;
  }

 private:
  double next_;
};

inline std::array<bool, 4> Bools(int seed) {
  return {seed % 2 == 0, seed % 2 != 0, seed % 2 == 0, true};
}

inline msg::RobotState MakeSample(msg::RobotState*, int seed) {
  DistinctValues v(seed);
  msg::RobotState s;
  s.seq(v.NextInt());
  s.stamp(v.Next());
  s.sim_session(static_cast<uint32_t>(v.NextInt()));
  s.position(v.Array<3>());
  s.orientation(v.Array<4>());
  s.linear_velocity(v.Array<3>());
  s.angular_velocity_body(v.Array<3>());
  s.angular_velocity_world(v.Array<3>());
  s.q(v.Array<12>());
  s.qd(v.Array<12>());
  s.tau(v.Array<12>());
  s.foot_contact(Bools(seed));
  s.foot_normal_force(v.Array<4>());
  s.imu_gyro(v.Array<3>());
  s.imu_accel(v.Array<3>());
  s.missed_commands(static_cast<uint32_t>(v.NextInt()));
  s.rejected_commands(static_cast<uint32_t>(v.NextInt()));
  s.watchdog_trips(static_cast<uint32_t>(v.NextInt()));
  return s;
}

inline void ExpectFieldsEqual(const msg::RobotState& a, const msg::RobotState& b) {
  EXPECT_EQ(a.seq(), b.seq());
  EXPECT_EQ(a.stamp(), b.stamp());
  EXPECT_EQ(a.sim_session(), b.sim_session());
  EXPECT_EQ(a.position(), b.position());
  EXPECT_EQ(a.orientation(), b.orientation());
  EXPECT_EQ(a.linear_velocity(), b.linear_velocity());
  EXPECT_EQ(a.angular_velocity_body(), b.angular_velocity_body());
  EXPECT_EQ(a.angular_velocity_world(), b.angular_velocity_world());
  EXPECT_EQ(a.q(), b.q());
  EXPECT_EQ(a.qd(), b.qd());
  EXPECT_EQ(a.tau(), b.tau());
  EXPECT_EQ(a.foot_contact(), b.foot_contact());
  EXPECT_EQ(a.foot_normal_force(), b.foot_normal_force());
  EXPECT_EQ(a.imu_gyro(), b.imu_gyro());
  EXPECT_EQ(a.imu_accel(), b.imu_accel());
  EXPECT_EQ(a.missed_commands(), b.missed_commands());
  EXPECT_EQ(a.rejected_commands(), b.rejected_commands());
  EXPECT_EQ(a.watchdog_trips(), b.watchdog_trips());
}

inline msg::SensorState MakeSample(msg::SensorState*, int seed) {
  DistinctValues v(seed);
  msg::SensorState s;
  s.seq(v.NextInt());
  s.stamp(v.Next());
  s.sim_session(static_cast<uint32_t>(v.NextInt()));
  s.imu_orientation(v.Array<4>());
  s.imu_gyro(v.Array<3>());
  s.imu_accel(v.Array<3>());
  s.q(v.Array<12>());
  s.qd(v.Array<12>());
  s.tau_est(v.Array<12>());
  s.foot_force_raw(v.Array<4>());
  s.missed_commands(static_cast<uint32_t>(v.NextInt()));
  s.rejected_commands(static_cast<uint32_t>(v.NextInt()));
  s.watchdog_trips(static_cast<uint32_t>(v.NextInt()));
  return s;
}

inline void ExpectFieldsEqual(const msg::SensorState& a, const msg::SensorState& b) {
  EXPECT_EQ(a.seq(), b.seq());
  EXPECT_EQ(a.stamp(), b.stamp());
  EXPECT_EQ(a.sim_session(), b.sim_session());
  EXPECT_EQ(a.imu_orientation(), b.imu_orientation());
  EXPECT_EQ(a.imu_gyro(), b.imu_gyro());
  EXPECT_EQ(a.imu_accel(), b.imu_accel());
  EXPECT_EQ(a.q(), b.q());
  EXPECT_EQ(a.qd(), b.qd());
  EXPECT_EQ(a.tau_est(), b.tau_est());
  EXPECT_EQ(a.foot_force_raw(), b.foot_force_raw());
  EXPECT_EQ(a.missed_commands(), b.missed_commands());
  EXPECT_EQ(a.rejected_commands(), b.rejected_commands());
  EXPECT_EQ(a.watchdog_trips(), b.watchdog_trips());
}

inline msg::GaitCommand MakeSample(msg::GaitCommand*, int seed) {
  DistinctValues v(seed);
  msg::GaitCommand s;
  s.seq(v.NextInt());
  s.stamp(v.Next());
  s.mode(seed % 2 ? msg::MODE_LOCOMOTION : msg::MODE_SIT);
  s.gait(seed % 2 ? msg::GAIT_BOUND : msg::GAIT_GALLOP);
  s.vx(v.Next());
  s.vy(v.Next());
  s.yaw_rate(v.Next());
  s.body_height(v.Next());
  s.step_height(v.Next());
  s.gait_period(v.Next());
  s.apply_at(v.Next());
  s.source(seed % 2 ? msg::SOURCE_TELEOP : msg::SOURCE_MISSION);
  s.lease(v.Next());
  return s;
}

inline void ExpectFieldsEqual(const msg::GaitCommand& a, const msg::GaitCommand& b) {
  EXPECT_EQ(a.seq(), b.seq());
  EXPECT_EQ(a.stamp(), b.stamp());
  EXPECT_EQ(a.mode(), b.mode());
  EXPECT_EQ(a.gait(), b.gait());
  EXPECT_EQ(a.vx(), b.vx());
  EXPECT_EQ(a.vy(), b.vy());
  EXPECT_EQ(a.yaw_rate(), b.yaw_rate());
  EXPECT_EQ(a.body_height(), b.body_height());
  EXPECT_EQ(a.step_height(), b.step_height());
  EXPECT_EQ(a.gait_period(), b.gait_period());
  EXPECT_EQ(a.apply_at(), b.apply_at());
  EXPECT_EQ(a.source(), b.source());
  EXPECT_EQ(a.lease(), b.lease());
}

inline msg::JointCommand MakeSample(msg::JointCommand*, int seed) {
  DistinctValues v(seed);
  msg::JointCommand s;
  s.seq(v.NextInt());
  s.state_seq(v.NextInt());
  s.stamp(v.Next());
  s.tau_ff(v.Array<12>());
  s.q_des(v.Array<12>());
  s.qd_des(v.Array<12>());
  s.kp(v.Array<12>());
  s.kd(v.Array<12>());
  return s;
}

inline void ExpectFieldsEqual(const msg::JointCommand& a, const msg::JointCommand& b) {
  EXPECT_EQ(a.seq(), b.seq());
  EXPECT_EQ(a.state_seq(), b.state_seq());
  EXPECT_EQ(a.stamp(), b.stamp());
  EXPECT_EQ(a.tau_ff(), b.tau_ff());
  EXPECT_EQ(a.q_des(), b.q_des());
  EXPECT_EQ(a.qd_des(), b.qd_des());
  EXPECT_EQ(a.kp(), b.kp());
  EXPECT_EQ(a.kd(), b.kd());
}

inline msg::FootForces MakeSample(msg::FootForces*, int seed) {
  DistinctValues v(seed);
  msg::FootForces s;
  s.seq(v.NextInt());
  s.state_seq(v.NextInt());
  s.stamp(v.Next());
  s.force(v.Array2<4, 3>());
  s.stance(Bools(seed + 1));
  s.foothold(v.Array2<4, 3>());
  return s;
}

inline void ExpectFieldsEqual(const msg::FootForces& a, const msg::FootForces& b) {
  EXPECT_EQ(a.seq(), b.seq());
  EXPECT_EQ(a.state_seq(), b.state_seq());
  EXPECT_EQ(a.stamp(), b.stamp());
  EXPECT_EQ(a.force(), b.force());
  EXPECT_EQ(a.stance(), b.stance());
  EXPECT_EQ(a.foothold(), b.foothold());
}

inline msg::ControllerStatus MakeSample(msg::ControllerStatus*, int seed) {
  DistinctValues v(seed);
  msg::ControllerStatus s;
  s.seq(v.NextInt());
  s.state_seq(v.NextInt());
  s.stamp(v.Next());
  s.state(seed % 2 ? msg::STATE_LOCOMOTION : msg::STATE_SITTING_DOWN);
  s.mode(seed % 2 ? msg::MODE_DAMP : msg::MODE_STAND);
  s.gait(seed % 2 ? msg::GAIT_PACE : msg::GAIT_PRONK);
  s.phase(v.Next());
  s.stance(Bools(seed));
  s.early_contact(Bools(seed + 1));
  s.late_contact({true, true, false, seed % 2 == 0});
  s.vx(v.Next());
  s.vy(v.Next());
  s.yaw_rate(v.Next());
  s.body_height(v.Next());
  s.step_height(v.Next());
  s.command_clamped(seed % 2 != 0);
  s.measured_vx(v.Next());
  s.measured_vy(v.Next());
  s.measured_yaw_rate(v.Next());
  s.measured_height(v.Next());
  s.mpc_status(seed % 2 ? msg::MPC_LATE : msg::MPC_INACCURATE);
  s.mpc_solve_time(v.Next());
  s.mpc_iterations(static_cast<uint32_t>(v.NextInt()));
  s.horizon_steps(static_cast<uint32_t>(v.NextInt()));
  s.mpc_dt(v.Next());
  s.mpc_solves(v.NextInt());
  s.qp_status(seed % 2 ? msg::QP_CONSTRAINTS_VIOLATED : msg::QP_MAX_ITERATIONS);
  s.ik_failures(static_cast<uint32_t>(v.NextInt()));
  s.fault(seed % 2 ? msg::FAULT_FALLEN : msg::FAULT_STALE_STATE);
  s.rejected_states(static_cast<uint32_t>(v.NextInt()));
  s.stale_state_events(static_cast<uint32_t>(v.NextInt()));
  s.clamped_commands(static_cast<uint32_t>(v.NextInt()));
  s.mpc_failures(static_cast<uint32_t>(v.NextInt()));
  s.mpc_late(static_cast<uint32_t>(v.NextInt()));
  s.early_contacts(static_cast<uint32_t>(v.NextInt()));
  s.late_contacts(static_cast<uint32_t>(v.NextInt()));
  s.rejection(seed % 2 ? msg::REJECT_SEQ_JUMP : msg::REJECT_TORQUE);
  for (auto& n : s.rejections()) n = static_cast<uint32_t>(v.NextInt());
  s.commands_refused(static_cast<uint32_t>(v.NextInt()));
  s.commands_rejected(static_cast<uint32_t>(v.NextInt()));
  s.estimation_source(seed % 2 ? msg::ESTIMATION_GROUND_TRUTH : msg::ESTIMATION_SENSORS);
  s.estimator_health(seed % 2 ? msg::ESTIMATOR_DIVERGED : msg::ESTIMATOR_CONVERGING);
  for (auto& x : s.estimated_position()) x = v.Next();
  for (auto& x : s.estimated_orientation()) x = v.Next();
  for (auto& x : s.estimated_velocity()) x = v.Next();
  s.contact_believed(Bools(seed + 2));
  s.innovation_position(v.Next());
  s.innovation_velocity(v.Next());
  s.estimator_resets(static_cast<uint32_t>(v.NextInt()));
  s.authority_held(seed % 2 != 0);
  s.authority_source(seed % 2 ? msg::SOURCE_MISSION : msg::SOURCE_TELEOP);
  s.authority_id(static_cast<uint32_t>(v.NextInt()));
  s.authority_changes(static_cast<uint32_t>(v.NextInt()));
  s.commands_ignored(static_cast<uint32_t>(v.NextInt()));
  s.lease_expired(seed % 2 == 0);
  s.lease_expirations(static_cast<uint32_t>(v.NextInt()));
  s.estop_latched(seed % 2 != 0);
  s.estops_engaged(static_cast<uint32_t>(v.NextInt()));
  s.estops_cleared(static_cast<uint32_t>(v.NextInt()));
  return s;
}

inline void ExpectFieldsEqual(const msg::ControllerStatus& a, const msg::ControllerStatus& b) {
  EXPECT_EQ(a.seq(), b.seq());
  EXPECT_EQ(a.state_seq(), b.state_seq());
  EXPECT_EQ(a.stamp(), b.stamp());
  EXPECT_EQ(a.state(), b.state());
  EXPECT_EQ(a.mode(), b.mode());
  EXPECT_EQ(a.gait(), b.gait());
  EXPECT_EQ(a.phase(), b.phase());
  EXPECT_EQ(a.stance(), b.stance());
  EXPECT_EQ(a.early_contact(), b.early_contact());
  EXPECT_EQ(a.late_contact(), b.late_contact());
  EXPECT_EQ(a.vx(), b.vx());
  EXPECT_EQ(a.vy(), b.vy());
  EXPECT_EQ(a.yaw_rate(), b.yaw_rate());
  EXPECT_EQ(a.body_height(), b.body_height());
  EXPECT_EQ(a.step_height(), b.step_height());
  EXPECT_EQ(a.command_clamped(), b.command_clamped());
  EXPECT_EQ(a.measured_vx(), b.measured_vx());
  EXPECT_EQ(a.measured_vy(), b.measured_vy());
  EXPECT_EQ(a.measured_yaw_rate(), b.measured_yaw_rate());
  EXPECT_EQ(a.measured_height(), b.measured_height());
  EXPECT_EQ(a.mpc_status(), b.mpc_status());
  EXPECT_EQ(a.mpc_solve_time(), b.mpc_solve_time());
  EXPECT_EQ(a.mpc_iterations(), b.mpc_iterations());
  EXPECT_EQ(a.horizon_steps(), b.horizon_steps());
  EXPECT_EQ(a.mpc_dt(), b.mpc_dt());
  EXPECT_EQ(a.mpc_solves(), b.mpc_solves());
  EXPECT_EQ(a.qp_status(), b.qp_status());
  EXPECT_EQ(a.ik_failures(), b.ik_failures());
  EXPECT_EQ(a.fault(), b.fault());
  EXPECT_EQ(a.rejected_states(), b.rejected_states());
  EXPECT_EQ(a.stale_state_events(), b.stale_state_events());
  EXPECT_EQ(a.clamped_commands(), b.clamped_commands());
  EXPECT_EQ(a.mpc_failures(), b.mpc_failures());
  EXPECT_EQ(a.mpc_late(), b.mpc_late());
  EXPECT_EQ(a.early_contacts(), b.early_contacts());
  EXPECT_EQ(a.late_contacts(), b.late_contacts());
  EXPECT_EQ(a.rejection(), b.rejection());
  EXPECT_EQ(a.rejections(), b.rejections());
  EXPECT_EQ(a.commands_refused(), b.commands_refused());
  EXPECT_EQ(a.commands_rejected(), b.commands_rejected());
  EXPECT_EQ(a.estimation_source(), b.estimation_source());
  EXPECT_EQ(a.estimator_health(), b.estimator_health());
  EXPECT_EQ(a.estimated_position(), b.estimated_position());
  EXPECT_EQ(a.estimated_orientation(), b.estimated_orientation());
  EXPECT_EQ(a.estimated_velocity(), b.estimated_velocity());
  EXPECT_EQ(a.contact_believed(), b.contact_believed());
  EXPECT_EQ(a.innovation_position(), b.innovation_position());
  EXPECT_EQ(a.innovation_velocity(), b.innovation_velocity());
  EXPECT_EQ(a.estimator_resets(), b.estimator_resets());
  EXPECT_EQ(a.authority_held(), b.authority_held());
  EXPECT_EQ(a.authority_source(), b.authority_source());
  EXPECT_EQ(a.authority_id(), b.authority_id());
  EXPECT_EQ(a.authority_changes(), b.authority_changes());
  EXPECT_EQ(a.commands_ignored(), b.commands_ignored());
  EXPECT_EQ(a.lease_expired(), b.lease_expired());
  EXPECT_EQ(a.lease_expirations(), b.lease_expirations());
  EXPECT_EQ(a.estop_latched(), b.estop_latched());
  EXPECT_EQ(a.estops_engaged(), b.estops_engaged());
  EXPECT_EQ(a.estops_cleared(), b.estops_cleared());
}

}  // namespace quadmpc::testing
