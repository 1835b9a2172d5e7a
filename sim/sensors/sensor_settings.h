// Settings of the simulated A1 sensors (SensorModel): what a real A1's low-level state
// carries, with its imperfections. Everything needs a new SensorModel to change.
//
// Defaults are A1-like; where they come from (README "Sensor model"):
// - IMU white noise: Bosch BMI088-class MEMS IMU (gyro 0.014 deg/s/sqrt(Hz), Bosch
//   Sensortec; accelerometer 175 ug/sqrt(Hz), BMI088 data sheet). The A1 has a 6-axis
//   IMU without magnetometer (Unitree, unitree_legged_sdk issue #38), so its AHRS yaw
//   drifts.
// - Bias random walks: the EuRoC MAV data set's ADIS16448 calibration (gyro 1.94e-5
//   rad/s^2/sqrt(Hz), accelerometer 3.0e-3 m/s^3/sqrt(Hz)), a MEMS IMU of the same class.
// - Yaw drift: a 6-axis AHRS drifts 1-2 deg/min on a standing humanoid (IHMC/Valkyrie,
//   ihmc-open-robotics-software issue #21); we take 0.5 deg/min, a better-tuned AHRS on a
//   small robot.
// - Encoder: the Unitree A1 motor reports the rotor angle in steps of 2 pi / 16384 (motor
//   protocol, Pos scaled by 16384 / 2 pi) through a 9.1:1 gearbox: 4.2e-5 rad at the joint.
// - Foot force: the A1's LowState footForce is int16 raw counts, uncalibrated: unloaded
//   feet read a few to -20 counts (forum logs), contact thresholds on Go1 are ~200 counts.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace quadmpc::sim {

/// Longest sensor delay a SensorModel supports [control periods].
inline constexpr int kMaxSensorDelayPeriods = 10;

struct SensorSettings {
  /// false = perfect sensors: exact IMU quaternion, gyro, accelerometer, exact q, qd, tau,
  /// foot_force_raw = foot_force_gain × the true normal force (offset 0, no spread, no calf
  /// projection, not rounded): perfectly calibrated at the nominal gain.
  /// The delay still applies.
  bool noise = true;
  /// Sensor delay [control periods], in [0, kMaxSensorDelayPeriods]: sample k carries the
  /// measurement of period k - delay (the first samples carry the oldest there is).
  int delay_periods = 1;
  /// Seed of every random draw; the same seed (and input) gives bit-identical output.
  std::uint64_t seed = 1;

  /// Gyro white noise density [rad/s/sqrt(Hz)], in [0, 0.01]; per-sample std =
  /// density * sqrt(rate). 2.44e-4 = 0.014 deg/s/sqrt(Hz).
  double gyro_noise_density = 2.44e-4;
  /// Gyro bias random walk [rad/s/sqrt(s)], in [0, 0.01].
  double gyro_bias_random_walk = 2.0e-5;
  /// Std of each gyro axis' bias at start [rad/s], in [0, 0.1] (the residual after the
  /// robot's boot calibration).
  double gyro_bias_initial = 1.0e-3;
  /// Accelerometer white noise density [m/s^2/sqrt(Hz)], in [0, 0.1]. 1.72e-3 = 175 ug/sqrt(Hz).
  double accel_noise_density = 1.72e-3;
  /// Accelerometer bias random walk [m/s^2/sqrt(s)], in [0, 0.1].
  double accel_bias_random_walk = 3.0e-3;
  /// Std of each accelerometer axis' bias at start [m/s^2], in [0, 1].
  double accel_bias_initial = 0.05;

  /// AHRS roll and pitch white noise, std per axis and sample [rad], in [0, 0.1]. Roll and
  /// pitch are referenced to gravity: they do not drift.
  double tilt_noise = 1.7e-3;
  /// AHRS yaw drift rate [rad/s], in [0, 0.01]; its sign is drawn from the seed.
  /// 1.4544e-4 = 0.5 deg/min.
  double yaw_drift_rate = 1.4544e-4;
  /// AHRS yaw random walk [rad/sqrt(s)], in [0, 0.01], on top of the drift.
  double yaw_random_walk = 1.0e-4;

  /// Joint encoder step [rad], in [0, 0.01]; 0 = no quantization. qd is the finite
  /// difference of the quantized q over one control period. 4.214e-5 = 2 pi / (16384 * 9.1).
  double encoder_resolution = 4.214e-5;
  /// White noise on the estimated joint torque, std [N m], in [0, 10].
  double torque_noise = 0.1;

  /// Mean foot force sensor gain [counts/N], in (0, 1000].
  double foot_force_gain = 5.0;
  /// Relative std of each foot's gain around foot_force_gain, in [0, 0.5].
  double foot_force_gain_spread = 0.1;
  /// Std of each foot's offset (the unloaded reading) [counts], in [0, 1000].
  double foot_force_offset = 20.0;
  /// White noise per sample, std [counts], in [0, 1000].
  double foot_force_noise = 3.0;
  /// The sensor reads the ground force along the calf axis (knee to foot): the reading
  /// scales with cos(calf angle from vertical), so it depends on the leg's pose at contact.
  /// false: it reads the normal force itself.
  bool foot_force_along_calf = true;

  /// A fault to inject: from this sim time on [s] the IMU (AHRS quaternion, gyro,
  /// accelerometer) repeats its last reading bit for bit, as a hung IMU bus does; the
  /// other sensors go on. In [-1, 1e6]; < 0 = never (the default).
  double imu_stuck_at = -1.0;

  /// One message per bad field ("tilt_noise must be in [0, 0.1], got -1"); empty if valid.
  std::vector<std::string> Validate() const;
  /// One short line: "noise on, delay 1, seed 1, gyro 2.44e-04 rad/s/rtHz ...".
  std::string Describe() const;
};

}  // namespace quadmpc::sim
