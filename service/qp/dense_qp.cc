#include "service/qp/dense_qp.h"

#include <algorithm>
#include <cmath>

namespace quadmpc::qp {
namespace {

// Status of a pair of bounds, or nullopt when fine.
std::optional<SolveStatus> CheckBounds(const Eigen::VectorXd& lo, const Eigen::VectorXd& hi) {
  for (Eigen::Index i = 0; i < lo.size(); ++i) {
    if (std::isnan(lo[i]) || std::isnan(hi[i])) return SolveStatus::kNonFiniteInput;
  }
  for (Eigen::Index i = 0; i < lo.size(); ++i) {
    if (lo[i] > hi[i] || lo[i] >= kInfinity || hi[i] <= -kInfinity) {
      return SolveStatus::kInvalidInput;
    }
  }
  return std::nullopt;
}

// Complementarity measure of one constraint value v with multiplier w on [lo, hi].
double Complementarity(double v, double w, double lo, double hi) {
  if (w > 0.0) return hi >= kInfinity ? w : std::min(w, std::abs(hi - v));
  if (w < 0.0) return lo <= -kInfinity ? -w : std::min(-w, std::abs(v - lo));
  return 0.0;
}

double Violation(double v, double lo, double hi) {
  return std::max({0.0, v - (hi >= kInfinity ? v : hi), (lo <= -kInfinity ? v : lo) - v});
}

}  // namespace

std::optional<SolveStatus> CheckDenseQp(const DenseQp& qp) {
  const Eigen::Index n = qp.g.size();
  const Eigen::Index m = qp.lbA.size();
  if (qp.H.rows() != n || qp.H.cols() != n || qp.lb.size() != n || qp.ub.size() != n ||
      qp.A.rows() != m || (m > 0 && qp.A.cols() != n) || qp.ubA.size() != m) {
    return SolveStatus::kInvalidInput;
  }
  if (!AllFinite(qp.H) || !AllFinite(qp.g) || !AllFinite(qp.A)) {
    return SolveStatus::kNonFiniteInput;
  }
  if (auto s = CheckBounds(qp.lb, qp.ub)) return s;
  if (auto s = CheckBounds(qp.lbA, qp.ubA)) return s;
  return std::nullopt;
}

double DenseQpObjective(const DenseQp& qp, const Eigen::Ref<const Eigen::VectorXd>& x) {
  double quadratic = 0.0;
  for (Eigen::Index j = 0; j < x.size(); ++j) quadratic += x[j] * qp.H.col(j).dot(x);
  return 0.5 * quadratic + qp.g.dot(x);
}

KktResiduals ComputeKktResiduals(const DenseQp& qp, const Eigen::Ref<const Eigen::VectorXd>& x,
                                 const Eigen::Ref<const Eigen::VectorXd>& y,
                                 const Eigen::Ref<const Eigen::VectorXd>& z) {
  KktResiduals r;
  const Eigen::Index n = x.size();
  const Eigen::Index m = y.size();
  for (Eigen::Index j = 0; j < n; ++j) {
    // Stationarity row j: (Hx)_j + g_j + (Aᵀy)_j + z_j, with H symmetric: (Hx)_j = H.col(j)·x.
    double s = qp.H.col(j).dot(x) + qp.g[j] + z[j];
    if (m > 0) s += qp.A.col(j).dot(y);
    r.dual = std::max(r.dual, std::abs(s));
    r.primal = std::max(r.primal, Violation(x[j], qp.lb[j], qp.ub[j]));
    r.complementarity =
        std::max(r.complementarity, Complementarity(x[j], z[j], qp.lb[j], qp.ub[j]));
  }
  for (Eigen::Index i = 0; i < m; ++i) {
    const double v = qp.A.row(i).dot(x);
    r.primal = std::max(r.primal, Violation(v, qp.lbA[i], qp.ubA[i]));
    r.complementarity = std::max(r.complementarity, Complementarity(v, y[i], qp.lbA[i], qp.ubA[i]));
  }
  return r;
}

}  // namespace quadmpc::qp
