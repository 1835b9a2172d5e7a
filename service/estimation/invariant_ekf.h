// A right-invariant extended Kalman filter over the trunk's orientation, velocity and
// position and the four foot positions, with the IMU as process input and the leg
// kinematics as measurement (Hartley, Ghaffari, Eustice, Grizzle 2020, "Contact-aided
// invariant extended Kalman filtering for robot state estimation", IJRR 39(4)).
//
//   state   X = (R_WB, v, p, d_0 .. d_3) in SE_{2+4}(3), and the IMU's biases b_g, b_a
//           (body frame, outside the group: the "imperfect IEKF")
//   error   X = Exp(ξ) X̂ (right-invariant, world frame), b = b̂ + ζ;
//           ξ = [θ (3), v (3), p (3), d_0 .. d_3 (12)], ζ = [b_g (3), b_a (3)]: 27 states
//   predict R ← R Exp((ω_m − b_g) dt), a_W = R (a_m − b_a) + g,
//           v ← v + a_W dt, p ← p + v dt + a_W dt²/2, a stance foot d ← d + v_roll dt;
//           P ← Φ (P + Ad_X̂ Q Ad_X̂ᵀ dt) Φᵀ, Φ = I + A dt + (A dt)²/2 with the linearised
//           error dynamics A (θ̇ = −R b_g, v̇ = g× θ − v×R b_g − R b_a, ṗ = v − p×R b_g,
//           ḋ = v_roll× θ − d×R b_g); Q = diag(gyro², accel², 0, foot², walks²)
//   measure per stance foot i (rows switched off for the others):
//           R̂ p_BFi − (d̂_i − p̂) = ξ_di − ξ_p                   leg kinematics (3)
//           v_roll,i − R̂ (v_BFi − b̂_g × p_BFi) − v̂ = ξ_v      trunk velocity (3)
//           r − compression_i − d̂_iz = ξ_diz + (θ × d̂_i)_z       on the ground plane (1)
//           (the first two are of the invariant form X⁻¹ b: their H is constant),
//   v = 0 while stationary with fewer than two feet down (3), and the AHRS's heading
//   (and, if configured, tilt), Log(R_AHRS R̂ᵀ) = θ (3).
//   correct X̂ ← Exp(δξ) X̂, b̂ ← b̂ + δζ, [δξ; δζ] = K z.
//
// Yaw (and the gyro's z bias while level) cannot be observed from the IMU and the legs;
// the AHRS's heading keeps it (noise.ahrs_heading). Roll and pitch are observed through
// gravity (the accelerometer's integral against the legs' velocity) and the feet on the
// ground plane; the AHRS's tilt may be measured as well (noise.ahrs_tilt).
//
// A foot not in contact (or slipping: SlippingFeet) is put where the kinematics say,
// d = p̂ + R̂ p_BF: its error is then the trunk's, ξ_d = ξ_p + R̂ n (n the kinematics'
// noise), so its rows and columns of P are copied from p's (the paper's augmentation);
// its next touchdown anchors it there.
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

class InvariantEkf {
 public:
  static constexpr int kStates = 27;
  static constexpr int kRows = 34;  ///< 4 × 7 per foot + 3 zero velocity + 3 AHRS.

  InvariantEkf(const InvariantEkfNoise& noise, double slip_velocity, double foot_radius);

  /// Starts at trunk position p and orientation R_WB (velocity and biases 0) with the feet
  /// where the kinematics put them.
  void Reset(const Eigen::Vector3d& p, const Eigen::Matrix3d& R_WB, const LegMeasurement& legs);

  /// Integrates the IMU's rate gyro_B (rad/s) and specific force accel_B (m/s², both
  /// trunk frame, as measured) over dt (s); the feet in contact roll along
  /// (legs.v_roll_W).
  void Predict(const Eigen::Vector3d& gyro_B, const Eigen::Vector3d& accel_B,
               const LegMeasurement& legs, double dt);

  /// Corrects with the legs, the AHRS's orientation R_ahrs (heading, and tilt if
  /// configured) and zero velocity when `stationary`.
  const Innovation& Update(const LegMeasurement& legs, const Eigen::Matrix3d& R_ahrs,
                           bool stationary);

  const Eigen::Matrix3d& rotation() const { return R_; }
  const Eigen::Vector3d& position() const { return p_; }
  const Eigen::Vector3d& velocity() const { return v_; }
  const Eigen::Vector3d& foot(int leg) const { return d_[leg]; }
  /// The gyro's estimated bias, trunk frame, rad/s.
  const Eigen::Vector3d& gyro_bias() const { return gyro_bias_; }
  /// The accelerometer's estimated bias, trunk frame, m/s².
  const Eigen::Vector3d& accel_bias() const { return accel_bias_; }
  /// Covariance of [θ, v, p, d_0 .. d_3, b_g, b_a] (right-invariant error, world frame).
  const Eigen::Matrix<double, kStates, kStates>& covariance() const { return P_; }
  std::int64_t slips() const { return slips_; }

 private:
  using StateMatrix = Eigen::Matrix<double, kStates, kStates>;
  using RowVector = Eigen::Matrix<double, kRows, 1>;
  /// P ← Φ (P + Q dt) Φᵀ at the estimate before the step.
  void PropagateCovariance(const LegMeasurement& legs, double dt);
  /// The rows of stance foot `leg` (leg kinematics, velocity, ground plane).
  void FootRows(int leg, const LegMeasurement& legs, const Eigen::Vector3d& v_by_leg);
  /// The AHRS's heading and tilt and, when `stationary`, zero velocity.
  void ImuRows(const Eigen::Matrix3d& R_ahrs, bool stationary);
  /// Foot `leg` where the kinematics put it, its error the trunk's (see above).
  void Reanchor(int leg, const Eigen::Vector3d& p_BF);
  /// X̂ ← Exp(δξ) X̂, b̂ ← b̂ + δζ.
  void Correct(const Eigen::Matrix<double, kStates, 1>& delta);

  InvariantEkfNoise noise_;
  double slip_velocity_;
  double foot_radius_;
  Eigen::Matrix3d R_ = Eigen::Matrix3d::Identity();
  Eigen::Vector3d v_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d p_ = Eigen::Vector3d::Zero();
  std::array<Eigen::Vector3d, 4> d_{};
  Eigen::Vector3d gyro_bias_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d accel_bias_ = Eigen::Vector3d::Zero();
  StateMatrix P_ = StateMatrix::Identity();
  // Workspace of Predict and Update (members: no allocation, no large stack frames).
  StateMatrix Phi_;
  StateMatrix Ad_;
  StateMatrix work_;
  Eigen::Matrix<double, kRows, kStates> H_;
  RowVector z_;
  RowVector r_;
  Eigen::Matrix<double, kStates, kRows> PHt_;
  Eigen::Matrix<double, kRows, kRows> S_;
  Eigen::LLT<Eigen::Matrix<double, kRows, kRows>> llt_;
  Eigen::Matrix<double, kStates, 1> delta_;
  Innovation innovation_;
  double sum_p_ = 0.0, sum_v_ = 0.0;  ///< Squared innovations of this update.
  std::int64_t slips_ = 0;
};

}  // namespace quadmpc::estimation
