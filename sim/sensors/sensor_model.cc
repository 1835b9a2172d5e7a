#include "sim/sensors/sensor_model.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace quadmpc::sim {
namespace {

constexpr double kInt16Min = -32768.0;
constexpr double kInt16Max = 32767.0;

std::string JoinErrors(const std::vector<std::string>& errors) {
  std::ostringstream os;
  os << "bad sensor settings:";
  for (const std::string& e : errors) os << " " << e << ";";
  return os.str();
}

}  // namespace

SensorModel::SensorModel(const SensorSettings& settings, double period)
    : settings_(settings), period_(period) {
  std::vector<std::string> errors = settings.Validate();
  if (!(std::isfinite(period) && period > 0.0)) {
    errors.push_back("period must be > 0 s, got " + std::to_string(period));
  }
  if (!errors.empty()) throw std::invalid_argument(JoinErrors(errors));
  Reset();
}

void SensorModel::Reset() {
  rng_.seed(settings_.seed);
  have_spare_ = false;
  count_ = 0;
  yaw_error_ = 0.0;
  if (!settings_.noise) {
    gyro_bias_.setZero();
    accel_bias_.setZero();
    yaw_drift_rate_ = 0.0;
    foot_force_offset_.setZero();
    foot_force_gain_.setOnes();
    return;
  }
  // The draws at start, in a fixed order: biases, the drift's sign, offsets, gains.
  gyro_bias_ = Gaussian3(settings_.gyro_bias_initial);
  accel_bias_ = Gaussian3(settings_.accel_bias_initial);
  yaw_drift_rate_ = (rng_() & 1u) != 0 ? settings_.yaw_drift_rate : -settings_.yaw_drift_rate;
  for (int leg = 0; leg < kNumLegs; ++leg)
    foot_force_offset_[leg] = settings_.foot_force_offset * Gaussian();
  for (int leg = 0; leg < kNumLegs; ++leg) {
    // A gain never falls below a tenth of the mean (the spread is at most 0.5, 2 sigma).
    const double relative = std::max(1.0 + settings_.foot_force_gain_spread * Gaussian(), 0.1);
    foot_force_gain_[leg] = settings_.foot_force_gain * relative;
  }
}

double SensorModel::Gaussian() {
  if (have_spare_) {
    have_spare_ = false;
    return spare_;
  }
  // Uniforms from the top 53 bits; u1 in (0, 1] so that log(u1) is finite.
  constexpr double kTwoToMinus53 = 1.0 / 9007199254740992.0;
  const double u1 = (static_cast<double>(rng_() >> 11) + 1.0) * kTwoToMinus53;
  const double u2 = static_cast<double>(rng_() >> 11) * kTwoToMinus53;
  const double radius = std::sqrt(-2.0 * std::log(u1));
  const double angle = 2.0 * M_PI * u2;
  spare_ = radius * std::sin(angle);
  have_spare_ = true;
  return radius * std::cos(angle);
}

Eigen::Vector3d SensorModel::Gaussian3(double std) {
  const double x = Gaussian();
  const double y = Gaussian();
  const double z = Gaussian();
  return std * Eigen::Vector3d(x, y, z);
}

double SensorModel::FootForce(const PlantSample& truth, int leg) {
  const double normal = truth.foot_normal_force[leg];
  // Perfect: the nominal calibration exactly (no offset, spread, projection or rounding),
  // so a reader's calibration for the default sensors fits the perfect ones too.
  if (!settings_.noise) return settings_.foot_force_gain * normal;
  double along = 1.0;
  if (settings_.foot_force_along_calf) {
    // The calf axis from the foot to the knee; the ground force along it is N * u_z.
    const Eigen::Vector3d axis = truth.p_WK[leg] - truth.p_WF[leg];
    const double length = axis.norm();
    along = length > 1e-6 ? axis.z() / length : 1.0;
  }
  const double counts = foot_force_offset_[leg] + foot_force_gain_[leg] * normal * along +
                        settings_.foot_force_noise * Gaussian();
  return std::clamp(std::round(counts), kInt16Min, kInt16Max);
}

void SensorModel::MeasureNow(const PlantSample& truth, SensorMeasurement* out) {
  const bool first = count_ == 0;
  if (!settings_.noise) {
    out->imu_quat_WI = truth.imu_quat_WI;
    out->imu_gyro_B = truth.imu_gyro_B;
    out->imu_accel_B = truth.imu_accel_B;
    out->q = truth.q;
    out->qd = truth.qd;
    out->tau_est = truth.tau;
    for (int leg = 0; leg < kNumLegs; ++leg) out->foot_force_raw[leg] = FootForce(truth, leg);
    return;
  }
  const double dt = period_;
  const double sqrt_dt = std::sqrt(dt);
  const double sqrt_rate = 1.0 / sqrt_dt;
  // The draws of a period, in a fixed order: bias walks, IMU noise, AHRS, joints, feet.
  if (!first) {
    gyro_bias_ += Gaussian3(settings_.gyro_bias_random_walk * sqrt_dt);
    accel_bias_ += Gaussian3(settings_.accel_bias_random_walk * sqrt_dt);
    yaw_error_ += yaw_drift_rate_ * dt + settings_.yaw_random_walk * sqrt_dt * Gaussian();
  }
  out->imu_gyro_B =
      truth.imu_gyro_B + gyro_bias_ + Gaussian3(settings_.gyro_noise_density * sqrt_rate);
  out->imu_accel_B =
      truth.imu_accel_B + accel_bias_ + Gaussian3(settings_.accel_noise_density * sqrt_rate);
  const double roll_noise = settings_.tilt_noise * Gaussian();
  const double pitch_noise = settings_.tilt_noise * Gaussian();
  out->imu_quat_WI = (Eigen::AngleAxisd(yaw_error_, Eigen::Vector3d::UnitZ()) * truth.imu_quat_WI *
                      Eigen::AngleAxisd(roll_noise, Eigen::Vector3d::UnitX()) *
                      Eigen::AngleAxisd(pitch_noise, Eigen::Vector3d::UnitY()))
                         .normalized();
  // Encoders: quantized q, qd its finite difference (the first period: the true qd).
  const double step = settings_.encoder_resolution;
  for (int j = 0; j < kNumJoints; ++j) {
    out->q[j] = step > 0.0 ? std::round(truth.q[j] / step) * step : truth.q[j];
    out->qd[j] = first ? truth.qd[j] : (out->q[j] - last_q_[j]) / dt;
    out->tau_est[j] = truth.tau[j] + settings_.torque_noise * Gaussian();
  }
  last_q_ = out->q;
  for (int leg = 0; leg < kNumLegs; ++leg) out->foot_force_raw[leg] = FootForce(truth, leg);
}

const SensorMeasurement& SensorModel::Measure(const PlantSample& truth) {
  constexpr std::uint64_t kLine = kMaxSensorDelayPeriods + 1;
  SensorMeasurement& now = line_[count_ % kLine];
  MeasureNow(truth, &now);  // the draws go on, stuck or not: the stream stays the seed's
  if (settings_.imu_stuck_at >= 0.0 && truth.time >= settings_.imu_stuck_at && count_ > 0) {
    const SensorMeasurement& last = line_[(count_ - 1) % kLine];
    now.imu_quat_WI = last.imu_quat_WI;
    now.imu_gyro_B = last.imu_gyro_B;
    now.imu_accel_B = last.imu_accel_B;
  }
  ++count_;
  const std::uint64_t delay =
      std::min<std::uint64_t>(static_cast<std::uint64_t>(settings_.delay_periods), count_ - 1);
  return line_[(count_ - 1 - delay) % kLine];
}

}  // namespace quadmpc::sim
