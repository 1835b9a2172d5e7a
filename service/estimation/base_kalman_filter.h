// A linear Kalman filter over the trunk's position and velocity and the four foot
// positions, all in the estimator's world frame (MIT Cheetah 3 style; Bledt et al. 2018):
//
//   state  x = [p (3), v (3), p_F0 .. p_F3 (12), b (3)]                    21 states
//   predict  p += v dt + a dt²/2,  v += a dt,  feet stay,  b stays  (a = R_WB (a_m − b) − g:
//            the IMU's acceleration in world, gravity and the estimated bias removed; the
//            orientation comes from the IMU's AHRS)
//   b is the accelerometer's bias (body frame). It is estimated only with
//   `estimate_accel_bias` (filter bias_kf): then ∂v/∂b = −R_WB dt, ∂p/∂b = −R_WB dt²/2 and
//   b walks with noise.accel_bias_walk. Without it b stays 0 with zero covariance, and the
//   filter is the 18-state KF exactly.
//   measure, per stance foot i (28 rows in all, unused rows switched off):
//     p_Fi − p = R_WB p_BFi(q)                 leg kinematics (3)
//     v = −R_WB (ω_B × p_BFi + J_i(q) q̇_i) + v_roll,i   the foot rolls without slipping (3)
//     z_Fi = foot radius − compression_i       the foot is on the ground plane z = 0 (1)
//   and, while stationary with fewer than two feet down, v = 0 (3).
//   The feet are spheres: p_F is the sphere's centre, which a rolling foot carries along
//   at v_roll = ω_calf × (0, 0, r) (the calf's angular velocity, world). Leaving that out
//   under-estimated a 0.4 m/s trot by 5 % (the calf turns ~0.25 rad per stance: r · 0.25
//   = 5 mm of a 72 mm step).
//
// A foot not in contact is not measured: its state follows the kinematics, uncorrelated,
// so it is anchored afresh by its next touchdown. A stance foot whose velocity differs from
// the median of the feet in contact by more than `slip_velocity` slips: it is left out of
// this update and re-anchored (counted). (Against the median, not against the estimate:
// an estimate that is off must still be corrected by the feet that agree.)
//
// Allocation: none (fixed-size matrices). Not thread-safe.
#pragma once

#include <array>
#include <cstdint>

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "service/estimation/estimation_settings.h"
#include "service/estimation/leg_measurement.h"

namespace quadmpc::estimation {

class BaseKalmanFilter {
 public:
  static constexpr int kStates = 21;
  static constexpr int kRows = 31;  ///< 4 × 7 per foot + 3 zero velocity.

  BaseKalmanFilter(const KalmanNoise& noise, double slip_velocity, double foot_radius,
                   bool estimate_accel_bias);

  /// Starts at trunk position p (velocity 0) with the feet where the kinematics put them.
  void Reset(const Eigen::Vector3d& p, const Eigen::Matrix3d& R_WB, const LegMeasurement& legs);

  /// Integrates the acceleration a_W (world, gravity and accel_bias() removed) over dt;
  /// the feet in contact roll along (legs.v_roll_W). R_WB: the orientation a_W was
  /// rotated with (the bias' Jacobian).
  void Predict(const Eigen::Vector3d& a_W, const Eigen::Matrix3d& R_WB, const LegMeasurement& legs,
               double dt);

  /// Corrects with the legs (and zero velocity when `stationary`).
  const Innovation& Update(const Eigen::Matrix3d& R_WB, const LegMeasurement& legs,
                           bool stationary);

  Eigen::Vector3d position() const { return x_.segment<3>(0); }
  Eigen::Vector3d velocity() const { return x_.segment<3>(3); }
  Eigen::Vector3d foot(int leg) const { return x_.segment<3>(6 + 3 * leg); }
  /// The accelerometer's estimated bias, body frame, m/s² (0 unless estimated).
  Eigen::Vector3d accel_bias() const { return x_.segment<3>(kBias); }
  const Eigen::Matrix<double, kStates, kStates>& covariance() const { return P_; }
  std::int64_t slips() const { return slips_; }

 private:
  static constexpr int kBias = 18;
  using StateVector = Eigen::Matrix<double, kStates, 1>;
  using StateMatrix = Eigen::Matrix<double, kStates, kStates>;
  using RowVector = Eigen::Matrix<double, kRows, 1>;
  /// Foot `leg` follows the kinematics, with no memory (not in contact, or slipping).
  void Unanchor(int leg, const Eigen::Vector3d& p_foot_W);

  KalmanNoise noise_;
  double slip_velocity_;
  double foot_radius_;
  bool estimate_accel_bias_;
  StateVector x_ = StateVector::Zero();
  Eigen::Matrix<double, kStates, kStates> P_ = Eigen::Matrix<double, kStates, kStates>::Identity();
  // Workspace of Predict and Update (members: no allocation, no large stack frames).
  StateMatrix F_;
  StateMatrix FP_;
  Eigen::Matrix<double, kRows, kStates> H_;
  RowVector y_;
  RowVector r_;
  Eigen::Matrix<double, kStates, kRows> PHt_;
  Eigen::Matrix<double, kRows, kRows> S_;
  Eigen::LLT<Eigen::Matrix<double, kRows, kRows>> llt_;
  Innovation innovation_;
  std::int64_t slips_ = 0;
};

}  // namespace quadmpc::estimation
