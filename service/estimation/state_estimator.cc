#include "service/estimation/state_estimator.h"

#include <algorithm>
#include <cmath>

#include "service/model/leg_kinematics.h"

namespace quadmpc::estimation {
namespace {

/// A gap between samples longer than this is integrated as this long (s): the border
/// bounds time jumps; this keeps one long gap from throwing the velocity off.
constexpr double kMaxStep = 0.02;

/// Hertz: a sphere of radius r pressed on a flat with force F sinks δ = (3F/(4 E* √r))^(2/3).
double FootCompression(double force, double radius, double modulus) {
  if (modulus <= 0.0 || force <= 0.0) return 0.0;
  return std::pow(3.0 * force / (4.0 * modulus * std::sqrt(radius)), 2.0 / 3.0);
}

}  // namespace

std::string_view ToString(Source source) {
  return source == Source::kSensors ? "sensors" : "ground_truth";
}

std::string_view ToString(Filter filter) {
  switch (filter) {
    case Filter::kKalman:
      return "kf";
    case Filter::kBiasKalman:
      return "bias_kf";
    case Filter::kInvariant:
      return "inekf";
  }
  return "?";
}

bool ParseFilter(std::string_view text, Filter* out) {
  if (text == "kf") {
    *out = Filter::kKalman;
  } else if (text == "bias_kf") {
    *out = Filter::kBiasKalman;
  } else if (text == "inekf") {
    *out = Filter::kInvariant;
  } else {
    return false;
  }
  return true;
}

bool ParseSource(std::string_view text, Source* out) {
  if (text == "sensors") {
    *out = Source::kSensors;
  } else if (text == "ground_truth") {
    *out = Source::kGroundTruth;
  } else {
    return false;
  }
  return true;
}

StateEstimator::StateEstimator(const model::RobotDescription& robot,
                               const EstimationSettings& settings)
    : robot_(robot),
      settings_(settings),
      contacts_(settings.contact),
      filter_(settings.noise, settings.divergence.slip_velocity, robot.leg(0).foot_radius,
              settings.filter == Filter::kBiasKalman),
      inekf_(settings.inekf, settings.divergence.slip_velocity, robot.leg(0).foot_radius) {
  report_.from_sensors = true;
  report_.health = Health::kConverging;
}

void StateEstimator::Reset() {
  if (started_) ++report_.resets;
  started_ = false;
  contacts_.Reset();
  report_.health = Health::kConverging;
}

void StateEstimator::Kinematics(const SensorSample& s, const Eigen::Matrix3d& R_WB) {
  const double r = robot_.leg(0).foot_radius;
  for (int leg = 0; leg < 4; ++leg) {
    const model::LegJointVector q = s.q.segment<3>(3 * leg);
    const model::LegJointVector qd = s.qd.segment<3>(3 * leg);
    Eigen::Matrix3d J;
    model::FootPositionAndJacobianInBody(robot_, leg, q, &legs_.p_BF[leg], &J);
    legs_.v_BF[leg] = s.imu_gyro.cross(legs_.p_BF[leg]) + J * qd;
    // The calf turns with the trunk, the hip (about x) and thigh + calf (about the hip-
    // rotated y): a foot sphere on the ground rolls at ω_calf × (0, 0, r).
    const Eigen::Vector3d& sign = robot_.leg(leg).axis_sign;
    const double hip = sign.x() * q.x();
    const Eigen::Vector3d pitch_axis(0.0, std::cos(hip), std::sin(hip));
    const Eigen::Vector3d w_calf_B = s.imu_gyro + Eigen::Vector3d::UnitX() * sign.x() * qd.x() +
                                     pitch_axis * (sign.y() * qd.y() + sign.z() * qd.z());
    legs_.v_roll_W[leg] = (R_WB * w_calf_B).cross(Eigen::Vector3d(0.0, 0.0, r));
    // The calf frame: Rx(hip) Ry(thigh + calf); its knee-to-foot axis p_CF.
    const model::LegDescription& d = robot_.leg(leg);
    const Eigen::Matrix3d R_BC =
        (Eigen::AngleAxisd(hip, Eigen::Vector3d::UnitX()) *
         Eigen::AngleAxisd(sign.y() * q.y() + sign.z() * q.z(), Eigen::Vector3d::UnitY()))
            .toRotationMatrix();
    calf_vertical_[leg] = -(R_WB * R_BC * d.p_CF.normalized()).z();
  }
}

void StateEstimator::Start(const SensorSample& s, const Eigen::Matrix3d& R_WB) {
  double z = 0.0;  // the trunk's height above the lowest foot, that foot on the ground
  for (int leg = 0; leg < 4; ++leg) z = std::max(z, -(R_WB * legs_.p_BF[leg]).z());
  const Eigen::Vector3d p(0.0, 0.0, z + robot_.leg(0).foot_radius);
  if (invariant()) {
    inekf_.Reset(p, R_WB, legs_);
  } else {
    filter_.Reset(p, R_WB, legs_);
  }
  started_ = true;
  start_time_ = last_time_ = s.time;
  beyond_bounds_s_ = 0.0;
  report_.health = Health::kConverging;
}

const StateEstimate& StateEstimator::Step(const SensorSample& s, const ContactPrior& prior) {
  const Eigen::Matrix3d R_ahrs = s.imu_orientation.normalized().toRotationMatrix();
  // The kinematics are rotated with the AHRS's orientation, or the invariant EKF's (its
  // estimate before this sample; the AHRS's at a start).
  const Eigen::Matrix3d R_WB = invariant() && started_ ? inekf_.rotation() : R_ahrs;
  Kinematics(s, R_WB);
  if (!started_) Start(s, R_WB);
  const double dt = std::clamp(s.time - last_time_, 0.0, kMaxStep);
  last_time_ = s.time;

  contacts_.Update(s.foot_force_raw, calf_vertical_, prior, dt);
  legs_.contact = contacts_.contact();
  legs_.trust = prior.trust;
  for (int leg = 0; leg < 4; ++leg) {
    legs_.compression[leg] = FootCompression(contacts_.force()[leg], robot_.leg(leg).foot_radius,
                                             settings_.foot_contact_modulus);
  }
  const bool stationary = s.imu_gyro.norm() < settings_.stationary_gyro &&
                          std::abs(s.imu_accel.norm() - kGravity) < settings_.stationary_accel;
  const Innovation& innovation =
      invariant() ? StepInvariant(s, R_ahrs, dt, stationary) : StepKalman(s, R_WB, dt, stationary);
  UpdateHealth(s.time, dt, innovation);

  estimate_.contact = contacts_.contact();
  estimate_.contact_age = settings_.sensor_delay;
  estimate_.foot_force = contacts_.force();
  report_.contact = estimate_.contact;
  report_.innovation_position = innovation.position_rms;
  report_.innovation_velocity = innovation.velocity_rms;
  return estimate_;
}

const Innovation& StateEstimator::StepKalman(const SensorSample& s, const Eigen::Matrix3d& R_WB,
                                             double dt, bool stationary) {
  const Eigen::Vector3d a_W =
      R_WB * (s.imu_accel - filter_.accel_bias()) - Eigen::Vector3d(0.0, 0.0, kGravity);
  filter_.Predict(a_W, R_WB, legs_, dt);
  const Innovation& innovation = filter_.Update(R_WB, legs_, stationary);
  Extrapolate(s.time, s.imu_gyro, Eigen::Quaterniond(s.imu_orientation.normalized()),
              filter_.position(), filter_.velocity(), a_W);
  return innovation;
}

const Innovation& StateEstimator::StepInvariant(const SensorSample& s,
                                                const Eigen::Matrix3d& R_ahrs, double dt,
                                                bool stationary) {
  inekf_.Predict(s.imu_gyro, s.imu_accel, legs_, dt);
  const Innovation& innovation = inekf_.Update(legs_, R_ahrs, stationary);
  const Eigen::Matrix3d& R_WB = inekf_.rotation();
  const Eigen::Vector3d a_W =
      R_WB * (s.imu_accel - inekf_.accel_bias()) - Eigen::Vector3d(0.0, 0.0, kGravity);
  Extrapolate(s.time, s.imu_gyro - inekf_.gyro_bias(), Eigen::Quaterniond(R_WB), inekf_.position(),
              inekf_.velocity(), a_W);
  return innovation;
}

void StateEstimator::Extrapolate(double time, const Eigen::Vector3d& w_B,
                                 const Eigen::Quaterniond& q_WB, const Eigen::Vector3d& p,
                                 const Eigen::Vector3d& v, const Eigen::Vector3d& a_W) {
  // To the time the command answering the sample takes effect, sensor_delay later:
  // constant body rate and acceleration over so short a time.
  const double tau = settings_.sensor_delay;
  const double angle = w_B.norm() * tau;
  const Eigen::Quaterniond turn =
      angle > 0.0 ? Eigen::Quaterniond(Eigen::AngleAxisd(angle, w_B.normalized()))
                  : Eigen::Quaterniond::Identity();
  estimate_.time = time;
  estimate_.q_WB = (q_WB * turn).normalized();
  estimate_.p_WB = p + tau * v + 0.5 * tau * tau * a_W;
  estimate_.v_WB_W = v + tau * a_W;
  estimate_.w_WB_B = w_B;
  estimate_.w_WB_W = estimate_.q_WB * w_B;
}

void StateEstimator::UpdateHealth(double time, double dt, const Innovation& innovation) {
  const DivergenceSettings& d = settings_.divergence;
  const bool beyond = innovation.velocity_rms > d.max_velocity_innovation ||
                      innovation.position_rms > d.max_position_innovation;
  beyond_bounds_s_ = beyond ? beyond_bounds_s_ + dt : 0.0;
  if (report_.health == Health::kDiverged) return;  // until Reset()
  if (beyond_bounds_s_ > d.max_time) {
    report_.health = Health::kDiverged;
  } else if (time - start_time_ >= d.converge_time) {
    report_.health = Health::kOk;
  }
}

}  // namespace quadmpc::estimation
