// A self-contained condensed single-rigid-body trot QP (DESIGN.md §1), for QP benchmarks
// and tests that need an MPC-shaped problem before/independently of service/mpc:
//
//   12 states x = [Θ, p, ω, v] (world), dt = 0.03 s, A1-like mass and inertia,
//   x_{k+1} = A_k x_k + B_k u_k + ĝ dt with A_k using R_z(ψ_k) of the reference yaw,
//   trot: diagonal pairs (FR, RL) and (FL, RR) alternate every 5 steps (0.3 s period),
//   only stance forces are variables (n = 6 N), 5 rows per stance leg and step:
//   |f_x| ≤ μ f_z, |f_y| ≤ μ f_z as four rows (ubA = 0) and f_min ≤ f_z ≤ f_max as a row,
//   cost Σ ‖x_k − x_ref,k‖²_Q + ‖u_k‖²_R (MIT Cheetah-like weights), condensed:
//   H = 2(ΓᵀQ̄Γ + R̄), g = 2ΓᵀQ̄(Φ x₀ + c − X_ref).
// Building allocates; it is meant for set-up code, not for timing.
#pragma once

#include <cmath>
#include <vector>

#include <Eigen/Dense>

#include "service/qp/dense_qp.h"

namespace quadmpc::qp::bench {

struct TrotQpOptions {
  int horizon = 10;            ///< N steps.
  int phase = 0;               ///< Gait phase offset in steps (0..9).
  double forward_speed = 0.5;  ///< m/s, reference.
  double yaw_rate = 0.3;       ///< rad/s, reference.
  double yaw0 = 0.2;           ///< rad, current yaw.
  double disturbance = 1.0;    ///< Scales the initial-state error.
  bool fz_as_bounds = false;   ///< f_z limits as variable bounds instead of rows (4 rows/leg).
};

inline Eigen::Matrix3d Skew(const Eigen::Vector3d& r) {
  Eigen::Matrix3d s;
  s << 0, -r.z(), r.y(), r.z(), 0, -r.x(), -r.y(), r.x(), 0;
  return s;
}

inline DenseQp CondensedTrotQp(const TrotQpOptions& o) {
  constexpr int kNx = 12;
  const int N = o.horizon;
  const double dt = 0.03, mass = 12.45, gravity = 9.81, mu = 0.6, fz_min = 10.0, fz_max = 150.0;
  const Eigen::Vector3d inertia_diag(0.0168, 0.0565, 0.064);
  const double body_height = 0.30;
  // Nominal feet relative to the COM in the heading frame: FR, FL, RR, RL.
  const Eigen::Vector3d foot_nominal[4] = {{0.18, -0.13, -body_height},
                                           {0.18, 0.13, -body_height},
                                           {-0.18, -0.13, -body_height},
                                           {-0.18, 0.13, -body_height}};
  auto stance = [&](int k, int leg) {
    const bool pair_a = ((k + o.phase) / 5) % 2 == 0;  // (FR, RL) else (FL, RR)
    return pair_a ? (leg == 0 || leg == 3) : (leg == 1 || leg == 2);
  };
  // Reference trajectory.
  std::vector<Eigen::Matrix<double, kNx, 1>> x_ref(N + 1);
  for (int k = 0; k <= N; ++k) {
    const double t = k * dt;
    const double yaw = o.yaw0 + o.yaw_rate * t;
    Eigen::Matrix<double, kNx, 1> r = Eigen::Matrix<double, kNx, 1>::Zero();
    r[2] = yaw;
    r[3] = o.forward_speed * t * std::cos(o.yaw0);
    r[4] = o.forward_speed * t * std::sin(o.yaw0);
    r[5] = body_height;
    r[8] = o.yaw_rate;
    r[9] = o.forward_speed * std::cos(yaw);
    r[10] = o.forward_speed * std::sin(yaw);
    x_ref[k] = r;
  }
  Eigen::Matrix<double, kNx, 1> x0 = x_ref[0];
  const double d = o.disturbance;
  x0[0] += 0.04 * d;
  x0[1] -= 0.03 * d;
  x0[5] -= 0.02 * d;
  x0[6] += 0.2 * d;
  x0[9] -= 0.15 * d;
  x0[10] += 0.1 * d;
  x0[11] -= 0.1 * d;

  // Variable layout: per step, the stance legs in leg order, 3 forces each.
  std::vector<int> offset(N + 1, 0);
  for (int k = 0; k < N; ++k) {
    int legs = 0;
    for (int leg = 0; leg < 4; ++leg) legs += stance(k, leg) ? 1 : 0;
    offset[k + 1] = offset[k] + 3 * legs;
  }
  const int n = offset[N];
  // Condensing: x_{k+1} = Φ_{k+1} x0 + Γ_{k+1} U + c_{k+1}.
  Eigen::MatrixXd Gamma = Eigen::MatrixXd::Zero(kNx * N, n);
  Eigen::VectorXd free_response(kNx * N);  // Φ x0 + c
  Eigen::Matrix<double, kNx, 1> x_free = x0;
  Eigen::MatrixXd Gamma_prev = Eigen::MatrixXd::Zero(kNx, n);
  for (int k = 0; k < N; ++k) {
    const double yaw = x_ref[k][2];
    Eigen::Matrix3d Rz;
    Rz << std::cos(yaw), -std::sin(yaw), 0, std::sin(yaw), std::cos(yaw), 0, 0, 0, 1;
    const Eigen::Matrix3d inertia_world_inv =
        (Rz * inertia_diag.asDiagonal() * Rz.transpose()).inverse();
    Eigen::Matrix<double, kNx, kNx> A = Eigen::Matrix<double, kNx, kNx>::Identity();
    A.block<3, 3>(0, 6) = Rz.transpose() * dt;
    A.block<3, 3>(3, 9) = Eigen::Matrix3d::Identity() * dt;
    Eigen::MatrixXd B = Eigen::MatrixXd::Zero(kNx, offset[k + 1] - offset[k]);
    int col = 0;
    for (int leg = 0; leg < 4; ++leg) {
      if (!stance(k, leg)) continue;
      const Eigen::Vector3d r = Rz * foot_nominal[leg];
      B.block<3, 3>(6, col) = inertia_world_inv * Skew(r) * dt;
      B.block<3, 3>(9, col) = Eigen::Matrix3d::Identity() * (dt / mass);
      col += 3;
    }
    Eigen::Matrix<double, kNx, 1> affine = Eigen::Matrix<double, kNx, 1>::Zero();
    affine[11] = -gravity * dt;
    x_free = A * x_free + affine;
    Eigen::MatrixXd Gamma_next = A * Gamma_prev;
    Gamma_next.middleCols(offset[k], B.cols()) += B;
    Gamma.middleRows(kNx * k, kNx) = Gamma_next;
    free_response.segment<kNx>(kNx * k) = x_free;
    Gamma_prev = Gamma_next;
  }
  Eigen::Matrix<double, kNx, 1> q_diag;
  q_diag << 0.25, 0.25, 10, 2, 2, 50, 0.01, 0.01, 0.3, 0.2, 0.2, 0.1;
  const double force_weight = 4e-5;
  Eigen::VectorXd Q_bar(kNx * N), X_ref(kNx * N);
  for (int k = 0; k < N; ++k) {
    Q_bar.segment<kNx>(kNx * k) = q_diag;
    X_ref.segment<kNx>(kNx * k) = x_ref[k + 1];
  }
  const int rows_per_leg = o.fz_as_bounds ? 4 : 5;
  DenseQp qp(n, rows_per_leg * n / 3);
  qp.H.noalias() = 2.0 * Gamma.transpose() * Q_bar.asDiagonal() * Gamma;
  qp.H.diagonal().array() += 2.0 * force_weight;
  qp.g.noalias() = 2.0 * Gamma.transpose() * (Q_bar.asDiagonal() * (free_response - X_ref));
  int row = 0;
  for (int leg_var = 0; leg_var < n; leg_var += 3) {
    const int fx = leg_var, fy = leg_var + 1, fz = leg_var + 2;
    const double signs[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
    for (const auto& s : signs) {
      qp.A(row, fx) = s[0];
      qp.A(row, fy) = s[1];
      qp.A(row, fz) = -mu;
      qp.ubA[row] = 0.0;
      ++row;
    }
    if (o.fz_as_bounds) {
      qp.lb[fz] = fz_min;
      qp.ub[fz] = fz_max;
    } else {
      qp.A(row, fz) = 1.0;
      qp.lbA[row] = fz_min;
      qp.ubA[row] = fz_max;
      ++row;
    }
  }
  return qp;
}

}  // namespace quadmpc::qp::bench
