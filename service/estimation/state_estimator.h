// The state estimator: from what a real A1 senses (SensorSample) to the trunk state the
// controller steps on.
//
//   orientation, body rates   kf, bias_kf: the IMU's AHRS quaternion and gyro, as they
//                             are (roll and pitch are referenced to gravity; the yaw
//                             drifts, and with it the estimator's world frame);
//                             inekf: the filter's orientation (gyro-integrated, roll and
//                             pitch observed through gravity and the legs and corrected
//                             by the AHRS's, the heading held to the AHRS's) and the gyro
//                             less its estimated bias
//   contacts                  ContactEstimator: foot force + the gait schedule's prior
//   position, velocity        BaseKalmanFilter (kf, bias_kf) or InvariantEkf (inekf): IMU
//                             in, leg kinematics of the feet in contact as measurement
//   delay                     the estimate handed out is extrapolated by sensor_delay
//                             (gyro for the attitude, v and the IMU's acceleration for
//                             position and velocity), to when the command applies;
//                             the contacts are not: they say how old they are
//                             (contact_age = sensor_delay), and the gait scheduler
//                             dates a sensed touchdown back by it
//   health                    converging for divergence.converge_time after a (re)start;
//                             diverged when the RMS innovations stay beyond their bounds
//                             for divergence.max_time (the controller then damps and the
//                             estimator restarts)
//
// The start: trunk at x = y = 0, level with the lowest foot on the ground (z from the
// kinematics), at rest. Step() expects plausible samples with increasing time (the
// border, StateGate, rejects the others first).
//
// Allocation: the constructor allocates nothing either; Step() and Reset() do not
// allocate (tests/service/estimation proves it with a malloc-hooking counter).
// Not thread-safe.
#pragma once

#include <array>
#include <cstdint>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "service/estimation/base_kalman_filter.h"
#include "service/estimation/contact_estimator.h"
#include "service/estimation/estimation_settings.h"
#include "service/estimation/estimator_report.h"
#include "service/estimation/invariant_ekf.h"
#include "service/estimation/sensor_sample.h"
#include "service/model/robot_description.h"

namespace quadmpc::estimation {

/// The estimated trunk state, world frame W of the estimator.
struct StateEstimate {
  double time = 0.0;
  Eigen::Vector3d p_WB = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_WB = Eigen::Quaterniond::Identity();
  Eigen::Vector3d v_WB_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d w_WB_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d w_WB_B = Eigen::Vector3d::Zero();
  std::array<bool, 4> contact{false, false, false, false};
  /// How long before `time` the contacts were as `contact` says, s: they are not carried
  /// ahead like the state (sensor_delay).
  double contact_age = 0.0;
  std::array<double, 4> foot_force{0.0, 0.0, 0.0, 0.0};  ///< Calibrated, N.
};

class StateEstimator {
 public:
  StateEstimator(const model::RobotDescription& robot, const EstimationSettings& settings);

  /// Starts again at the next sample (new session, stale input, divergence); counted.
  void Reset();

  /// One sample. `prior`: what the gait schedule expects of each leg now.
  const StateEstimate& Step(const SensorSample& s, const ContactPrior& prior);

  /// Calibrated foot force of `raw` (N), with the current offsets (for the border check
  /// before Step()).
  double CalibratedForce(int leg, double raw) const { return contacts_.Calibrate(leg, raw); }

  const StateEstimate& estimate() const { return estimate_; }
  const EstimatorReport& report() const { return report_; }
  /// The linear KF (kf, bias_kf; idle with inekf).
  const BaseKalmanFilter& filter() const { return filter_; }
  /// The invariant EKF (inekf; idle otherwise).
  const InvariantEkf& invariant_filter() const { return inekf_; }
  const ContactEstimator& contacts() const { return contacts_; }

 private:
  void Kinematics(const SensorSample& s, const Eigen::Matrix3d& R_WB);
  void Start(const SensorSample& s, const Eigen::Matrix3d& R_WB);
  bool invariant() const { return settings_.filter == Filter::kInvariant; }
  /// Predict and update of the filter in use, then Extrapolate.
  const Innovation& StepKalman(const SensorSample& s, const Eigen::Matrix3d& R_WB, double dt,
                               bool stationary);
  const Innovation& StepInvariant(const SensorSample& s, const Eigen::Matrix3d& R_ahrs, double dt,
                                  bool stationary);
  /// The estimate handed out: the filter's (time, body rate w_B, attitude, p, v and the
  /// acceleration a_W, world, gravity removed), carried sensor_delay ahead.
  void Extrapolate(double time, const Eigen::Vector3d& w_B, const Eigen::Quaterniond& q_WB,
                   const Eigen::Vector3d& p, const Eigen::Vector3d& v, const Eigen::Vector3d& a_W);
  void UpdateHealth(double time, double dt, const Innovation& innovation);

  const model::RobotDescription& robot_;
  EstimationSettings settings_;
  ContactEstimator contacts_;
  BaseKalmanFilter filter_;
  InvariantEkf inekf_;
  LegMeasurement legs_;
  std::array<double, 4> calf_vertical_{1.0, 1.0, 1.0, 1.0};  ///< knee-to-foot axis, −z component
  StateEstimate estimate_;
  EstimatorReport report_;
  bool started_ = false;
  double start_time_ = 0.0;
  double last_time_ = 0.0;
  double beyond_bounds_s_ = 0.0;  ///< How long the innovations have been beyond their bounds.
};

}  // namespace quadmpc::estimation
