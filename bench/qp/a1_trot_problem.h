// MPC-shaped QP for benchmarks and tests: the single-rigid-body model of the Unitree A1
// trotting, as an OcpQp (HPIPM form). Not the MPC module's formulation — a stand-alone
// replica with the same shape, so the QP solvers can be measured on their own.
//
// State (12): [roll, pitch, yaw, p_x, p_y, p_z, ω_x, ω_y, ω_z, v_x, v_y, v_z] (world
// frame, small roll/pitch). Inputs: ground-reaction forces f = [f_x f_y f_z] (N) of the
// stance legs (trot: 2 legs, nu = 6) or of all 4 legs (nu = 12, swing legs pinned to 0 by
// bounds). Dynamics (forward Euler, dt = 0.03 s): Θ̇ = R_z(ψ)ᵀω, ṗ = v,
// ω̇ = I_W⁻¹ Σ r_i × f_i, v̇ = Σ f_i / m + g, with gravity as the affine term b.
// m = 13.7 kg, I_B = diag(0.152, 0.369, 0.388) kg·m². Per stance leg: friction pyramid
// |f_x|, |f_y| <= μ f_z (μ = 0.6, 4 rows of D), 10 <= f_z <= 150 N and the implied
// |f_x|, |f_y| <= μ·150 N (boxes).
// Cost: Σ (x − x_ref)ᵀQ(x − x_ref) + uᵀRu with Q = diag(10,10,5, 1,1,50, 0.1,0.1,0.1,
// 1,1,1), R = 1e-5·I (½-scaled: Q, R below are 2× these weights). Gait: diagonal pairs
// (FR, RL) and (FL, RR) alternate every 0.15 s.
#pragma once

#include <cmath>
#include <random>
#include <vector>

#include <Eigen/Dense>

#include "service/qp/ocp_qp.h"

namespace quadmpc::qp::bench {

struct A1TrotOptions {
  int horizon = 20;         ///< N (stages 0..N; inputs on 0..N-1).
  double start_time = 0.0;  ///< Gait phase and reference time of stage 0, s.
  bool all_legs = false;    ///< 12 inputs per stage (swing legs pinned) instead of 6.
  unsigned seed = 0;        ///< Perturbation of x0 around the reference.
  double dt = 0.03;         ///< Step, s.
};

inline OcpQp MakeA1TrotOcp(const A1TrotOptions& o) {
  constexpr double kMass = 13.7, kMu = 0.6, kFzMin = 10.0, kFzMax = 150.0, kG = 9.81;
  constexpr double kSwapPeriod = 0.15;
  const Eigen::Vector3d inertia_diag(0.152, 0.369, 0.388);
  // Nominal feet relative to the CoM in the body frame: FR, FL, RR, RL.
  const Eigen::Vector3d feet_B[4] = {
      {0.18, -0.13, -0.30}, {0.18, 0.13, -0.30}, {-0.18, -0.13, -0.30}, {-0.18, 0.13, -0.30}};
  const double v_ref = 0.5, yaw_rate_ref = 0.2, z_ref = 0.30;
  const int N = o.horizon;
  auto stance = [&](int k, int leg) {
    const int pair =
        static_cast<int>(std::floor((o.start_time + k * o.dt) / kSwapPeriod + 1e-9)) % 2;
    const bool diagonal_a = (leg == 0 || leg == 3);  // FR + RL
    return pair == 0 ? diagonal_a : !diagonal_a;
  };
  std::vector<int> nu(N + 1, 0), ng(N + 1, 0);
  for (int k = 0; k < N; ++k) {
    int legs = 0;
    for (int leg = 0; leg < 4; ++leg) legs += stance(k, leg) ? 1 : 0;
    nu[k] = o.all_legs ? 12 : 3 * legs;
    ng[k] = 4 * (o.all_legs ? 4 : legs);
  }
  OcpQp ocp;
  ocp.Resize(std::vector<int>(N + 1, 12), nu, ng);
  ocp.fix_initial_state = true;

  Eigen::Matrix<double, 12, 1> w;
  w << 10, 10, 5, 1, 1, 50, 0.1, 0.1, 0.1, 1, 1, 1;
  const Eigen::Matrix<double, 12, 12> Q = 2.0 * w.asDiagonal().toDenseMatrix();
  auto reference = [&](int k) {
    const double t = o.start_time + k * o.dt;
    const double yaw = yaw_rate_ref * t;
    Eigen::Matrix<double, 12, 1> x;
    x.setZero();
    x[2] = yaw;
    x[3] = v_ref * std::cos(yaw) * t;
    x[4] = v_ref * std::sin(yaw) * t;
    x[5] = z_ref;
    x[8] = yaw_rate_ref;
    x[9] = v_ref * std::cos(yaw);
    x[10] = v_ref * std::sin(yaw);
    return x;
  };
  std::mt19937 gen(o.seed);
  std::normal_distribution<double> noise(0.0, 1.0);
  Eigen::Matrix<double, 12, 1> x0 = reference(0);
  const double scales[12] = {0.03, 0.03, 0.02, 0.01, 0.01, 0.01, 0.1, 0.1, 0.05, 0.05, 0.05, 0.05};
  for (int i = 0; i < 12; ++i) x0[i] += scales[i] * noise(gen);
  ocp.x0 = x0;

  for (int k = 0; k <= N; ++k) {
    OcpStage& s = ocp.stages[k];
    const Eigen::Matrix<double, 12, 1> xr = reference(k);
    s.Q = Q;
    s.q = -Q * xr;
    if (k == N) break;
    const double yaw = xr[2];
    Eigen::Matrix3d Rz;
    Rz << std::cos(yaw), -std::sin(yaw), 0, std::sin(yaw), std::cos(yaw), 0, 0, 0, 1;
    const Eigen::Matrix3d I_W = Rz * inertia_diag.asDiagonal() * Rz.transpose();
    const Eigen::Matrix3d I_W_inv = I_W.inverse();
    Eigen::Matrix<double, 12, 12> Ac = Eigen::Matrix<double, 12, 12>::Zero();
    Ac.block<3, 3>(0, 6) = Rz.transpose();
    Ac.block<3, 3>(3, 9) = Eigen::Matrix3d::Identity();
    s.A = Eigen::MatrixXd::Identity(12, 12) + o.dt * Ac;
    s.b = Eigen::VectorXd::Zero(12);
    s.b[11] = -kG * o.dt;
    s.R = 2e-5 * Eigen::MatrixXd::Identity(nu[k], nu[k]);
    int col = 0, row = 0;
    for (int leg = 0; leg < 4; ++leg) {
      const bool on = stance(k, leg);
      if (!on && !o.all_legs) continue;
      const Eigen::Vector3d r_W = Rz * feet_B[leg];
      Eigen::Matrix3d cross;
      cross << 0, -r_W.z(), r_W.y(), r_W.z(), 0, -r_W.x(), -r_W.y(), r_W.x(), 0;
      s.B.block(6, col, 3, 3) = o.dt * I_W_inv * cross;
      s.B.block(9, col, 3, 3) = (o.dt / kMass) * Eigen::Matrix3d::Identity();
      // Friction pyramid: ±f_x − μ f_z <= 0, ±f_y − μ f_z <= 0.
      for (int side = 0; side < 2; ++side) {
        for (int axis = 0; axis < 2; ++axis) {
          s.D(row, col + axis) = side == 0 ? 1.0 : -1.0;
          s.D(row, col + 2) = -kMu;
          s.ug[row] = 0.0;
          ++row;
        }
      }
      if (on) {
        // |f_x|, |f_y| <= μ f_z,max is implied by the pyramid; stated as a box so that the
        // all-legs form has the same rows (sparsity pattern) in every gait phase.
        for (int a = 0; a < 2; ++a) {
          s.lbu[col + a] = -kMu * kFzMax;
          s.ubu[col + a] = kMu * kFzMax;
        }
        s.lbu[col + 2] = kFzMin;
        s.ubu[col + 2] = kFzMax;
      } else {
        for (int a = 0; a < 3; ++a) s.lbu[col + a] = s.ubu[col + a] = 0.0;
      }
      col += 3;
    }
  }
  return ocp;
}

}  // namespace quadmpc::qp::bench
