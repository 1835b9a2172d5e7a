#include "service/control/balance_force_solver.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>

namespace quadmpc::control {
namespace {
Eigen::Matrix3d Skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}
double WrapAngle(double a) { return std::atan2(std::sin(a), std::cos(a)); }
}  // namespace

ForceSolveInfo BalanceForceSolver::Solve(const mpc::MpcProblem& p, mpc::TrajectoryMatrix* forces) {
  const auto start = std::chrono::steady_clock::now();
  ForceSolveInfo info;
  const int n = p.horizon_steps;
  if (n < 1 || forces->rows() < n || p.x_ref.rows() < 1 || p.contact.rows() < n ||
      p.foot_positions.rows() < n || !(p.mass > 0)) {
    info.status = PlanStatus::kInvalidInput;
    return info;
  }
  if (!p.x0.allFinite() || !p.x_ref.row(0).allFinite() ||
      !p.foot_positions.topRows(n).allFinite()) {
    info.status = PlanStatus::kNonFiniteInput;
    return info;
  }
  const mpc::Vector12d& x = p.x0;
  // x_ref row 0 is the reference one step ahead: bring its pose back to now so the
  // PD has no feed-forward bias.
  mpc::Vector12d ref = p.x_ref.row(0).transpose();
  ref.segment<3>(mpc::kPosition) -= p.dt * ref.segment<3>(mpc::kLinearVelocity);
  ref.segment<3>(mpc::kOrientation) -= p.dt * ref.segment<3>(mpc::kAngularVelocity);
  const Eigen::Vector3d e_p = ref.segment<3>(mpc::kPosition) - x.segment<3>(mpc::kPosition);
  const Eigen::Vector3d e_v =
      ref.segment<3>(mpc::kLinearVelocity) - x.segment<3>(mpc::kLinearVelocity);
  Eigen::Vector3d e_th = ref.segment<3>(mpc::kOrientation) - x.segment<3>(mpc::kOrientation);
  for (int k = 0; k < 3; ++k) e_th[k] = WrapAngle(e_th[k]);
  const Eigen::Vector3d e_w =
      ref.segment<3>(mpc::kAngularVelocity) - x.segment<3>(mpc::kAngularVelocity);
  const Eigen::Vector3d a =
      gains_.kp_position.cwiseProduct(e_p) + gains_.kd_velocity.cwiseProduct(e_v);
  const double yaw = x[mpc::kOrientation + 2];
  const Eigen::Matrix3d Rz = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  // Euler-rate errors live in the yaw frame (ω ≈ R_z Θ̇ for small roll and pitch).
  const Eigen::Vector3d alpha = Rz * (gains_.kp_orientation.cwiseProduct(e_th) +
                                      gains_.kd_angular.cwiseProduct(Rz.transpose() * e_w));
  const Eigen::Matrix3d I_W = Rz * p.inertia * Rz.transpose();
  Eigen::Matrix<double, 6, 1> b;
  b.head<3>() = p.mass * (a + Eigen::Vector3d(0, 0, p.gravity));
  b.tail<3>() = I_W * alpha;
  const Eigen::Vector3d com = x.segment<3>(mpc::kPosition);

  for (int k = 0; k < n; ++k) {
    Eigen::Matrix<double, 6, 12> A = Eigen::Matrix<double, 6, 12>::Zero();
    int stance = 0;
    for (int j = 0; j < mpc::kNumLegs; ++j) {
      if (!p.contact(k, j)) continue;
      ++stance;
      A.block<3, 3>(0, 3 * j).setIdentity();
      A.block<3, 3>(3, 3 * j) = Skew(p.foot_position(k, j) - com);
    }
    auto row = forces->row(k);
    row.setZero();
    if (stance == 0) continue;
    // (AᵀSA + λI)⁻¹AᵀS b = Aᵀ(AAᵀ + λS⁻¹)⁻¹ b: a 6×6 solve.
    Eigen::Matrix<double, 6, 6> M = A.lazyProduct(A.transpose());  // small: no GEMM kernel
    M.diagonal() += gains_.regularisation * gains_.wrench_weight.cwiseInverse();
    const Eigen::Matrix<double, 6, 1> y = M.ldlt().solve(b);
    const Eigen::Matrix<double, 12, 1> f = A.transpose() * y;
    for (int j = 0; j < mpc::kNumLegs; ++j) {
      if (!p.contact(k, j)) continue;
      Eigen::Vector3d fj = f.segment<3>(3 * j);
      fj.z() = std::clamp(fj.z(), p.f_min, p.f_max);
      const double t = p.mu * fj.z();
      fj.x() = std::clamp(fj.x(), -t, t);
      fj.y() = std::clamp(fj.y(), -t, t);
      row.segment<3>(3 * j) = fj.transpose();
    }
  }
  info.status = PlanStatus::kSolved;
  info.iterations = 1;
  info.solve_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return info;
}

}  // namespace quadmpc::control
