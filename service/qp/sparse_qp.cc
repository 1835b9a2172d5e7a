#include "service/qp/sparse_qp.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace quadmpc::qp {
namespace {

bool AllFinite(const Eigen::SparseMatrix<double>& M) {
  for (int k = 0; k < M.outerSize(); ++k) {
    for (Eigen::SparseMatrix<double>::InnerIterator it(M, k); it; ++it) {
      if (!std::isfinite(it.value())) return false;
    }
  }
  return true;
}

}  // namespace

std::string CheckSparseQp(const SparseQp& qp) {
  std::ostringstream msg;
  const Eigen::Index n = qp.q.size();
  const Eigen::Index m = qp.l.size();
  if (qp.P.rows() != n || qp.P.cols() != n) {
    msg << "P is " << qp.P.rows() << "x" << qp.P.cols() << ", expected n x n with n = " << n
        << " (the size of q)";
    return msg.str();
  }
  for (int k = 0; k < qp.P.outerSize(); ++k) {
    for (Eigen::SparseMatrix<double>::InnerIterator it(qp.P, k); it; ++it) {
      if (it.row() > it.col()) {
        msg << "P has an entry below the diagonal at (" << it.row() << ", " << it.col()
            << "); store the upper triangle only";
        return msg.str();
      }
    }
  }
  if (qp.A.cols() != n) {
    msg << "A has " << qp.A.cols() << " columns, expected n = " << n;
    return msg.str();
  }
  if (qp.A.rows() != m) {
    msg << "A has " << qp.A.rows() << " rows, but l has " << m << " entries";
    return msg.str();
  }
  if (qp.u.size() != m) {
    msg << "u has " << qp.u.size() << " entries, expected m = " << m;
    return msg.str();
  }
  for (Eigen::Index i = 0; i < m; ++i) {
    if (std::isnan(qp.l[i]) || std::isnan(qp.u[i])) {
      msg << "l or u is NaN at row " << i;
      return msg.str();
    }
    if (qp.l[i] > qp.u[i]) {
      msg << "l[" << i << "] = " << qp.l[i] << " > u[" << i << "] = " << qp.u[i];
      return msg.str();
    }
  }
  return {};
}

bool HasNonFiniteData(const SparseQp& qp) {
  if (!qp.q.allFinite() || !AllFinite(qp.P) || !AllFinite(qp.A)) return true;
  return qp.l.hasNaN() || qp.u.hasNaN();
}

double SparseObjective(const SparseQp& qp, const Eigen::Ref<const Eigen::VectorXd>& x) {
  double quad = 0.0;
  for (int j = 0; j < qp.P.outerSize(); ++j) {
    for (Eigen::SparseMatrix<double>::InnerIterator it(qp.P, j); it; ++it) {
      const double v = it.value() * x[it.row()] * x[j];
      quad += (it.row() == j) ? 0.5 * v : v;
    }
  }
  return quad + qp.q.dot(x);
}

KktResiduals ComputeKktResiduals(const SparseQp& qp, const Eigen::Ref<const Eigen::VectorXd>& x,
                                 const Eigen::Ref<const Eigen::VectorXd>& y) {
  KktResiduals r;
  const Eigen::VectorXd Ax = qp.A * x;
  for (Eigen::Index i = 0; i < Ax.size(); ++i) {
    const double lo = qp.l[i] <= -kInfinity ? -INFINITY : qp.l[i];
    const double hi = qp.u[i] >= kInfinity ? INFINITY : qp.u[i];
    r.primal = std::max({r.primal, lo - Ax[i], Ax[i] - hi});
    double comp = 0.0;
    if (y[i] > 0) {
      comp = std::isfinite(hi) ? std::min(y[i], std::abs(hi - Ax[i])) : y[i];
    } else if (y[i] < 0) {
      comp = std::isfinite(lo) ? std::min(-y[i], std::abs(Ax[i] - lo)) : -y[i];
    }
    r.complementarity = std::max(r.complementarity, comp);
  }
  const Eigen::VectorXd Px = qp.P.selfadjointView<Eigen::Upper>() * x;
  const Eigen::VectorXd grad = Px + qp.q + qp.A.transpose() * y;
  r.dual = grad.size() ? grad.lpNorm<Eigen::Infinity>() : 0.0;
  return r;
}

}  // namespace quadmpc::qp
