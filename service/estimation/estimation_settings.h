// Settings of the state estimator (the `estimation:` section of the controller's YAML;
// validated with the rest of ControllerSettings, in service/control/controller_settings.cc).
// Defaults are for the A1 with the sim's default sensor model (sim/README.md).
#pragma once

#include <array>
#include <cstdint>
#include <string_view>

namespace quadmpc::estimation {

/// What the controller steps on.
enum class Source : std::uint8_t {
  kSensors,      ///< The estimator, from SensorState (what a real robot has).
  kGroundTruth,  ///< The simulator's RobotState as it is (oracle mode, for comparison).
};
std::string_view ToString(Source source);
/// "sensors" / "ground_truth"; false for anything else.
bool ParseSource(std::string_view text, Source* out);

/// Which filter estimates the trunk's state.
enum class Filter : std::uint8_t {
  kKalman,      ///< "kf": p, v and four feet (18 states), MIT Cheetah 3 style (BaseKalmanFilter).
  kBiasKalman,  ///< "bias_kf": the same plus the accelerometer's bias, body frame (21 states).
  /// "inekf": right-invariant EKF over R, v, p, four feet and the gyro's and the
  /// accelerometer's biases (27 error states; Hartley et al. 2020; InvariantEkf): the
  /// orientation is the filter's, not the AHRS's.
  kInvariant,
};
std::string_view ToString(Filter filter);
/// "kf" / "bias_kf" / "inekf"; false for anything else.
bool ParseFilter(std::string_view text, Filter* out);

/// Standard deviations of the linear Kalman filter (trunk position and velocity, four foot
/// positions; the IMU's acceleration drives it, leg kinematics measure it).
struct KalmanNoise {
  double accel = 0.5;                  ///< Process: acceleration, m/s² (white, per step).
  double position = 0.001;             ///< Process: trunk position, m per step.
  double foot = 0.002;                 ///< Process: a stance foot creeping, m per step.
  double kinematics_position = 0.003;  ///< Measurement: foot relative to trunk, m.
  double kinematics_velocity = 0.08;   ///< Measurement: trunk velocity from a stance foot, m/s.
  /// Measurement: stance foot on the ground plane z = 0, m: how far the ground under a
  /// foot may be off that plane (0.02: a 2 cm step).
  double foot_height = 0.02;
  double zero_velocity = 0.02;  ///< Measurement while stationary with < 2 feet down, m/s.
  /// bias_kf only. Process: the accelerometer bias' random walk, m/s²/√s (the sim's 3e-3,
  /// EuRoC's ADIS16448: sim/README.md).
  double accel_bias_walk = 3e-3;
  /// bias_kf only. The bias' std at a start, m/s² (the sim draws 0.05 per axis).
  double accel_bias_initial = 0.1;
};

/// Noise of the invariant EKF (filter inekf). Process noise as spectral densities (the
/// white noise driving the continuous model), measurement noise as standard deviations.
/// The IMU's figures are the sim's sensors' (sim/README.md: BMI088-class white noise,
/// EuRoC ADIS16448 bias walks) inflated for what the model leaves out; the legs' as the
/// linear KF's (KalmanNoise).
struct InvariantEkfNoise {
  /// Process: gyro white noise, rad/s/√Hz (the sim's 2.44e-4, × 4).
  double gyro = 1e-3;
  /// Process: accelerometer white noise, m/s²/√Hz: the sim's 1.72e-3 × 6 for the trunk's
  /// unmodelled shaking and the IMU's offset from the trunk's origin (tuned on
  /// bench/estimation/accuracy.py with sensor seed 4, which the reported seeds are not).
  double accel = 0.01;
  /// Process: a stance foot creeping (rolling not modelled, the ground's give), m/s/√Hz
  /// (0.005 to 0.05 measured alike on the bench).
  double foot = 0.02;
  /// Process: the gyro's bias random walk, rad/s/√s (the sim's 2e-5).
  double gyro_bias_walk = 2e-5;
  /// Process: the accelerometer's bias random walk, m/s²/√s (the sim's 3e-3).
  double accel_bias_walk = 3e-3;
  /// The gyro's bias std at a start, rad/s (the sim's 1e-3 residual of a boot calibration).
  double gyro_bias_initial = 2e-3;
  /// The accelerometer's bias std at a start, m/s² (the sim draws 0.05).
  double accel_bias_initial = 0.1;
  /// The orientation's std at a start (started from the AHRS: the sim's tilt noise is
  /// 1.7e-3 per sample), rad.
  double orientation_initial = 0.02;
  /// Measurement: foot relative to the trunk (leg kinematics, trunk frame), m.
  double kinematics_position = 0.003;
  /// Measurement: the trunk's velocity from a stance foot, m/s.
  double kinematics_velocity = 0.08;
  /// Measurement: a stance foot on the ground plane, m (the KF's 0.005 left the height
  /// 0.1-0.2 mm worse on the bench, seed 4).
  double foot_height = 0.002;
  /// Measurement while stationary with < 2 feet down, m/s.
  double zero_velocity = 0.02;
  /// Measurement: the AHRS heading (yaw, which the IMU and the legs cannot observe), rad
  /// per sample; 0 = not measured (the heading then drifts with the gyro's z bias, up to
  /// 3.4 deg/min at the sim's 1e-3 rad/s, against the AHRS's 0.5 deg/min).
  double ahrs_heading = 0.02;
  /// Measurement: the AHRS roll and pitch, rad per sample (the sim's tilt noise 1.7e-3,
  /// × 3); 0 = not measured: the filter's own, from the gyro, gravity and the legs (12-26 %
  /// more velocity error on the bench).
  double ahrs_tilt = 0.005;
};

/// Foot contact from the raw foot force and the gait schedule.
struct ContactSettings {
  /// Raw reading of an unloaded foot, per foot FR, FL, RR, RL (sensor counts); tracked
  /// online in mid-swing when offset_tracking_time > 0.
  std::array<double, 4> force_offset{0.0, 0.0, 0.0, 0.0};
  /// Newtons per count, per foot, > 0. 0.2 = the inverse of the sim's nominal 5 counts/N
  /// (sim/README.md, "Sensor model"); a robot's own calibration goes here.
  std::array<double, 4> force_gain{0.2, 0.2, 0.2, 0.2};
  double force_on_stance = 8.0;  ///< N: contact begins, for a leg the schedule has down.
  double force_on_swing = 25.0;  ///< N: contact begins, for a leg the schedule has in the air.
  double force_off = 4.0;        ///< N: contact ends (below both thresholds: hysteresis).
  /// Time constant of the offset tracking in mid-swing, s (the readings of a foot's first
  /// this long in mid-swing are averaged); 0 = the offset stays fixed.
  double offset_tracking_time = 0.1;
  /// The sensor reads the ground force along the calf (the A1's foot sensor; the sim's
  /// model): the reading is divided by the calf's vertical component (at least 0.5), so
  /// a foot landing far ahead with its calf steep is not read light (a rear foot at
  /// 1.5 m/s carried 30 N for 30 ms unseen). false: the reading is the normal force.
  bool force_along_calf = true;
};

/// When the estimate is not trusted.
struct DivergenceSettings {
  /// A stance foot whose velocity differs from the median of the feet in contact by more
  /// than this slips: it is left out of this update (m/s).
  double slip_velocity = 0.5;
  /// RMS innovations beyond these for `max_time` → diverged (fault, damp, restart).
  double max_velocity_innovation = 0.35;  ///< m/s
  double max_position_innovation = 0.04;  ///< m
  double max_time = 0.2;                  ///< s
  /// After a start or reset the estimate is "converging" this long, s.
  double converge_time = 0.2;
};

struct EstimationSettings {
  Source source = Source::kSensors;
  /// bias_kf: the accelerometer's bias estimated too (bench/estimation/accuracy.py, 3
  /// seeds: velocity RMS 0.010 vs 0.017 m/s at 0.5 m/s, 0.015 vs 0.022 at 1.0 m/s).
  /// Not inekf: half bias_kf's velocity error, but the height estimate and the tracking
  /// of vx and height are no better (README, "State estimation").
  Filter filter = Filter::kBiasKalman;
  KalmanNoise noise;        ///< kf and bias_kf
  InvariantEkfNoise inekf;  ///< inekf
  ContactSettings contact;
  DivergenceSettings divergence;
  /// Stationary (zero-velocity pseudo-measurement when fewer than two feet are down):
  /// |gyro| below this (rad/s) and | |accel| − g | below stationary_accel (m/s²).
  double stationary_gyro = 0.1;
  double stationary_accel = 0.5;
  /// The IMU repeating bit-identical readings this many samples in a row is a stuck
  /// sensor (rejected at the border); 0 = not checked.
  int stuck_imu_samples = 50;
  /// How old the sensors' data is when the command answering it takes effect (s, in
  /// [0, 0.05]): the estimate handed to the controller is extrapolated by it (attitude by
  /// the gyro, position and velocity by the velocity and the IMU's acceleration); the
  /// filter itself stays at the measurement's time, and the contacts are handed on as
  /// this old (StateEstimate::contact_age: the gait scheduler dates a sensed touchdown
  /// back by it). 0.002 = the sim's one control period of delay (sim/README.md,
  /// `sensor_delay`); 0 = not compensated.
  double sensor_delay = 0.002;
  /// Effective Hertz modulus E* of a loaded foot on the ground (Pa, 0 = rigid): a foot
  /// pressed with force F sits δ = (3F / (4 E* √r))^(2/3) deeper than its radius r, and the
  /// foot-height measurement says so. 3.54e6 = the sim's default contact: 1e7 Pa on both
  /// surfaces, combined as Simbody does, E* = (E^(2/3) / 2)^(3/2) = E / 2^(3/2)
  /// (tests/sim/a1_plant_test.cc); a robot's rubber feet are calibrated (the trunk's
  /// height at stand against a tape). Uncompensated, the sim's trot was estimated 2.1 mm
  /// high.
  double foot_contact_modulus = 3.54e6;
};

}  // namespace quadmpc::estimation
