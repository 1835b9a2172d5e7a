// Random problem generators for the sparse QP solver tests (ADMM, Riccati IPM).
#pragma once

#include <random>
#include <vector>

#include <Eigen/Dense>
#include <Eigen/SparseCore>

#include "service/qp/ocp_qp.h"
#include "service/qp/sparse_qp.h"

namespace quadmpc::qp::test_problems {

/// Random sparse feasible QP: P = M'M + reg (upper triangle), A with `density`, a known
/// feasible point x_f; about half the rows two-sided around A x_f, some equalities
/// (l = u = A_i x_f), some one-sided, some free. `psd` = true makes P rank deficient.
inline SparseQp RandomSparseQp(int n, int m, double density, unsigned seed, bool psd = false,
                               double equality_fraction = 0.15) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const int rank = psd ? std::max(1, n / 2) : n;
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(rank, n);
  for (int i = 0; i < rank; ++i)
    for (int j = 0; j < n; ++j)
      if (u01(gen) < density || i == j) M(i, j) = uni(gen);
  Eigen::MatrixXd Pd = M.transpose() * M;
  if (!psd) Pd += 1e-2 * Eigen::MatrixXd::Identity(n, n);
  SparseQp qp;
  const Eigen::MatrixXd Pu = Pd.triangularView<Eigen::Upper>();
  qp.P = Pu.sparseView(1e-300);
  qp.P.makeCompressed();
  qp.q = Eigen::VectorXd::NullaryExpr(n, [&]() { return uni(gen); });
  Eigen::MatrixXd Ad = Eigen::MatrixXd::Zero(m, n);
  for (int i = 0; i < m; ++i) {
    for (int j = 0; j < n; ++j)
      if (u01(gen) < density) Ad(i, j) = uni(gen);
    Ad(i, static_cast<int>(u01(gen) * n) % n) = uni(gen) + 2.0;  // no empty rows
  }
  qp.A = Ad.sparseView(1e-300);
  qp.A.makeCompressed();
  const Eigen::VectorXd xf = Eigen::VectorXd::NullaryExpr(n, [&]() { return uni(gen); });
  const Eigen::VectorXd Axf = Ad * xf;
  qp.l.resize(m);
  qp.u.resize(m);
  for (int i = 0; i < m; ++i) {
    const double r = u01(gen);
    if (r < equality_fraction) {
      qp.l[i] = qp.u[i] = Axf[i];
    } else if (r < 0.6) {
      qp.l[i] = Axf[i] - u01(gen);
      qp.u[i] = Axf[i] + u01(gen);
    } else if (r < 0.75) {
      qp.l[i] = Axf[i] - 0.1 * u01(gen);
      qp.u[i] = kInfinity;
    } else if (r < 0.9) {
      qp.l[i] = -kInfinity;
      qp.u[i] = Axf[i] + 0.1 * u01(gen);
    } else {
      qp.l[i] = -kInfinity;
      qp.u[i] = kInfinity;
    }
  }
  return qp;
}

/// Random OCP QP: stage sizes nx (constant), nu[k] per stage, ng[k] general rows; stable-ish
/// random dynamics, PD stage costs, bounds around a feasible trajectory from x0 with a
/// random input sequence, so the problem is feasible.
inline OcpQp RandomOcpQp(int nx, const std::vector<int>& nu, const std::vector<int>& ng,
                         unsigned seed, bool fix_x0 = true, double bound_fraction = 0.5) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const int stages = static_cast<int>(nu.size());
  OcpQp ocp;
  ocp.Resize(std::vector<int>(stages, nx), nu, ng);
  ocp.fix_initial_state = fix_x0;
  ocp.x0 = Eigen::VectorXd::NullaryExpr(nx, [&]() { return uni(gen); });
  Eigen::VectorXd x = ocp.x0;
  for (int k = 0; k < stages; ++k) {
    OcpStage& s = ocp.stages[k];
    const int nuk = nu[k];
    Eigen::MatrixXd M =
        Eigen::MatrixXd::NullaryExpr(nx + nuk, nx + nuk, [&]() { return uni(gen); });
    Eigen::MatrixXd H =
        M.transpose() * M / (nx + nuk) + 0.1 * Eigen::MatrixXd::Identity(nx + nuk, nx + nuk);
    s.Q = H.topLeftCorner(nx, nx);
    s.S = H.bottomLeftCorner(nuk, nx);
    s.R = H.bottomRightCorner(nuk, nuk);
    s.q = Eigen::VectorXd::NullaryExpr(nx, [&]() { return uni(gen); });
    s.r = Eigen::VectorXd::NullaryExpr(nuk, [&]() { return uni(gen); });
    const Eigen::VectorXd u = Eigen::VectorXd::NullaryExpr(nuk, [&]() { return uni(gen); });
    s.C = Eigen::MatrixXd::NullaryExpr(ng[k], nx, [&]() { return uni(gen); });
    s.D = Eigen::MatrixXd::NullaryExpr(ng[k], nuk, [&]() { return uni(gen); });
    const Eigen::VectorXd g = s.C * x + s.D * u;
    for (int i = 0; i < ng[k]; ++i) {
      const double r = u01(gen);
      s.lg[i] = r < 0.8 ? g[i] - 0.3 * u01(gen) : -kInfinity;
      s.ug[i] = r > 0.2 ? g[i] + 0.3 * u01(gen) : kInfinity;
    }
    for (int i = 0; i < nx; ++i) {
      if (u01(gen) < bound_fraction) {
        s.lbx[i] = x[i] - 0.5 * u01(gen);
        s.ubx[i] = x[i] + 0.5 * u01(gen);
      }
    }
    for (int i = 0; i < nuk; ++i) {
      if (u01(gen) < bound_fraction) {
        s.lbu[i] = u[i] - 0.2 * u01(gen);
        s.ubu[i] = u[i] + 0.2 * u01(gen);
      }
    }
    if (k + 1 < stages) {
      s.A = Eigen::MatrixXd::Identity(nx, nx) +
            0.3 * Eigen::MatrixXd::NullaryExpr(nx, nx, [&]() { return uni(gen); }) / std::sqrt(nx);
      s.B = Eigen::MatrixXd::NullaryExpr(nx, nuk, [&]() { return uni(gen); });
      s.b = 0.1 * Eigen::VectorXd::NullaryExpr(nx, [&]() { return uni(gen); });
      x = s.A * x + s.B * u + s.b;
    }
  }
  return ocp;
}

}  // namespace quadmpc::qp::test_problems
