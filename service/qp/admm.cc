#include "service/qp/admm.h"

#include "service/qp/settings_check.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace quadmpc::qp {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kRhoMin = 1e-6;
constexpr double kRhoMax = 1e6;
constexpr double kRhoEqualityFactor = 1e3;
constexpr double kEqualityTolerance = 1e-4;  // u − l below this: an equality row (OSQP).
constexpr double kMinScaling = 1e-4;
constexpr double kMaxScaling = 1e4;
constexpr double kDivisionTolerance = 1e-30;

using SpMat = Eigen::SparseMatrix<double>;

double LimitScaling(double v) {
  if (v < kMinScaling) return 1.0;
  return std::min(v, kMaxScaling);
}

double InfNorm(const Eigen::VectorXd& v) { return v.size() ? v.lpNorm<Eigen::Infinity>() : 0.0; }

// out = P x with P the upper triangle of a symmetric matrix.
void SymUpperTimes(const SpMat& P, const Eigen::VectorXd& x, Eigen::VectorXd& out) {
  out.setZero();
  const int* outer = P.outerIndexPtr();
  const int* inner = P.innerIndexPtr();
  const double* val = P.valuePtr();
  for (int j = 0; j < P.outerSize(); ++j) {
    const double xj = x[j];
    double acc = 0.0;
    for (int p = outer[j]; p < outer[j + 1]; ++p) {
      const int i = inner[p];
      out[i] += val[p] * xj;
      if (i != j) acc += val[p] * x[i];
    }
    out[j] += acc;
  }
}

void Times(const SpMat& A, const Eigen::VectorXd& x, Eigen::VectorXd& out) {
  out.setZero();
  const int* outer = A.outerIndexPtr();
  const int* inner = A.innerIndexPtr();
  const double* val = A.valuePtr();
  for (int j = 0; j < A.outerSize(); ++j) {
    const double xj = x[j];
    for (int p = outer[j]; p < outer[j + 1]; ++p) out[inner[p]] += val[p] * xj;
  }
}

void TransposeTimes(const SpMat& A, const Eigen::VectorXd& y, Eigen::VectorXd& out) {
  const int* outer = A.outerIndexPtr();
  const int* inner = A.innerIndexPtr();
  const double* val = A.valuePtr();
  for (int j = 0; j < A.outerSize(); ++j) {
    double acc = 0.0;
    for (int p = outer[j]; p < outer[j + 1]; ++p) acc += val[p] * y[inner[p]];
    out[j] = acc;
  }
}

bool SamePattern(const SpMat& a, const SpMat& b) {
  if (a.rows() != b.rows() || a.cols() != b.cols() || a.nonZeros() != b.nonZeros()) return false;
  if (!b.isCompressed()) return false;
  return std::equal(a.outerIndexPtr(), a.outerIndexPtr() + a.outerSize() + 1, b.outerIndexPtr()) &&
         std::equal(a.innerIndexPtr(), a.innerIndexPtr() + a.nonZeros(), b.innerIndexPtr());
}

bool AllFinite(const SpMat& M) {
  for (int p = 0; p < M.nonZeros(); ++p) {
    if (!std::isfinite(M.valuePtr()[p])) return false;
  }
  return true;
}

}  // namespace

std::vector<std::string> AdmmSettings::Validate() const {
  std::vector<std::string> errors;
  auto add = [&](const char* field, const char* range, double value) {
    AddSettingError(field, range, value, &errors);
  };
  ValidateCommonSettings(common, &errors);
  if (!(rho > 0) || !std::isfinite(rho)) add("rho", "> 0", rho);
  if (!(sigma > 0) || !std::isfinite(sigma)) add("sigma", "> 0", sigma);
  if (!(alpha > 0 && alpha < 2)) add("alpha", "in (0, 2)", alpha);
  if (scaling_iterations < 0 || scaling_iterations > 100)
    add("scaling_iterations", "in [0, 100]", scaling_iterations);
  if (adaptive_rho_interval < 1) add("adaptive_rho_interval", ">= 1", adaptive_rho_interval);
  if (!(adaptive_rho_tolerance >= 1)) add("adaptive_rho_tolerance", ">= 1", adaptive_rho_tolerance);
  if (check_termination < 1) add("check_termination", ">= 1", check_termination);
  if (!(eps_primal_infeasible > 0)) add("eps_primal_infeasible", "> 0", eps_primal_infeasible);
  if (!(eps_dual_infeasible > 0)) add("eps_dual_infeasible", "> 0", eps_dual_infeasible);
  if (!(polish_delta > 0)) add("polish_delta", "> 0", polish_delta);
  if (polish_refine_iterations < 0 || polish_refine_iterations > 50)
    add("polish_refine_iterations", "in [0, 50]", polish_refine_iterations);
  return errors;
}

namespace {
void ThrowIfInvalid(const AdmmSettings& s) {
  const auto errors = s.Validate();
  if (errors.empty()) return;
  std::string all = "AdmmSettings: ";
  for (size_t i = 0; i < errors.size(); ++i) all += (i ? "; " : "") + errors[i];
  throw std::invalid_argument(all);
}
}  // namespace

void AdmmSolver::Setup(const SparseQp& qp, const AdmmSettings& settings) {
  ThrowIfInvalid(settings);
  if (const std::string msg = CheckSparseQp(qp); !msg.empty()) {
    throw std::invalid_argument("AdmmSolver::Setup: " + msg);
  }
  settings_ = settings;
  n_ = qp.num_variables();
  m_ = qp.num_constraints();
  P_ = qp.P;
  P_.makeCompressed();
  A_ = qp.A;
  A_.makeCompressed();
  Ps_ = P_;
  As_ = A_;
  q_ = qp.q;
  l_ = qp.l;
  u_ = qp.u;
  qs_.resize(n_);
  ls_.resize(m_);
  us_.resize(m_);
  D_.setOnes(n_);
  E_.setOnes(m_);
  D_inv_.setOnes(n_);
  E_inv_.setOnes(m_);
  ruiz_d_.resize(n_);
  ruiz_e_.resize(m_);

  // KKT pattern (upper triangle): columns 0..n-1 hold P's column plus the diagonal;
  // column n+i holds row i of A (rows j < n) and the diagonal −1/ρ_i.
  const int nk = n_ + m_;
  std::vector<int> col_count(nk, 0);
  for (int j = 0; j < n_; ++j) {
    bool has_diag = false;
    for (SpMat::InnerIterator it(P_, j); it; ++it) has_diag |= (it.row() == j);
    col_count[j] =
        static_cast<int>(P_.outerIndexPtr()[j + 1] - P_.outerIndexPtr()[j]) + (has_diag ? 0 : 1);
  }
  for (int j = 0; j < n_; ++j) {
    for (SpMat::InnerIterator it(A_, j); it; ++it) ++col_count[n_ + it.row()];
  }
  for (int i = 0; i < m_; ++i) ++col_count[n_ + i];
  SpMat K(nk, nk);
  std::vector<int> outer(nk + 1, 0);
  for (int j = 0; j < nk; ++j) outer[j + 1] = outer[j] + col_count[j];
  const int nnz_k = outer[nk];
  std::vector<int> inner(nnz_k);
  std::vector<int> fill(outer.begin(), outer.end() - 1);
  p_to_k_.assign(P_.nonZeros(), 0);
  a_to_k_.assign(A_.nonZeros(), 0);
  p_diag_k_.assign(n_, 0);
  c_diag_k_.assign(m_, 0);
  for (int j = 0; j < n_; ++j) {
    bool has_diag = false;
    for (int p = P_.outerIndexPtr()[j]; p < P_.outerIndexPtr()[j + 1]; ++p) {
      const int i = P_.innerIndexPtr()[p];
      const int pos = fill[j]++;
      inner[pos] = i;
      p_to_k_[p] = pos;
      if (i == j) {
        has_diag = true;
        p_diag_k_[j] = pos;
      }
    }
    if (!has_diag) {
      const int pos = fill[j]++;
      inner[pos] = j;
      p_diag_k_[j] = pos;
    }
  }
  for (int j = 0; j < n_; ++j) {  // Columns of A in order: rows j ascending in each K column.
    for (int p = A_.outerIndexPtr()[j]; p < A_.outerIndexPtr()[j + 1]; ++p) {
      const int i = A_.innerIndexPtr()[p];
      const int pos = fill[n_ + i]++;
      inner[pos] = j;
      a_to_k_[p] = pos;
    }
  }
  for (int i = 0; i < m_; ++i) {
    const int pos = fill[n_ + i]++;
    inner[pos] = n_ + i;
    c_diag_k_[i] = pos;
  }
  {
    std::vector<Eigen::Triplet<double>> trip;
    trip.reserve(nnz_k);
    for (int j = 0; j < nk; ++j) {
      for (int p = outer[j]; p < outer[j + 1]; ++p) trip.emplace_back(inner[p], j, 1.0);
    }
    K.setFromTriplets(trip.begin(), trip.end());
    K.makeCompressed();
    // setFromTriplets sorts rows; our construction is already sorted per column (P rows
    // ascending and <= j, diagonal last; A part rows < n then the diagonal), so storage
    // positions agree. Verify.
    if (!std::equal(inner.begin(), inner.end(), K.innerIndexPtr())) {
      throw std::logic_error("AdmmSolver::Setup: KKT pattern construction out of order");
    }
  }
  kkt_.Setup(K);
  polish_kkt_.Setup(K);

  row_type_.setZero(m_);
  rho_vec_.resize(m_);
  rho_inv_vec_.resize(m_);
  x_.setZero(n_);
  z_.setZero(m_);
  y_.setZero(m_);
  x_prev_.setZero(n_);
  x_saved_.setZero(n_);
  y_saved_.setZero(m_);
  z_saved_.setZero(m_);
  z_prev_.setZero(m_);
  y_prev_.setZero(m_);
  delta_x_.setZero(n_);
  delta_y_.setZero(m_);
  rhs_.setZero(nk);
  work_n_.setZero(n_);
  work_n2_.setZero(n_);
  work_m_.setZero(m_);
  work_m2_.setZero(m_);
  sol_.setZero(nk);
  res_.setZero(nk);
  active_.setZero(m_);
  x_out_.setZero(n_);
  y_out_.setZero(m_);
  x_start_.setZero(n_);
  y_start_.setZero(m_);
  have_start_ = false;
  rho_ = settings_.rho;
  num_refactor_ = 0;
  matrices_dirty_ = vectors_dirty_ = true;
  non_finite_ = HasNonFiniteData(qp);
  info_ = SolveInfo{};
  set_up_ = true;
}

SolveStatus AdmmSolver::UpdateVectors(const Eigen::Ref<const Eigen::VectorXd>& q,
                                      const Eigen::Ref<const Eigen::VectorXd>& l,
                                      const Eigen::Ref<const Eigen::VectorXd>& u) {
  if (!set_up_ || q.size() != n_ || l.size() != m_ || u.size() != m_) {
    return SolveStatus::kInvalidInput;
  }
  for (int i = 0; i < m_; ++i) {
    if (l[i] > u[i]) return SolveStatus::kInvalidInput;
  }
  q_ = q;
  l_ = l;
  u_ = u;
  vectors_dirty_ = true;
  non_finite_ = !q_.allFinite() || l_.hasNaN() || u_.hasNaN() || !AllFinite(P_) || !AllFinite(A_);
  return SolveStatus::kSolved;
}

SolveStatus AdmmSolver::Update(const SparseQp& qp) {
  if (!set_up_ || !SamePattern(P_, qp.P) || !SamePattern(A_, qp.A)) {
    return SolveStatus::kInvalidInput;
  }
  if (qp.q.size() != n_ || qp.l.size() != m_ || qp.u.size() != m_)
    return SolveStatus::kInvalidInput;
  for (int i = 0; i < m_; ++i) {
    if (qp.l[i] > qp.u[i]) return SolveStatus::kInvalidInput;
  }
  std::copy(qp.P.valuePtr(), qp.P.valuePtr() + P_.nonZeros(), P_.valuePtr());
  std::copy(qp.A.valuePtr(), qp.A.valuePtr() + A_.nonZeros(), A_.valuePtr());
  matrices_dirty_ = true;
  return UpdateVectors(qp.q, qp.l, qp.u);
}

void AdmmSolver::UpdateSettings(const AdmmSettings& settings) {
  ThrowIfInvalid(settings);
  const double rho = settings_.rho, sigma = settings_.sigma;
  const int scaling = settings_.scaling_iterations;
  settings_ = settings;
  settings_.rho = rho;
  settings_.sigma = sigma;
  settings_.scaling_iterations = scaling;
}

SolveStatus AdmmSolver::WarmStart(const Eigen::Ref<const Eigen::VectorXd>& x,
                                  const Eigen::Ref<const Eigen::VectorXd>& y) {
  if (!set_up_ || x.size() != n_ || y.size() != m_) return SolveStatus::kInvalidInput;
  if (!x.allFinite() || !y.allFinite()) return SolveStatus::kNonFiniteInput;
  x_start_ = x;
  y_start_ = y;
  have_start_ = true;
  return SolveStatus::kSolved;
}

void AdmmSolver::Scale() {
  std::copy(P_.valuePtr(), P_.valuePtr() + P_.nonZeros(), Ps_.valuePtr());
  std::copy(A_.valuePtr(), A_.valuePtr() + A_.nonZeros(), As_.valuePtr());
  qs_ = q_;
  D_.setOnes();
  E_.setOnes();
  c_ = 1.0;
  double* pv = Ps_.valuePtr();
  double* av = As_.valuePtr();
  const int* p_outer = Ps_.outerIndexPtr();
  const int* p_inner = Ps_.innerIndexPtr();
  const int* a_outer = As_.outerIndexPtr();
  const int* a_inner = As_.innerIndexPtr();
  for (int iter = 0; iter < settings_.scaling_iterations; ++iter) {
    ruiz_d_.setZero();
    ruiz_e_.setZero();
    for (int j = 0; j < n_; ++j) {
      for (int p = p_outer[j]; p < p_outer[j + 1]; ++p) {
        const double a = std::abs(pv[p]);
        ruiz_d_[j] = std::max(ruiz_d_[j], a);
        ruiz_d_[p_inner[p]] = std::max(ruiz_d_[p_inner[p]], a);
      }
      for (int p = a_outer[j]; p < a_outer[j + 1]; ++p) {
        const double a = std::abs(av[p]);
        ruiz_d_[j] = std::max(ruiz_d_[j], a);
        ruiz_e_[a_inner[p]] = std::max(ruiz_e_[a_inner[p]], a);
      }
    }
    for (int j = 0; j < n_; ++j) ruiz_d_[j] = 1.0 / std::sqrt(LimitScaling(ruiz_d_[j]));
    for (int i = 0; i < m_; ++i) ruiz_e_[i] = 1.0 / std::sqrt(LimitScaling(ruiz_e_[i]));
    for (int j = 0; j < n_; ++j) {
      for (int p = p_outer[j]; p < p_outer[j + 1]; ++p) pv[p] *= ruiz_d_[p_inner[p]] * ruiz_d_[j];
      for (int p = a_outer[j]; p < a_outer[j + 1]; ++p) av[p] *= ruiz_e_[a_inner[p]] * ruiz_d_[j];
    }
    qs_.array() *= ruiz_d_.array();
    D_.array() *= ruiz_d_.array();
    E_.array() *= ruiz_e_.array();
    // Cost scaling: 1 / max(mean column norm of P, ‖q‖∞).
    ruiz_d_.setZero();
    for (int j = 0; j < n_; ++j) {
      for (int p = p_outer[j]; p < p_outer[j + 1]; ++p) {
        const double a = std::abs(pv[p]);
        ruiz_d_[j] = std::max(ruiz_d_[j], a);
        ruiz_d_[p_inner[p]] = std::max(ruiz_d_[p_inner[p]], a);
      }
    }
    const double mean_p = n_ ? ruiz_d_.mean() : 0.0;
    const double cost = 1.0 / LimitScaling(std::max(LimitScaling(mean_p), InfNorm(qs_)));
    for (int p = 0; p < Ps_.nonZeros(); ++p) pv[p] *= cost;
    qs_ *= cost;
    c_ *= cost;
  }
  D_inv_ = D_.cwiseInverse();
  E_inv_ = E_.cwiseInverse();
  c_inv_ = 1.0 / c_;
}

void AdmmSolver::ScaleVectors() {
  qs_ = c_ * D_.cwiseProduct(q_);
  for (int i = 0; i < m_; ++i) {
    ls_[i] = l_[i] <= -kInfinity ? -kInf : E_[i] * l_[i];
    us_[i] = u_[i] >= kInfinity ? kInf : E_[i] * u_[i];
  }
}

void AdmmSolver::ComputeRhoVector() {
  for (int i = 0; i < m_; ++i) {
    const bool lo_inf = l_[i] <= -kInfinity, hi_inf = u_[i] >= kInfinity;
    if (lo_inf && hi_inf) {
      row_type_[i] = -1;
      rho_vec_[i] = kRhoMin;
    } else if (u_[i] - l_[i] < kEqualityTolerance) {
      row_type_[i] = 1;
      rho_vec_[i] = kRhoEqualityFactor * rho_;
    } else {
      row_type_[i] = 0;
      rho_vec_[i] = rho_;
    }
    rho_inv_vec_[i] = 1.0 / rho_vec_[i];
  }
}

bool AdmmSolver::FillAndFactorKkt() {
  double* kv = kkt_.values();
  std::fill(kv, kv + kkt_.num_values(), 0.0);
  for (int p = 0; p < Ps_.nonZeros(); ++p) kv[p_to_k_[p]] += Ps_.valuePtr()[p];
  for (int j = 0; j < n_; ++j) kv[p_diag_k_[j]] += settings_.sigma;
  for (int p = 0; p < As_.nonZeros(); ++p) kv[a_to_k_[p]] = As_.valuePtr()[p];
  for (int i = 0; i < m_; ++i) kv[c_diag_k_[i]] = -rho_inv_vec_[i];
  ++num_refactor_;
  return kkt_.Factor() && kkt_.num_positive_pivots() == n_;
}

void AdmmSolver::ComputeResiduals(double* prim, double* dual, double* eps_prim, double* eps_dual,
                                  double* prim_scaled_norm, double* dual_scaled_norm) {
  // Primal: E⁻¹(Āx − z).
  Times(As_, x_, work_m_);
  double r = 0, ax = 0, zn = 0, rs = 0, axs = 0, zs = 0;
  for (int i = 0; i < m_; ++i) {
    const double ei = E_inv_[i];
    rs = std::max(rs, std::abs(work_m_[i] - z_[i]));
    axs = std::max(axs, std::abs(work_m_[i]));
    zs = std::max(zs, std::abs(z_[i]));
    r = std::max(r, ei * std::abs(work_m_[i] - z_[i]));
    ax = std::max(ax, ei * std::abs(work_m_[i]));
    zn = std::max(zn, ei * std::abs(z_[i]));
  }
  *prim = r;
  *eps_prim = settings_.common.eps_abs + settings_.common.eps_rel * std::max(ax, zn);
  *prim_scaled_norm = rs / (std::max(axs, zs) + 1e-10);
  // Dual: c⁻¹ D⁻¹ (P̄x + q̄ + Ā'y).
  SymUpperTimes(Ps_, x_, work_n_);
  TransposeTimes(As_, y_, work_n2_);
  double d = 0, px = 0, aty = 0, qn = 0, ds = 0, pxs = 0, atys = 0, qs = 0;
  for (int j = 0; j < n_; ++j) {
    const double s = c_inv_ * D_inv_[j];
    const double g = work_n_[j] + qs_[j] + work_n2_[j];
    ds = std::max(ds, std::abs(g));
    pxs = std::max(pxs, std::abs(work_n_[j]));
    atys = std::max(atys, std::abs(work_n2_[j]));
    qs = std::max(qs, std::abs(qs_[j]));
    d = std::max(d, s * std::abs(g));
    px = std::max(px, s * std::abs(work_n_[j]));
    aty = std::max(aty, s * std::abs(work_n2_[j]));
    qn = std::max(qn, s * std::abs(qs_[j]));
  }
  *dual = d;
  *eps_dual = settings_.common.eps_abs + settings_.common.eps_rel * std::max({px, aty, qn});
  *dual_scaled_norm = ds / (std::max({pxs, atys, qs}) + 1e-10);
}

bool AdmmSolver::PrimalInfeasible() {
  // Unscaled δy = E δȳ (the positive factor c⁻¹ drops out after normalisation), projected
  // onto the polar of the recession cone of [l, u].
  double norm = 0;
  for (int i = 0; i < m_; ++i) {
    double v = E_[i] * delta_y_[i];
    if (u_[i] >= kInfinity) v = std::min(v, 0.0);
    if (l_[i] <= -kInfinity) v = std::max(v, 0.0);
    work_m_[i] = v;
    norm = std::max(norm, std::abs(v));
  }
  if (norm <= kDivisionTolerance) return false;
  const double eps = settings_.eps_primal_infeasible;
  double support = 0;
  for (int i = 0; i < m_; ++i) {
    const double v = work_m_[i] / norm;
    work_m_[i] = v;
    if (v > 0) support += u_[i] * v;
    if (v < 0) support += l_[i] * v;
  }
  if (!(support < -eps)) return false;
  // A'δy = D⁻¹ Ā' E⁻¹ δy.
  work_m2_ = E_inv_.cwiseProduct(work_m_);
  TransposeTimes(As_, work_m2_, work_n_);
  for (int j = 0; j < n_; ++j) {
    if (std::abs(D_inv_[j] * work_n_[j]) > eps) return false;
  }
  return true;
}

bool AdmmSolver::DualInfeasible() {
  // Unscaled δx = D δx̄.
  double norm = 0;
  for (int j = 0; j < n_; ++j) norm = std::max(norm, std::abs(D_[j] * delta_x_[j]));
  if (norm <= kDivisionTolerance) return false;
  const double eps = settings_.eps_dual_infeasible;
  // q'δx = c⁻¹ q̄'δx̄.
  if (!(c_inv_ * qs_.dot(delta_x_) / norm < -eps)) return false;
  SymUpperTimes(Ps_, delta_x_, work_n_);
  for (int j = 0; j < n_; ++j) {
    if (std::abs(c_inv_ * D_inv_[j] * work_n_[j]) / norm > eps) return false;
  }
  Times(As_, delta_x_, work_m_);
  for (int i = 0; i < m_; ++i) {
    const double v = E_inv_[i] * work_m_[i] / norm;
    const bool lo_inf = l_[i] <= -kInfinity, hi_inf = u_[i] >= kInfinity;
    if (hi_inf && !lo_inf) {
      if (v < -eps) return false;
    } else if (lo_inf && !hi_inf) {
      if (v > eps) return false;
    } else if (!lo_inf && !hi_inf) {
      if (std::abs(v) > eps) return false;
    }
  }
  return true;
}

bool AdmmSolver::Polish(double prim, double dual) {
  const double delta = settings_.polish_delta;
  const double sign_tol = settings_.common.eps_abs;
  for (int i = 0; i < m_; ++i) {
    if (row_type_[i] == 1) {
      active_[i] = -1;
    } else if (z_[i] - ls_[i] < -y_[i]) {
      active_[i] = -1;
    } else if (us_[i] - z_[i] < y_[i]) {
      active_[i] = 1;
    } else {
      active_[i] = 0;
    }
  }
  // A guessed row whose multiplier comes out with the wrong sign is dropped and the
  // reduced system solved again (a few passes). This happens with degenerate active
  // sets, e.g. a variable pinned by l = u that also sits on other rows at their bound
  // (swing-leg forces fixed at 0 and their friction-pyramid rows at 0 <= 0): the
  // regularised solve splits the multiplier between dependent rows, some with the
  // wrong sign, though x is right.
  constexpr int kPolishPasses = 4;
  bool signs_ok = false;
  for (int pass = 0; pass < kPolishPasses && !signs_ok; ++pass) {
    double* kv = polish_kkt_.values();
    std::fill(kv, kv + polish_kkt_.num_values(), 0.0);
    for (int p = 0; p < Ps_.nonZeros(); ++p) kv[p_to_k_[p]] += Ps_.valuePtr()[p];
    for (int j = 0; j < n_; ++j) kv[p_diag_k_[j]] += delta;
    for (int j = 0; j < n_; ++j) {
      for (int p = As_.outerIndexPtr()[j]; p < As_.outerIndexPtr()[j + 1]; ++p) {
        kv[a_to_k_[p]] = active_[As_.innerIndexPtr()[p]] ? As_.valuePtr()[p] : 0.0;
      }
    }
    for (int i = 0; i < m_; ++i) kv[c_diag_k_[i]] = active_[i] ? -delta : -1.0;
    if (!polish_kkt_.Factor()) return false;
    // rhs = [−q̄; b_active].
    for (int j = 0; j < n_; ++j) rhs_[j] = -qs_[j];
    for (int i = 0; i < m_; ++i) {
      rhs_[n_ + i] = active_[i] < 0 ? ls_[i] : (active_[i] > 0 ? us_[i] : 0.0);
    }
    sol_ = rhs_;
    polish_kkt_.Solve(sol_);
    for (int it = 0; it < settings_.polish_refine_iterations; ++it) {
      // res = rhs − K₀ sol, K₀ the unregularised reduced KKT.
      work_n_ = sol_.head(n_);
      SymUpperTimes(Ps_, work_n_, work_n2_);
      for (int i = 0; i < m_; ++i) work_m_[i] = active_[i] ? sol_[n_ + i] : 0.0;
      TransposeTimes(As_, work_m_, x_prev_);  // x_prev_ as scratch (n)
      Times(As_, work_n_, work_m2_);
      for (int j = 0; j < n_; ++j) res_[j] = rhs_[j] - work_n2_[j] - x_prev_[j];
      for (int i = 0; i < m_; ++i) {
        res_[n_ + i] = active_[i] ? rhs_[n_ + i] - work_m2_[i] : rhs_[n_ + i] + sol_[n_ + i];
      }
      polish_kkt_.Solve(res_);
      sol_ += res_;
    }
    if (!sol_.allFinite()) return false;
    // Multiplier signs must match the guessed active bounds.
    signs_ok = true;
    for (int i = 0; i < m_; ++i) {
      if (row_type_[i] == 1) continue;
      const double yi = sol_[n_ + i] * E_[i] * c_inv_;
      if ((active_[i] < 0 && yi > sign_tol) || (active_[i] > 0 && yi < -sign_tol)) {
        active_[i] = 0;
        signs_ok = false;
      }
    }
  }
  if (!signs_ok) return false;
  // Residuals of the polished point: keep the ADMM point if they are worse.
  // Save the ADMM iterate in buffers of its own: ComputeResiduals() below uses the work
  // vectors as scratch.
  x_saved_ = x_;
  y_saved_ = y_;
  z_saved_ = z_;
  x_ = sol_.head(n_);
  for (int i = 0; i < m_; ++i) y_[i] = active_[i] ? sol_[n_ + i] : 0.0;
  Times(As_, x_, z_);
  for (int i = 0; i < m_; ++i) z_[i] = std::clamp(z_[i], ls_[i], us_[i]);
  double pp, pd, ep, ed, ps, ds;
  ComputeResiduals(&pp, &pd, &ep, &ed, &ps, &ds);
  if (pp <= std::max(prim, 1e-9) && pd <= std::max(dual, 1e-9)) {
    info_.primal_residual = pp;
    info_.dual_residual = pd;
    return true;
  }
  x_ = x_saved_;
  y_ = y_saved_;
  z_ = z_saved_;
  return false;
}

void AdmmSolver::Unscale() {
  x_out_ = D_.cwiseProduct(x_);
  y_out_ = c_inv_ * E_.cwiseProduct(y_);
}

void AdmmSolver::ZeroOutputs() {
  x_out_.setZero();
  y_out_.setZero();
}

SolveStatus AdmmSolver::Solve() {
  const auto t0 = std::chrono::steady_clock::now();
  auto finish = [&](SolveStatus s) {
    info_.status = s;
    info_.solve_time_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return s;
  };
  info_ = SolveInfo{};
  polished_ = false;
  if (!set_up_) return finish(SolveStatus::kInvalidInput);
  if (non_finite_) {
    ZeroOutputs();
    return finish(SolveStatus::kNonFiniteInput);
  }
  bool refactor = false;
  if (matrices_dirty_) {
    Scale();
    matrices_dirty_ = false;
    vectors_dirty_ = true;
    refactor = true;
  }
  if (vectors_dirty_) {
    ScaleVectors();
    // Row types may change with the bounds; ρ per row with them.
    Eigen::VectorXi::Index changed = 0;
    for (int i = 0; i < m_; ++i) {
      const bool lo_inf = l_[i] <= -kInfinity, hi_inf = u_[i] >= kInfinity;
      const int t = (lo_inf && hi_inf) ? -1 : (u_[i] - l_[i] < kEqualityTolerance ? 1 : 0);
      changed += (t != row_type_[i]);
    }
    if (changed || num_refactor_ == 0) refactor = true;
    vectors_dirty_ = false;
  }
  if (!settings_.common.warm_start && !have_start_ && rho_ != settings_.rho) {
    rho_ = settings_.rho;  // A cold start forgets the adapted ρ.
    refactor = true;
  }
  if (refactor) {
    ComputeRhoVector();
    if (!FillAndFactorKkt()) {
      ZeroOutputs();
      return finish(SolveStatus::kNonFiniteSolution);
    }
  }

  // Starting point (scaled): x̄ = D⁻¹x, ȳ = c E⁻¹ y, z̄ = Π(Āx̄).
  if (have_start_) {
    x_ = D_inv_.cwiseProduct(x_start_);
    y_ = c_ * E_inv_.cwiseProduct(y_start_);
    have_start_ = false;
  } else if (settings_.common.warm_start) {
    x_ = D_inv_.cwiseProduct(x_out_);
    y_ = c_ * E_inv_.cwiseProduct(y_out_);
  } else {
    x_.setZero();
    y_.setZero();
  }
  Times(As_, x_, z_);
  for (int i = 0; i < m_; ++i) z_[i] = std::clamp(z_[i], ls_[i], us_[i]);

  const double sigma = settings_.sigma, alpha = settings_.alpha;
  double prim = kInf, dual = kInf, eps_prim = 0, eps_dual = 0, prim_n = 0, dual_n = 0;
  SolveStatus status = SolveStatus::kMaxIterations;
  int iter = 0;
  for (iter = 1; iter <= settings_.common.max_iterations; ++iter) {
    x_prev_ = x_;
    z_prev_ = z_;
    y_prev_ = y_;
    for (int j = 0; j < n_; ++j) rhs_[j] = sigma * x_prev_[j] - qs_[j];
    for (int i = 0; i < m_; ++i) rhs_[n_ + i] = z_prev_[i] - rho_inv_vec_[i] * y_prev_[i];
    kkt_.Solve(rhs_);
    for (int j = 0; j < n_; ++j) x_[j] = alpha * rhs_[j] + (1.0 - alpha) * x_prev_[j];
    for (int i = 0; i < m_; ++i) {
      const double z_tilde = z_prev_[i] + rho_inv_vec_[i] * (rhs_[n_ + i] - y_prev_[i]);
      const double z_relaxed = alpha * z_tilde + (1.0 - alpha) * z_prev_[i];
      const double z_new = std::clamp(z_relaxed + rho_inv_vec_[i] * y_prev_[i], ls_[i], us_[i]);
      y_[i] = y_prev_[i] + rho_vec_[i] * (z_relaxed - z_new);
      z_[i] = z_new;
    }
    const bool last = iter == settings_.common.max_iterations;
    const bool check = (iter % settings_.check_termination == 0) || last;
    const bool adapt = settings_.adaptive_rho && (iter % settings_.adaptive_rho_interval == 0);
    if (!check && !adapt) continue;
    if (!x_.allFinite() || !y_.allFinite()) {
      status = SolveStatus::kNonFiniteSolution;
      break;
    }
    ComputeResiduals(&prim, &dual, &eps_prim, &eps_dual, &prim_n, &dual_n);
    if (check) {
      if (prim <= eps_prim && dual <= eps_dual) {
        status = SolveStatus::kSolved;
        break;
      }
      delta_y_ = y_ - y_prev_;
      if (PrimalInfeasible()) {
        status = SolveStatus::kPrimalInfeasible;
        break;
      }
      delta_x_ = x_ - x_prev_;
      if (DualInfeasible()) {
        status = SolveStatus::kDualInfeasible;
        break;
      }
    }
    if (adapt && !last) {
      double rho_new = rho_ * std::sqrt(prim_n / (dual_n + 1e-10));
      rho_new = std::clamp(rho_new, kRhoMin, kRhoMax);
      if (rho_new > settings_.adaptive_rho_tolerance * rho_ ||
          rho_new < rho_ / settings_.adaptive_rho_tolerance) {
        rho_ = rho_new;
        ComputeRhoVector();
        if (!FillAndFactorKkt()) {
          status = SolveStatus::kNonFiniteSolution;
          break;
        }
      }
    }
  }
  info_.iterations = std::min(iter, settings_.common.max_iterations);
  info_.primal_residual = prim;
  info_.dual_residual = dual;

  switch (status) {
    case SolveStatus::kSolved:
      break;
    case SolveStatus::kMaxIterations:
      if (prim <= 10 * eps_prim && dual <= 10 * eps_dual) status = SolveStatus::kSolvedInaccurate;
      break;
    case SolveStatus::kPrimalInfeasible:
      x_out_.setZero();
      y_out_ = work_m_;  // Normalised certificate δy (unscaled).
      return finish(status);
    case SolveStatus::kDualInfeasible:
      for (int j = 0; j < n_; ++j) x_out_[j] = D_[j] * delta_x_[j];
      x_out_ /= InfNorm(x_out_);
      y_out_.setZero();
      return finish(status);
    default:
      ZeroOutputs();
      x_.setZero();
      y_.setZero();
      return finish(status);
  }
  if (settings_.polish && IsSolved(status)) {
    polished_ = Polish(prim, dual);
    if (polished_ && info_.primal_residual <= eps_prim && info_.dual_residual <= eps_dual) {
      status = SolveStatus::kSolved;
    }
  }
  Unscale();
  info_.objective = 0.0;
  SymUpperTimes(P_, x_out_, work_n_);
  info_.objective = 0.5 * x_out_.dot(work_n_) + q_.dot(x_out_);
  return finish(status);
}

}  // namespace quadmpc::qp
