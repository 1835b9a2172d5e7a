// Random feasible dense QPs for the QP tests: H with a chosen condition number, A with
// a chosen density, bounds built around a known feasible point x0 (some active at the
// optimum because the unconstrained minimiser is pushed away from x0).
#pragma once

#include <random>

#include <Eigen/Dense>

#include "service/qp/dense_qp.h"

namespace quadmpc::qp::testing {

struct RandomQpOptions {
  int n = 10;
  int m = 10;
  double condition = 1e2;  ///< cond(H).
  double density = 1.0;    ///< Fraction of nonzeros in A.
  double equality_fraction = 0.1;
  double one_sided_fraction = 0.3;
  double bounded_fraction = 0.5;  ///< Variables with finite bounds.
  int duplicate_rows = 0;         ///< Rows copied from earlier rows (degenerate).
  unsigned seed = 1;
};

/// A random feasible QP; *x_feasible (if given) receives the feasible point it was built on.
inline DenseQp RandomFeasibleQp(const RandomQpOptions& o, Eigen::VectorXd* x_feasible = nullptr) {
  std::mt19937 rng(o.seed);
  std::normal_distribution<double> normal;
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  const int n = o.n;
  const int m = o.m;
  DenseQp qp(n, m);
  Eigen::MatrixXd G(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) G(i, j) = normal(rng);
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(G);
  const Eigen::MatrixXd Q = qr.householderQ();
  Eigen::VectorXd eig(n);
  for (int i = 0; i < n; ++i) {
    const double t = n > 1 ? static_cast<double>(i) / (n - 1) : 0.0;
    eig[i] = std::pow(o.condition, -t);  // in [1/cond, 1]
  }
  qp.H = Q * eig.asDiagonal() * Q.transpose();
  qp.H = 0.5 * (qp.H + qp.H.transpose()).eval();
  Eigen::VectorXd x0(n);
  for (int i = 0; i < n; ++i) x0[i] = normal(rng);
  // Unconstrained minimiser far from x0, so constraints bind.
  Eigen::VectorXd x_far(n);
  for (int i = 0; i < n; ++i) x_far[i] = x0[i] + 3.0 * normal(rng);
  qp.g = -qp.H * x_far;
  for (int i = 0; i < m; ++i) {
    if (i >= m - o.duplicate_rows && i > 0) {
      const int src = static_cast<int>(uniform(rng) * (m - o.duplicate_rows));
      qp.A.row(i) = qp.A.row(src);
      qp.lbA[i] = qp.lbA[src];
      qp.ubA[i] = qp.ubA[src];
      continue;
    }
    bool any = false;
    for (int j = 0; j < n; ++j) {
      if (uniform(rng) < o.density) {
        qp.A(i, j) = normal(rng);
        any = true;
      }
    }
    if (!any) qp.A(i, static_cast<int>(uniform(rng) * n) % n) = 1.0;
    const double value = qp.A.row(i).dot(x0);
    const double r = uniform(rng);
    if (r < o.equality_fraction) {
      qp.lbA[i] = qp.ubA[i] = value;
    } else if (r < o.equality_fraction + o.one_sided_fraction) {
      if (uniform(rng) < 0.5) {
        qp.ubA[i] = value + uniform(rng);
      } else {
        qp.lbA[i] = value - uniform(rng);
      }
    } else {
      qp.lbA[i] = value - uniform(rng);
      qp.ubA[i] = value + uniform(rng);
    }
  }
  for (int j = 0; j < n; ++j) {
    if (uniform(rng) < o.bounded_fraction) {
      qp.lb[j] = x0[j] - uniform(rng);
      qp.ub[j] = x0[j] + uniform(rng);
    }
  }
  if (x_feasible) *x_feasible = x0;
  return qp;
}

}  // namespace quadmpc::qp::testing
