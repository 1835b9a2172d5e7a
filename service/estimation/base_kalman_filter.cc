#include "service/estimation/base_kalman_filter.h"

#include <algorithm>
#include <cmath>

namespace quadmpc::estimation {
namespace {

constexpr int kFootRows = 7;
constexpr int kZeroVelocityRow = 4 * kFootRows;
/// Position uncertainty of a foot that is not anchored (m): its next touchdown sets it.
constexpr double kUnanchoredFootStd = 0.05;
/// Least trust in a foot's kinematics (its std × 20 at most).
constexpr double kMinTrust = 0.05;

double Square(double v) { return v * v; }

}  // namespace

BaseKalmanFilter::BaseKalmanFilter(const KalmanNoise& noise, double slip_velocity,
                                   double foot_radius, bool estimate_accel_bias)
    : noise_(noise),
      slip_velocity_(slip_velocity),
      foot_radius_(foot_radius),
      estimate_accel_bias_(estimate_accel_bias) {}

void BaseKalmanFilter::Reset(const Eigen::Vector3d& p, const Eigen::Matrix3d& R_WB,
                             const LegMeasurement& legs) {
  x_.setZero();
  x_.segment<3>(0) = p;
  P_.setZero();
  P_.diagonal().segment<3>(0).setConstant(Square(0.01));
  P_.diagonal().segment<3>(3).setConstant(Square(0.1));
  if (estimate_accel_bias_)
    P_.diagonal().segment<3>(kBias).setConstant(Square(noise_.accel_bias_initial));
  for (int leg = 0; leg < 4; ++leg) Unanchor(leg, p + R_WB * legs.p_BF[leg]);
  slips_ = 0;
  innovation_ = Innovation{};
}

void BaseKalmanFilter::Unanchor(int leg, const Eigen::Vector3d& p_foot_W) {
  const int i = 6 + 3 * leg;
  x_.segment<3>(i) = p_foot_W;
  P_.middleRows<3>(i).setZero();
  P_.middleCols<3>(i).setZero();
  P_.block<3, 3>(i, i).diagonal().setConstant(Square(kUnanchoredFootStd));
}

void BaseKalmanFilter::Predict(const Eigen::Vector3d& a_W, const Eigen::Matrix3d& R_WB,
                               const LegMeasurement& legs, double dt) {
  x_.segment<3>(0) += dt * x_.segment<3>(3) + 0.5 * dt * dt * a_W;
  x_.segment<3>(3) += dt * a_W;
  for (int leg = 0; leg < 4; ++leg) {
    if (legs.contact[leg]) x_.segment<3>(6 + 3 * leg) += dt * legs.v_roll_W[leg];
  }
  // P = F P Fᵀ + Q, F = [I dt·I 0 −R dt²/2; 0 I 0 −R dt; 0 0 I 0; 0 0 0 I] (the bias
  // columns only when it is estimated; else its covariance is 0 and stays 0).
  F_.setIdentity();
  F_.block<3, 3>(0, 3).diagonal().setConstant(dt);
  if (estimate_accel_bias_) {
    F_.block<3, 3>(0, kBias) = -0.5 * dt * dt * R_WB;
    F_.block<3, 3>(3, kBias) = -dt * R_WB;
  }
  FP_.noalias() = F_ * P_;
  P_.noalias() = FP_ * F_.transpose();
  P_.diagonal().segment<3>(0).array() += Square(noise_.position);
  P_.diagonal().segment<3>(3).array() += Square(noise_.accel * dt);
  P_.diagonal().segment<12>(6).array() += Square(noise_.foot);
  if (estimate_accel_bias_)
    P_.diagonal().segment<3>(kBias).array() += Square(noise_.accel_bias_walk) * dt;
}

const Innovation& BaseKalmanFilter::Update(const Eigen::Matrix3d& R_WB, const LegMeasurement& legs,
                                           bool stationary) {
  H_.setZero();
  y_.setZero();
  r_.setOnes();  // unused rows: H = 0, y = 0, unit variance (no effect)
  innovation_ = Innovation{};
  double sum_p = 0.0, sum_v = 0.0;
  const Eigen::Vector3d v = velocity();
  // What each foot in contact says the trunk's velocity is; a foot that disagrees with
  // the others' median by more than slip_velocity slides.
  std::array<Eigen::Vector3d, 4> v_by_leg{};
  for (int leg = 0; leg < 4; ++leg) v_by_leg[leg] = legs.v_roll_W[leg] - R_WB * legs.v_BF[leg];
  const std::array<bool, 4> slipping = SlippingFeet(v_by_leg, legs.contact, slip_velocity_);
  for (int leg = 0; leg < 4; ++leg) {
    const Eigen::Vector3d rel_W = R_WB * legs.p_BF[leg];
    if (!legs.contact[leg]) {
      Unanchor(leg, position() + rel_W);
      continue;
    }
    const Eigen::Vector3d& v_meas = v_by_leg[leg];
    if (slipping[leg]) {
      Unanchor(leg, position() + rel_W);
      ++innovation_.slips;
      ++slips_;
      continue;
    }
    const int row = kFootRows * leg, col = 6 + 3 * leg;
    const double distrust = 1.0 / Square(std::clamp(legs.trust[leg], kMinTrust, 1.0));
    H_.block<3, 3>(row, 0) = -Eigen::Matrix3d::Identity();
    H_.block<3, 3>(row, col).setIdentity();
    y_.segment<3>(row) = rel_W;
    r_.segment<3>(row).setConstant(Square(noise_.kinematics_position));
    H_.block<3, 3>(row + 3, 3).setIdentity();
    y_.segment<3>(row + 3) = v_meas;
    r_.segment<3>(row + 3).setConstant(Square(noise_.kinematics_velocity) * distrust);
    H_(row + 6, col + 2) = 1.0;
    y_(row + 6) = foot_radius_ - legs.compression[leg];
    r_(row + 6) = Square(noise_.foot_height) * distrust;
    sum_p += (rel_W - (foot(leg) - position())).squaredNorm();
    sum_v += (v_meas - v).squaredNorm();
    ++innovation_.feet_used;
  }
  if (stationary && innovation_.feet_used < 2) {
    H_.block<3, 3>(kZeroVelocityRow, 3).setIdentity();
    r_.segment<3>(kZeroVelocityRow).setConstant(Square(noise_.zero_velocity));
  }
  if (innovation_.feet_used > 0) {
    innovation_.position_rms = std::sqrt(sum_p / innovation_.feet_used);
    innovation_.velocity_rms = std::sqrt(sum_v / innovation_.feet_used);
  }
  // K = P Hᵀ S⁻¹, S = H P Hᵀ + R; x += K (y − H x); P = (I − K H) P.
  PHt_.noalias() = P_ * H_.transpose();
  S_.noalias() = H_ * PHt_;
  S_.diagonal() += r_;
  llt_.compute(S_);
  if (llt_.info() != Eigen::Success) return innovation_;
  y_.noalias() -= H_ * x_;
  x_.noalias() += PHt_ * llt_.solve(y_);
  P_.noalias() -= PHt_ * llt_.solve(PHt_.transpose());
  P_ = 0.5 * (P_ + P_.transpose()).eval();
  return innovation_;
}

}  // namespace quadmpc::estimation
