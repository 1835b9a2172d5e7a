#include "service/control/controller_settings.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "service/model/motor_limits.h"

namespace quadmpc::control {
namespace {

class Checker {
 public:
  explicit Checker(std::vector<std::string>* out) : out_(out) {}

  // lo/hi inclusive unless the open flags say otherwise.
  void Range(const std::string& name, double v, double lo, double hi, bool lo_open = false,
             bool hi_open = false) {
    const bool ok =
        std::isfinite(v) && (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
    if (ok) return;
    std::ostringstream m;
    m << name << " must be in " << (lo_open ? "(" : "[") << lo << ", " << hi
      << (hi_open ? ")" : "]") << ", got " << v;
    out_->push_back(m.str());
  }
  void Positive(const std::string& name, double v) {
    if (std::isfinite(v) && v > 0) return;
    std::ostringstream m;
    m << name << " must be > 0, got " << v;
    out_->push_back(m.str());
  }
  void NonNegative(const std::string& name, double v) {
    if (std::isfinite(v) && v >= 0) return;
    std::ostringstream m;
    m << name << " must be >= 0, got " << v;
    out_->push_back(m.str());
  }
  template <int N>
  void NonNegative(const std::string& name, const Eigen::Matrix<double, N, 1>& v) {
    for (int i = 0; i < v.size(); ++i) {
      if (!(std::isfinite(v[i]) && v[i] >= 0)) {
        std::ostringstream m;
        m << name << "[" << i << "] must be >= 0, got " << v[i];
        out_->push_back(m.str());
      }
    }
  }
  template <int N>
  void Range(const std::string& name, const Eigen::Matrix<double, N, 1>& v, double lo, double hi) {
    for (int i = 0; i < v.size(); ++i) {
      if (!(std::isfinite(v[i]) && v[i] >= lo && v[i] <= hi)) {
        std::ostringstream m;
        m << name << "[" << i << "] must be in [" << lo << ", " << hi << "], got " << v[i];
        out_->push_back(m.str());
      }
    }
  }
  template <int N>
  void Positive(const std::string& name, const Eigen::Matrix<double, N, 1>& v) {
    for (int i = 0; i < v.size(); ++i) {
      if (!(std::isfinite(v[i]) && v[i] > 0)) {
        std::ostringstream m;
        m << name << "[" << i << "] must be > 0, got " << v[i];
        out_->push_back(m.str());
      }
    }
  }
  void Less(const std::string& a, double va, const std::string& b, double vb) {
    if (va < vb) return;
    std::ostringstream m;
    m << a << " must be < " << b << ", got " << va << " >= " << vb;
    out_->push_back(m.str());
  }

 private:
  std::vector<std::string>* out_;
};

// Appends "(bounds from NAMES)" to the last message if it is about `field`, so a range set
// by other keys names them (and the YAML loader can point at their lines).
void Coupled(std::vector<std::string>* out, const std::string& field, const std::string& names) {
  if (!out->empty() && out->back().rfind(field + " ", 0) == 0 &&
      out->back().find("(bounds from") == std::string::npos) {
    out->back() += " (bounds from " + names + ")";
  }
}

// The invariant EKF's noise (filter inekf): positive, but for the bias walks and the AHRS's
// (0 = a bias held fixed, a rotation not measured).
void ValidateInvariantEkf(const estimation::InvariantEkfNoise& n, Checker* c) {
  c->Range("estimation.inekf.gyro", n.gyro, 0.0, 1.0, true);
  c->Range("estimation.inekf.accel", n.accel, 0.0, 100.0, true);
  c->Range("estimation.inekf.foot", n.foot, 0.0, 10.0, true);
  c->Range("estimation.inekf.gyro_bias_walk", n.gyro_bias_walk, 0.0, 1.0);
  c->Range("estimation.inekf.accel_bias_walk", n.accel_bias_walk, 0.0, 1.0);
  c->Range("estimation.inekf.gyro_bias_initial", n.gyro_bias_initial, 0.0, 1.0);
  c->Range("estimation.inekf.accel_bias_initial", n.accel_bias_initial, 0.0, 10.0);
  c->Range("estimation.inekf.orientation_initial", n.orientation_initial, 0.0, 3.2, true);
  c->Range("estimation.inekf.kinematics_position", n.kinematics_position, 0.0, 1.0, true);
  c->Range("estimation.inekf.kinematics_velocity", n.kinematics_velocity, 0.0, 10.0, true);
  c->Range("estimation.inekf.foot_height", n.foot_height, 0.0, 1.0, true);
  c->Range("estimation.inekf.zero_velocity", n.zero_velocity, 0.0, 10.0, true);
  c->Range("estimation.inekf.ahrs_heading", n.ahrs_heading, 0.0, 3.2);
  c->Range("estimation.inekf.ahrs_tilt", n.ahrs_tilt, 0.0, 3.2);
}

// The estimator's settings: noise figures positive (a zero would make the filter trust a
// measurement or model absolutely), thresholds ordered (hysteresis).
void ValidateEstimation(const estimation::EstimationSettings& e, Checker* c) {
  const estimation::KalmanNoise& n = e.noise;
  c->Range("estimation.noise.accel", n.accel, 0.0, 100.0, true);
  c->Range("estimation.noise.position", n.position, 0.0, 1.0, true);
  c->Range("estimation.noise.foot", n.foot, 0.0, 1.0, true);
  c->Range("estimation.noise.kinematics_position", n.kinematics_position, 0.0, 1.0, true);
  c->Range("estimation.noise.kinematics_velocity", n.kinematics_velocity, 0.0, 10.0, true);
  c->Range("estimation.noise.foot_height", n.foot_height, 0.0, 1.0, true);
  c->Range("estimation.noise.zero_velocity", n.zero_velocity, 0.0, 10.0, true);
  c->Range("estimation.noise.accel_bias_walk", n.accel_bias_walk, 0.0, 1.0);
  c->Range("estimation.noise.accel_bias_initial", n.accel_bias_initial, 0.0, 10.0);
  ValidateInvariantEkf(e.inekf, c);
  const estimation::ContactSettings& k = e.contact;
  for (int leg = 0; leg < 4; ++leg) {
    const std::string i = "[" + std::to_string(leg) + "]";
    c->Range("estimation.contact.force_offset" + i, k.force_offset[leg], -1e5, 1e5);
    c->Range("estimation.contact.force_gain" + i, k.force_gain[leg], 0.0, 1e3, true);
  }
  c->Positive("estimation.contact.force_off", k.force_off);
  c->Less("estimation.contact.force_off", k.force_off, "estimation.contact.force_on_stance",
          k.force_on_stance);
  c->Less("estimation.contact.force_on_stance", k.force_on_stance,
          "estimation.contact.force_on_swing", k.force_on_swing + 1e-12);
  c->Range("estimation.contact.force_on_swing", k.force_on_swing, 0.0, 1000.0, true);
  c->Range("estimation.contact.offset_tracking_time", k.offset_tracking_time, 0.0, 100.0);
  const estimation::DivergenceSettings& d = e.divergence;
  c->Range("estimation.divergence.slip_velocity", d.slip_velocity, 0.0, 10.0, true);
  c->Range("estimation.divergence.max_velocity_innovation", d.max_velocity_innovation, 0.0, 10.0,
           true);
  c->Range("estimation.divergence.max_position_innovation", d.max_position_innovation, 0.0, 1.0,
           true);
  c->Range("estimation.divergence.max_time", d.max_time, 0.0, 10.0, true);
  c->Range("estimation.divergence.converge_time", d.converge_time, 0.0, 10.0);
  c->Range("estimation.stationary_gyro", e.stationary_gyro, 0.0, 10.0);
  c->Range("estimation.stationary_accel", e.stationary_accel, 0.0, 10.0);
  c->Range("estimation.stuck_imu_samples", e.stuck_imu_samples, 0.0, 1e6);
  c->Range("estimation.sensor_delay", e.sensor_delay, 0.0, 0.05);
  c->Range("estimation.foot_contact_modulus", e.foot_contact_modulus, 0.0, 1e12);
}

}  // namespace

std::vector<std::string> ControllerSettings::ValidateForRobot(
    const model::RobotDescription& robot) const {
  std::vector<std::string> out = Validate();
  const double effort = robot.effort_limits().minCoeff();
  if (std::isfinite(gains.torque_limit) && gains.torque_limit > effort) {
    std::ostringstream m;
    m << "gains.torque_limit must be in (0, " << effort << "], got " << gains.torque_limit
      << " (the motor torque limit: the smallest joint effort in " << robot.source() << ")";
    out.push_back(m.str());
  }
  for (int role = 0; role < model::kJointsPerLeg; ++role) {
    double lower = -std::numeric_limits<double>::infinity();
    double upper = std::numeric_limits<double>::infinity();
    for (int leg = 0; leg < model::kNumLegs; ++leg) {
      lower = std::max(lower, robot.lower_limits()[model::JointIndex(leg, role)]);
      upper = std::min(upper, robot.upper_limits()[model::JointIndex(leg, role)]);
    }
    const double q = posture.sit_joint[role];
    const bool mirrored_out = role == model::kHip && std::isfinite(q) && (-q < lower || -q > upper);
    if (std::isfinite(q) && (q < lower || q > upper || mirrored_out)) {
      std::ostringstream m;
      m << "posture.sit_joint[" << role << "] must be in [" << lower << ", " << upper << "], got "
        << q << " (the joint limits of every leg in " << robot.source() << ")";
      out.push_back(m.str());
    }
  }
  return out;
}

std::vector<std::string> ControllerSettings::Validate() const {
  std::vector<std::string> out;
  Checker c(&out);
  // mpc
  for (std::string& m : mpc.mpc::MpcSettings::Validate("mpc.")) out.push_back(std::move(m));
  c.NonNegative("mpc.state_weight", mpc.state_weight);
  c.Positive("mpc.force_weight", mpc.force_weight);
  c.Range("mpc.mu", mpc.mu, 0.0, 2.0, true);
  c.Positive("mpc.f_min", mpc.f_min);
  c.Positive("mpc.f_max", mpc.f_max);
  if (std::isfinite(mpc.f_min) && std::isfinite(mpc.f_max))
    c.Less("mpc.f_min", mpc.f_min, "mpc.f_max", mpc.f_max);
  c.Range("mpc.max_plan_age_periods", mpc.max_plan_age_periods, 1.0, 100.0);
  c.Range("mpc.inertia_scale", mpc.inertia_scale, 0.01, 10.0);
  c.Range("mpc.velocity_integral_gain", mpc.velocity_integral_gain, 0.0, 20.0);
  c.Range("mpc.velocity_integral_limit", mpc.velocity_integral_limit, 0.0, 2.0);
  c.Range("mpc.yaw_rate_integral_limit", mpc.yaw_rate_integral_limit, 0.0, 2.0);
  c.Range("mpc.reference_blend_accel", mpc.reference_blend_accel, 0.0, 50.0);
  c.Range("mpc.height_integral_gain", mpc.height_integral_gain, 0.0, 20.0);
  c.Range("mpc.height_integral_limit", mpc.height_integral_limit, 0.0, 0.1);
  // gait
  for (int i = 0; i < gait::kNumGaitTypes; ++i) {
    const std::string name =
        "gait.period." + std::string(gait::ToString(static_cast<gait::GaitType>(i)));
    if (i == 0) {
      c.Positive(name, gait.period[i]);
    } else {
      c.Range(name, gait.period[i], limits.period_min, limits.period_max);
      Coupled(&out, name, "limits.period_min, limits.period_max");
      c.Range("gait.duty." + std::string(gait::ToString(static_cast<gait::GaitType>(i))),
              gait.duty[i], 0.2, 0.95);
    }
  }
  c.Range("gait.step_height", gait.step_height, limits.step_height_min, limits.step_height_max);
  Coupled(&out, "gait.step_height", "limits.step_height_min, limits.step_height_max");
  c.Range("gait.liftoff_window", gait.scheduler.liftoff_window, 0.0, 0.5);
  c.Range("gait.early_contact_min_progress", gait.scheduler.early_contact_min_progress, 0.0, 1.0);
  c.Positive("gait.late_timeout", gait.scheduler.late_timeout);
  c.Range("gait.late_count_after", gait.scheduler.late_count_after, 0.0,
          gait.scheduler.late_timeout, false, true);
  c.Range("gait.min_stance_fraction", gait.scheduler.min_stance_fraction, 0.0, 1.0);
  c.Range("gait.prediction_substep", gait.scheduler.prediction_substep, 1e-4, 0.05);
  c.NonNegative("gait.raibert_gain", gait.foothold.raibert_gain);
  c.NonNegative("gait.capture_point_gain", gait.foothold.capture_point_gain);
  c.NonNegative("gait.centripetal_gain", gait.foothold.centripetal_gain);
  c.Range("gait.max_offset", gait.foothold.max_offset, 0.0, 0.5, true);
  c.NonNegative("gait.touchdown_velocity", gait.swing.touchdown_velocity);
  c.Range("gait.max_reach_down", gait.swing.max_reach_down, 0.0, 0.2);
  // gains: within what the motor layer accepts (model/motor_limits.h); the torque limit
  // against the robot's motors in ValidateForRobot
  c.Range("gains.swing_kp", gains.swing_kp, 0.0, model::kMaxJointKp);
  c.Range("gains.swing_kd", gains.swing_kd, 0.0, model::kMaxJointKd);
  c.Range("gains.stance_kd", gains.stance_kd, 0.0, model::kMaxJointKd);
  c.Range("gains.stand_kp", gains.stand_kp, 0.0, model::kMaxJointKp);
  c.Range("gains.stand_kd", gains.stand_kd, 0.0, model::kMaxJointKd);
  c.Range("gains.damp_kd", gains.damp_kd, 0.0, model::kMaxJointKd);
  c.Positive("gains.torque_limit", gains.torque_limit);
  c.Range("gains.touchdown_force_ramp", gains.touchdown_force_ramp, 0.0, 0.1);
  // posture
  c.Range("posture.stand_up_duration", posture.stand_up_duration, 0.0, 2.5, true);
  c.Range("posture.sit_down_duration", posture.sit_down_duration, 0.0, 10.0, true);
  c.Range("posture.stand_height", posture.stand_height, limits.height_min, limits.height_max);
  Coupled(&out, "posture.stand_height", "limits.height_min, limits.height_max");
  if (!posture.sit_joint.allFinite()) out.push_back("posture.sit_joint must be finite");
  // limits
  c.Range("limits.vx_max", limits.vx_max, 0.0, 5.0, true);
  c.Range("limits.vy_max", limits.vy_max, 0.0, 3.0, true);
  c.Range("limits.yaw_rate_max", limits.yaw_rate_max, 0.0, 10.0, true);
  c.Positive("limits.height_min", limits.height_min);
  c.Range("limits.height_max", limits.height_max, 0.0, 0.6, true);
  c.Less("limits.height_min", limits.height_min, "limits.height_max", limits.height_max);
  c.NonNegative("limits.step_height_min", limits.step_height_min);
  c.Less("limits.step_height_min", limits.step_height_min, "limits.step_height_max",
         limits.step_height_max);
  c.Positive("limits.period_min", limits.period_min);
  c.Less("limits.period_min", limits.period_min, "limits.period_max", limits.period_max);
  c.Range("limits.accel_max", limits.accel_max, 0.0, 20.0, true);
  c.Range("limits.yaw_accel_max", limits.yaw_accel_max, 0.0, 50.0, true);
  c.Range("limits.height_rate_max", limits.height_rate_max, 0.0, 2.0, true);
  // state check: plausibility bounds, so at most what no A1 state reaches (top speed
  // about 3.3 m/s); a bound beyond these checks nothing
  c.Range("state_check.max_speed", state_check.max_speed, 0.0, 20.0, true);
  c.Range("state_check.max_angular_rate", state_check.max_angular_rate, 0.0, 100.0, true);
  c.Range("state_check.max_joint_speed", state_check.max_joint_speed, 0.0, 100.0, true);
  c.Range("state_check.joint_limit_margin", state_check.joint_limit_margin, 0.0, 1.0);
  c.Range("state_check.quaternion_norm_tolerance", state_check.quaternion_norm_tolerance, 0.0, 0.5,
          true);
  c.Range("state_check.max_tilt", state_check.max_tilt, 0.0, 3.2, true);
  ValidateEstimation(estimation, &c);
  return out;
}

}  // namespace quadmpc::control
