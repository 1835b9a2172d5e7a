// SensorModel: what the A1's sensors report, given the plant's ground truth (PlantSample).
//
// Per control period (Measure), with period dt and rate 1/dt, for the settings s:
//   gyro_B   = w_true + b_g + n,  n ~ N(0, (s.gyro_noise_density * sqrt(rate))^2) per axis,
//              b_g += s.gyro_bias_random_walk * sqrt(dt) * N(0, 1) each period,
//              b_g(0) ~ N(0, s.gyro_bias_initial^2)
//   accel_B  = f_true + b_a + n   (likewise, specific force)
//   quat_WI  = Rz(e_yaw) * R_true * Rx(n_roll) * Ry(n_pitch): roll and pitch with white noise
//              (s.tilt_noise) and no drift (referenced to gravity); a yaw error
//              e_yaw += d * dt + s.yaw_random_walk * sqrt(dt) * N(0, 1), d = +-s.yaw_drift_rate
//              (sign from the seed). Premultiplying by Rz leaves the gravity direction
//              in the body frame, so roll and pitch are unchanged by it.
//   q        = round(q_true / s.encoder_resolution) * s.encoder_resolution
//   qd       = (q_k - q_{k-1}) / dt, the finite difference of the quantized q (the first
//              period: the true qd)
//   tau_est  = tau_true + N(0, s.torque_noise^2)
//   foot_force_raw[i] = round(o_i + g_i * N_i * c_i + N(0, s.foot_force_noise^2)), counts,
//              clamped to int16: N_i the ground normal force [N], o_i ~ N(0, s.foot_force_offset^2)
//              and g_i = s.foot_force_gain (1 + s.foot_force_gain_spread N(0, 1)) per foot,
//              c_i = the vertical component of the unit calf axis (knee to foot reversed,
//              foot_force_along_calf) or 1. Friction is not read.
// Without noise (s.noise false) every value is the true one, foot_force_raw = N_i [N].
// The output is delayed by s.delay_periods periods: Measure() number k returns the
// measurement of period k - delay (the first ones the oldest there is).
// A stuck IMU (s.imu_stuck_at >= 0): from truth.time >= imu_stuck_at on, a measurement
// repeats the previous one's IMU fields (before the delay); the random draws go on.
//
// Random numbers: a std::mt19937_64 seeded with s.seed and our own Box-Muller transform,
// drawn in a fixed order, so a seed gives the same stream on every standard library.
// Allocation: only the constructor allocates; Measure() does not. Not thread-safe.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <array>
#include <cstdint>
#include <random>

#include "sim/plant/plant_types.h"
#include "sim/sensors/sensor_settings.h"

namespace quadmpc::sim {

/// One period's sensor readings (SensorState's payload).
struct SensorMeasurement {
  Eigen::Quaterniond imu_quat_WI =
      Eigen::Quaterniond::Identity();                     ///< AHRS orientation (w, x, y, z)
  Eigen::Vector3d imu_gyro_B = Eigen::Vector3d::Zero();   ///< [rad/s], IMU frame
  Eigen::Vector3d imu_accel_B = Eigen::Vector3d::Zero();  ///< specific force [m/s^2], IMU frame
  JointVector q = JointVector::Zero();                    ///< [rad]
  JointVector qd = JointVector::Zero();                   ///< [rad/s]
  JointVector tau_est = JointVector::Zero();              ///< [N m]
  Eigen::Vector4d foot_force_raw =
      Eigen::Vector4d::Zero();  ///< counts (noise off: nominal gain × N)
};

class SensorModel {
 public:
  /// period: control period [s], > 0. Throws std::invalid_argument listing every bad
  /// setting (SensorSettings::Validate) or a bad period. Starts as Reset() does.
  SensorModel(const SensorSettings& settings, double period);

  /// Back to the start of the seed's stream: new biases, offsets and gains as at
  /// construction, empty delay line.
  void Reset();

  /// Measures `truth` (this period's plant sample) and returns the measurement the
  /// sensors deliver now (delay_periods old). The reference stays valid until the next
  /// call. Uses truth's time, imu_*, q, qd, tau, foot_normal_force, p_WF and p_WK.
  const SensorMeasurement& Measure(const PlantSample& truth);

  const SensorSettings& settings() const { return settings_; }
  double period() const { return period_; }
  /// Current errors, for tests and plots: gyro and accelerometer bias, AHRS yaw error [rad],
  /// the signed yaw drift rate [rad/s], per-foot offset [counts] and gain [counts/N].
  const Eigen::Vector3d& gyro_bias() const { return gyro_bias_; }
  const Eigen::Vector3d& accel_bias() const { return accel_bias_; }
  double yaw_error() const { return yaw_error_; }
  double yaw_drift_rate() const { return yaw_drift_rate_; }
  const Eigen::Vector4d& foot_force_offset() const { return foot_force_offset_; }
  const Eigen::Vector4d& foot_force_gain() const { return foot_force_gain_; }

 private:
  /// N(0, 1) from rng_ (Box-Muller, the second value of each pair kept for the next call).
  double Gaussian();
  /// A Vector3d of N(0, std^2).
  Eigen::Vector3d Gaussian3(double std);
  /// This period's measurement, undelayed, into *out.
  void MeasureNow(const PlantSample& truth, SensorMeasurement* out);
  /// foot_force_raw of one foot.
  double FootForce(const PlantSample& truth, int leg);

  SensorSettings settings_;
  double period_;
  std::mt19937_64 rng_;
  bool have_spare_ = false;
  double spare_ = 0.0;
  Eigen::Vector3d gyro_bias_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_bias_ = Eigen::Vector3d::Zero();
  double yaw_error_ = 0.0;
  double yaw_drift_rate_ = 0.0;
  Eigen::Vector4d foot_force_offset_ = Eigen::Vector4d::Zero();
  Eigen::Vector4d foot_force_gain_ = Eigen::Vector4d::Ones();
  JointVector last_q_ = JointVector::Zero();  ///< quantized q of the previous period
  /// The delay line: the last delay_periods + 1 measurements, by count % size.
  std::array<SensorMeasurement, kMaxSensorDelayPeriods + 1> line_{};
  std::uint64_t count_ = 0;  ///< measurements taken since Reset()
};

}  // namespace quadmpc::sim
