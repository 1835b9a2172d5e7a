#include "service/estimation/invariant_ekf.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

#include "service/estimation/sensor_sample.h"

namespace quadmpc::estimation {
namespace {

// Where each error block sits in ξ, ζ.
constexpr int kTheta = 0;
constexpr int kV = 3;
constexpr int kP = 6;
constexpr int kFeet = 9;
constexpr int kGyroBias = 21;
constexpr int kAccelBias = 24;
constexpr int kFootRows = 7;
constexpr int kZeroVelocityRow = 4 * kFootRows;
constexpr int kAhrsRow = kZeroVelocityRow + 3;
/// Least trust in a foot's kinematics (its std × 20 at most), as the linear KF.
constexpr double kMinTrust = 0.05;
/// Initial std of the trunk's position and velocity, m and m/s (as the linear KF).
constexpr double kInitialPositionStd = 0.01;
constexpr double kInitialVelocityStd = 0.1;
const Eigen::Vector3d kGravity_W(0.0, 0.0, -kGravity);

constexpr int FootIndex(int leg) { return kFeet + 3 * leg; }
double Square(double v) { return v * v; }

Eigen::Matrix3d Skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return m;
}

/// SO(3) exponential of the rotation vector phi (rad).
Eigen::Matrix3d ExpSo3(const Eigen::Vector3d& phi) {
  const double angle = phi.norm();
  if (angle < 1e-12) return Eigen::Matrix3d::Identity() + Skew(phi);
  return Eigen::AngleAxisd(angle, phi / angle).toRotationMatrix();
}

/// SO(3) logarithm: the rotation vector of R (rad).
Eigen::Vector3d LogSo3(const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

/// The left Jacobian of SO(3), J(φ) = I + (1 − cos a)/a² φ× + (a − sin a)/a³ (φ×)², a = |φ|.
Eigen::Matrix3d LeftJacobianSo3(const Eigen::Vector3d& phi) {
  const double a = phi.norm();
  const Eigen::Matrix3d K = Skew(phi);
  if (a < 1e-6) return Eigen::Matrix3d::Identity() + 0.5 * K + K * K / 6.0;
  return Eigen::Matrix3d::Identity() + (1.0 - std::cos(a)) / (a * a) * K +
         (a - std::sin(a)) / (a * a * a) * K * K;
}

}  // namespace

InvariantEkf::InvariantEkf(const InvariantEkfNoise& noise, double slip_velocity, double foot_radius)
    : noise_(noise), slip_velocity_(slip_velocity), foot_radius_(foot_radius) {
  for (Eigen::Vector3d& d : d_) d.setZero();
}

void InvariantEkf::Reset(const Eigen::Vector3d& p, const Eigen::Matrix3d& R_WB,
                         const LegMeasurement& legs) {
  R_ = R_WB;
  v_.setZero();
  p_ = p;
  gyro_bias_.setZero();
  accel_bias_.setZero();
  P_.setZero();
  P_.diagonal().segment<3>(kTheta).setConstant(Square(noise_.orientation_initial));
  P_.diagonal().segment<3>(kV).setConstant(Square(kInitialVelocityStd));
  P_.diagonal().segment<3>(kP).setConstant(Square(kInitialPositionStd));
  P_.diagonal().segment<3>(kGyroBias).setConstant(Square(noise_.gyro_bias_initial));
  P_.diagonal().segment<3>(kAccelBias).setConstant(Square(noise_.accel_bias_initial));
  for (int leg = 0; leg < 4; ++leg) Reanchor(leg, legs.p_BF[leg]);
  slips_ = 0;
  innovation_ = Innovation{};
}

void InvariantEkf::Reanchor(int leg, const Eigen::Vector3d& p_BF) {
  const int i = FootIndex(leg);
  d_[leg] = p_ + R_ * p_BF;
  // ξ_d = ξ_p + R n: the rows and columns of p, and the kinematics' noise (isotropic, so
  // R n R ᵀ is too).
  P_.middleRows<3>(i) = P_.middleRows<3>(kP);
  P_.middleCols<3>(i) = P_.middleCols<3>(kP);
  P_.block<3, 3>(i, i) = P_.block<3, 3>(kP, kP);
  P_.block<3, 3>(i, i).diagonal().array() += Square(noise_.kinematics_position);
}

void InvariantEkf::Predict(const Eigen::Vector3d& gyro_B, const Eigen::Vector3d& accel_B,
                           const LegMeasurement& legs, double dt) {
  PropagateCovariance(legs, dt);
  const Eigen::Vector3d a_W = R_ * (accel_B - accel_bias_) + kGravity_W;
  p_ += dt * v_ + 0.5 * dt * dt * a_W;
  v_ += dt * a_W;
  R_ = R_ * ExpSo3(dt * (gyro_B - gyro_bias_));
  R_ = Eigen::Quaterniond(R_).normalized().toRotationMatrix();  // stays a rotation
  for (int leg = 0; leg < 4; ++leg) {
    if (legs.contact[leg]) d_[leg] += dt * legs.v_roll_W[leg];
  }
}

void InvariantEkf::PropagateCovariance(const LegMeasurement& legs, double dt) {
  // Φ = I + A dt + (A dt)²/2, closed form (A's state block is nilpotent).
  const Eigen::Matrix3d g_x = Skew(kGravity_W);
  const Eigen::Matrix3d v_x = Skew(v_);
  Phi_.setIdentity();
  Phi_.block<3, 3>(kV, kTheta) = dt * g_x;
  Phi_.block<3, 3>(kP, kTheta) = 0.5 * dt * dt * g_x;
  Phi_.block<3, 3>(kP, kV).diagonal().setConstant(dt);
  Phi_.block<3, 3>(kTheta, kGyroBias) = -dt * R_;
  Phi_.block<3, 3>(kV, kGyroBias) = -dt * v_x * R_ - 0.5 * dt * dt * g_x * R_;
  Phi_.block<3, 3>(kV, kAccelBias) = -dt * R_;
  Phi_.block<3, 3>(kP, kGyroBias) = -dt * Skew(p_) * R_ - 0.5 * dt * dt * v_x * R_;
  Phi_.block<3, 3>(kP, kAccelBias) = -0.5 * dt * dt * R_;
  // Q in the world frame: Ad_X̂ diag(noise) Ad_X̂ᵀ, Ad_X̂ = [R 0 0 ..; v×R R ..; p×R 0 R ..;
  // d×R 0 0 R ..], the biases' block I.
  Ad_.setZero();
  Ad_.block<3, 3>(kTheta, kTheta) = R_;
  Ad_.block<3, 3>(kV, kTheta) = v_x * R_;
  Ad_.block<3, 3>(kV, kV) = R_;
  Ad_.block<3, 3>(kP, kTheta) = Skew(p_) * R_;
  Ad_.block<3, 3>(kP, kP) = R_;
  for (int leg = 0; leg < 4; ++leg) {
    const int i = FootIndex(leg);
    const Eigen::Matrix3d d_x = Skew(d_[leg]);
    Ad_.block<3, 3>(i, kTheta) = d_x * R_;
    Ad_.block<3, 3>(i, i) = R_;
    Phi_.block<3, 3>(i, kGyroBias) = -dt * d_x * R_;
    if (legs.contact[leg]) {
      const Eigen::Matrix3d u_x = Skew(legs.v_roll_W[leg]);
      Phi_.block<3, 3>(i, kTheta) = dt * u_x;
      Phi_.block<3, 3>(i, kGyroBias) -= 0.5 * dt * dt * u_x * R_;
    }
  }
  Ad_.block<6, 6>(kGyroBias, kGyroBias).setIdentity();
  Eigen::Matrix<double, kStates, 1> q;
  q.segment<3>(kTheta).setConstant(Square(noise_.gyro));
  q.segment<3>(kV).setConstant(Square(noise_.accel));
  q.segment<3>(kP).setZero();
  q.segment<12>(kFeet).setConstant(Square(noise_.foot));
  q.segment<3>(kGyroBias).setConstant(Square(noise_.gyro_bias_walk));
  q.segment<3>(kAccelBias).setConstant(Square(noise_.accel_bias_walk));
  // P + Q dt, then Φ (·) Φᵀ.
  work_.noalias() = Ad_ * (dt * q).asDiagonal() * Ad_.transpose();
  work_ += P_;
  Ad_.noalias() = Phi_ * work_;  // Ad_ reused as scratch
  P_.noalias() = Ad_ * Phi_.transpose();
}

void InvariantEkf::FootRows(int leg, const LegMeasurement& legs, const Eigen::Vector3d& v_by_leg) {
  const int row = kFootRows * leg, col = FootIndex(leg);
  const double distrust = 1.0 / Square(std::clamp(legs.trust[leg], kMinTrust, 1.0));
  const Eigen::Vector3d rel = R_ * legs.p_BF[leg] - (d_[leg] - p_);
  H_.block<3, 3>(row, kP) = -Eigen::Matrix3d::Identity();
  H_.block<3, 3>(row, col).setIdentity();
  z_.segment<3>(row) = rel;
  r_.segment<3>(row).setConstant(Square(noise_.kinematics_position));
  H_.block<3, 3>(row + 3, kV).setIdentity();
  z_.segment<3>(row + 3) = v_by_leg - v_;
  r_.segment<3>(row + 3).setConstant(Square(noise_.kinematics_velocity) * distrust);
  // d_z of the true foot = d̂_z + ξ_dz + (θ × d̂)_z, (θ × d̂)_z = θ_x d̂_y − θ_y d̂_x.
  H_(row + 6, col + 2) = 1.0;
  H_(row + 6, kTheta) = d_[leg].y();
  H_(row + 6, kTheta + 1) = -d_[leg].x();
  z_(row + 6) = foot_radius_ - legs.compression[leg] - d_[leg].z();
  r_(row + 6) = Square(noise_.foot_height) * distrust;
  sum_p_ += rel.squaredNorm();
  sum_v_ += (v_by_leg - v_).squaredNorm();
  ++innovation_.feet_used;
}

void InvariantEkf::ImuRows(const Eigen::Matrix3d& R_ahrs, bool stationary) {
  if (stationary && innovation_.feet_used < 2) {
    // v = v̂ + ξ_v + θ × v̂.
    H_.block<3, 3>(kZeroVelocityRow, kV).setIdentity();
    H_.block<3, 3>(kZeroVelocityRow, kTheta) = -Skew(v_);
    z_.segment<3>(kZeroVelocityRow) = -v_;
    r_.segment<3>(kZeroVelocityRow).setConstant(Square(noise_.zero_velocity));
  }
  if (noise_.ahrs_heading <= 0.0 && noise_.ahrs_tilt <= 0.0) return;
  // R_ahrs = Exp(θ + n) R̂: Log(R_ahrs R̂ᵀ) = θ + n, world frame (z = the heading).
  const Eigen::Vector3d theta = LogSo3(R_ahrs * R_.transpose());
  for (int axis = 0; axis < 3; ++axis) {
    const double sigma = axis == 2 ? noise_.ahrs_heading : noise_.ahrs_tilt;
    if (sigma <= 0.0) continue;
    H_(kAhrsRow + axis, kTheta + axis) = 1.0;
    z_(kAhrsRow + axis) = theta[axis];
    r_(kAhrsRow + axis) = Square(sigma);
  }
}

const Innovation& InvariantEkf::Update(const LegMeasurement& legs, const Eigen::Matrix3d& R_ahrs,
                                       bool stationary) {
  H_.setZero();
  z_.setZero();
  r_.setOnes();  // unused rows: H = 0, z = 0, unit variance (no effect)
  innovation_ = Innovation{};
  sum_p_ = sum_v_ = 0.0;
  // What each foot says the trunk's velocity is (world), the gyro's bias removed.
  std::array<Eigen::Vector3d, 4> v_by_leg{};
  for (int leg = 0; leg < 4; ++leg) {
    v_by_leg[leg] = legs.v_roll_W[leg] - R_ * (legs.v_BF[leg] - gyro_bias_.cross(legs.p_BF[leg]));
  }
  const std::array<bool, 4> slipping = SlippingFeet(v_by_leg, legs.contact, slip_velocity_);
  for (int leg = 0; leg < 4; ++leg) {
    if (!legs.contact[leg] || slipping[leg]) {
      Reanchor(leg, legs.p_BF[leg]);
      if (slipping[leg]) {
        ++innovation_.slips;
        ++slips_;
      }
      continue;
    }
    FootRows(leg, legs, v_by_leg[leg]);
  }
  ImuRows(R_ahrs, stationary);
  if (innovation_.feet_used > 0) {
    innovation_.position_rms = std::sqrt(sum_p_ / innovation_.feet_used);
    innovation_.velocity_rms = std::sqrt(sum_v_ / innovation_.feet_used);
  }
  // K = P Hᵀ S⁻¹, S = H P Hᵀ + N; [δξ; δζ] = K z; P = (I − K H) P.
  PHt_.noalias() = P_ * H_.transpose();
  S_.noalias() = H_ * PHt_;
  S_.diagonal() += r_;
  llt_.compute(S_);
  if (llt_.info() != Eigen::Success) return innovation_;
  delta_.noalias() = PHt_ * llt_.solve(z_);
  P_.noalias() -= PHt_ * llt_.solve(PHt_.transpose());
  P_ = 0.5 * (P_ + P_.transpose()).eval();
  Correct(delta_);
  return innovation_;
}

void InvariantEkf::Correct(const Eigen::Matrix<double, kStates, 1>& delta) {
  // Exp(δξ) on SE_{2+4}(3): rotation Exp(φ), the other columns J_l(φ) δ.
  const Eigen::Vector3d phi = delta.segment<3>(kTheta);
  const Eigen::Matrix3d R_delta = ExpSo3(phi);
  const Eigen::Matrix3d J = LeftJacobianSo3(phi);
  R_ = Eigen::Quaterniond(R_delta * R_).normalized().toRotationMatrix();
  v_ = R_delta * v_ + J * delta.segment<3>(kV);
  p_ = R_delta * p_ + J * delta.segment<3>(kP);
  for (int leg = 0; leg < 4; ++leg) {
    d_[leg] = R_delta * d_[leg] + J * delta.segment<3>(FootIndex(leg));
  }
  gyro_bias_ += delta.segment<3>(kGyroBias);
  accel_bias_ += delta.segment<3>(kAccelBias);
}

}  // namespace quadmpc::estimation
