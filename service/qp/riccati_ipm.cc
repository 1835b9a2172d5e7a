// The Riccati IPM's algorithm: setup, the Mehrotra predictor-corrector iteration over the
// stages, and the solution written back. Its kernels are in riccati_kernels.h, its data
// loading in riccati_ipm_load.cc.
#include "service/qp/riccati_ipm.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "service/qp/riccati_kernels.h"
#include "service/qp/settings_check.h"

namespace quadmpc::qp {
using namespace riccati_kernels;  // NOLINT

std::vector<std::string> RiccatiIpmSettings::Validate() const {
  std::vector<std::string> errors;
  auto add = [&](const char* field, const char* range, double value) {
    AddSettingError(field, range, value, &errors);
  };
  ValidateCommonSettings(common, &errors);
  if (!(eps_complementarity > 0)) add("eps_complementarity", "> 0", eps_complementarity);
  if (!(fraction_to_boundary > 0 && fraction_to_boundary < 1))
    add("fraction_to_boundary", "in (0, 1)", fraction_to_boundary);
  if (!(regularization >= 0) || !std::isfinite(regularization))
    add("regularization", ">= 0", regularization);
  if (!(initial_slack > 0) || !std::isfinite(initial_slack))
    add("initial_slack", "> 0", initial_slack);
  if (!(initial_slack_bound_fraction >= 0) || !std::isfinite(initial_slack_bound_fraction))
    add("initial_slack_bound_fraction", ">= 0", initial_slack_bound_fraction);
  if (!(initial_multiplier_scale >= 0) || !std::isfinite(initial_multiplier_scale))
    add("initial_multiplier_scale", ">= 0", initial_multiplier_scale);
  if (!(divergence_threshold > 1)) add("divergence_threshold", "> 1", divergence_threshold);
  if (max_stall_iterations < 1) add("max_stall_iterations", ">= 1", max_stall_iterations);
  if (!(min_step > 0 && min_step < 1)) add("min_step", "in (0, 1)", min_step);
  return errors;
}

namespace {
void ThrowIfInvalid(const RiccatiIpmSettings& s) {
  const auto errors = s.Validate();
  if (errors.empty()) return;
  std::string all = "RiccatiIpmSettings: ";
  for (size_t i = 0; i < errors.size(); ++i) all += (i ? "; " : "") + errors[i];
  throw std::invalid_argument(all);
}
}  // namespace

void RiccatiIpmSolver::ChooseKernels(Stage& s) {
  // Fixed-size kernels for the 12-state single-rigid-body model with 0..4 legs' forces;
  // everything else runs the same code with dynamic sizes.
  const bool fixed = s.nx == 12 && (s.nx1 == 12 || s.nx1 == 0) && s.nu % 3 == 0 && s.nu <= 12;
  if (fixed) {
    switch (s.nu) {
      case 0:
        s.kernels = &StageKernels<12, 0>::kTable;
        return;
      case 3:
        s.kernels = &StageKernels<12, 3>::kTable;
        return;
      case 6:
        s.kernels = &StageKernels<12, 6>::kTable;
        return;
      case 9:
        s.kernels = &StageKernels<12, 9>::kTable;
        return;
      case 12:
        s.kernels = &StageKernels<12, 12>::kTable;
        return;
      default:
        break;
    }
  }
  s.kernels = &StageKernels<Eigen::Dynamic, Eigen::Dynamic>::kTable;
}

void RiccatiIpmSolver::Setup(const OcpQp& qp, const RiccatiIpmSettings& settings) {
  ThrowIfInvalid(settings);
  if (const std::string msg = CheckOcpQp(qp); !msg.empty()) {
    throw std::invalid_argument("RiccatiIpmSolver::Setup: " + msg);
  }
  settings_ = settings;
  const int n = static_cast<int>(qp.stages.size());
  stages_.assign(n, Stage{});
  Eigen::Index scratch_size = 0;
  for (int k = 0; k < n; ++k) {
    const OcpStage& q = qp.stages[k];
    Stage& s = stages_[k];
    s.nx = q.num_states();
    s.nu = q.num_inputs();
    s.ng = q.num_constraints();
    s.nx1 = q.num_next_states();
    s.nv = s.nu + s.nx;
    s.nr = s.nv + s.ng;
    s.ldv = RoundUp4(s.nv);
    s.H.setZero(s.ldv, s.nv);
    s.hdiag.setZero(s.nv);
    s.AB.setZero(s.nx1, s.nv);
    s.ABt.setZero(s.ldv, s.nx1);
    s.L.setZero(s.ldv, s.nv);
    s.ab_start.assign(s.nv + 1, 0);
    s.ab_row.assign(static_cast<size_t>(s.nv) * s.nx1, 0);
    s.ab_val.assign(static_cast<size_t>(s.nv) * s.nx1, 0.0);
    s.ab_pos.assign(static_cast<size_t>(s.nv) * s.nx1, 0);
    s.ab_nnz = -1;  // no pattern yet
    scratch_size = std::max(scratch_size, static_cast<Eigen::Index>(s.ldv) * s.nx1);
    s.g_cnt.assign(s.ng, 0);
    s.g_col.assign(static_cast<size_t>(s.ng) * s.nv, 0);
    s.g_val.assign(static_cast<size_t>(s.ng) * s.nv, 0.0);
    s.D.setZero(s.ng, s.nu);
    s.Dt.setZero(RoundUp4(s.nu), s.ng);
    for (Eigen::VectorXd* v : {&s.g, &s.v, &s.dv}) v->setZero(s.nv);
    s.tmp_nv.setZero(s.ldv);  // WriteSolution's H v over whole padded columns
    s.lvec.setZero(s.ldv);
    s.rv.setZero(s.ldv);
    s.dinv.setZero(s.ldv);
    for (Eigen::VectorXd* v : {&s.b, &s.pi, &s.dpi, &s.rb, &s.tmp_nx1}) v->setZero(s.nx1);
    for (Eigen::VectorXd* v :
         {&s.lo,  &s.up,  &s.ml,  &s.mu,  &s.gval, &s.tl,  &s.tu,    &s.ll, &s.lu,  &s.rl, &s.ru,
          &s.dtl, &s.dtu, &s.dll, &s.dlu, &s.rcl,  &s.rcu, &s.sigma, &s.wr, &s.itl, &s.itu})
      v->setZero(s.nr);
    ChooseKernels(s);
  }
  scratch_.setZero(scratch_size);
  solution_.Resize(qp);
  have_previous_ = false;
  info_ = SolveInfo{};
  set_up_ = true;
}

void RiccatiIpmSolver::UpdateSettings(const RiccatiIpmSettings& settings) {
  ThrowIfInvalid(settings);
  settings_ = settings;
}

bool RiccatiIpmSolver::SizesMatch(const OcpQp& qp) const {
  if (qp.stages.size() != stages_.size()) return false;
  const int last = static_cast<int>(stages_.size()) - 1;
  for (int k = 0; k <= last; ++k) {
    const OcpStage& q = qp.stages[k];
    const Stage& s = stages_[k];
    const Eigen::Index nx = s.nx, nu = s.nu, ng = s.ng, nx1 = s.nx1;
    if (q.Q.rows() != nx || q.Q.cols() != nx || q.R.rows() != nu || q.R.cols() != nu ||
        q.S.rows() != nu || q.S.cols() != nx || q.q.size() != nx || q.r.size() != nu ||
        q.C.rows() != ng || q.C.cols() != nx || q.D.rows() != ng || q.D.cols() != nu ||
        q.lg.size() != ng || q.ug.size() != ng || q.lbx.size() != nx || q.ubx.size() != nx ||
        q.lbu.size() != nu || q.ubu.size() != nu || q.A.rows() != nx1 || q.b.size() != nx1 ||
        q.B.rows() != nx1)
      return false;
    if (nx1 > 0 && (q.A.cols() != nx || q.B.cols() != nu)) return false;
  }
  if (qp.fix_initial_state && qp.x0.size() != stages_[0].nx) return false;
  return true;
}

void RiccatiIpmSolver::Initialise(const OcpQp& qp) {
  const int n = static_cast<int>(stages_.size());
  const bool warm = settings_.common.warm_start && have_previous_;
  // The previous solution's stage that stage k starts from. Shifted: stage k + 1 where the
  // sizes agree (the last stage, and stages whose input size changed, their own).
  auto source = [&](int k) {
    const int j = settings_.warm_start_shift ? std::min(k + 1, n - 1) : k;
    const Stage& s = stages_[k];
    return solution_.u[j].size() == s.nu && solution_.x[j].size() == s.nx ? j : k;
  };
  for (int k = 0; k < n; ++k) {
    Stage& s = stages_[k];
    double* __restrict v = s.v.data();
    if (warm) {
      const int j = source(k);
      const double* __restrict u = solution_.u[j].data(), * __restrict x = solution_.x[j].data();
      for (int i = 0; i < s.nu; ++i) v[i] = u[i];
      for (int i = 0; i < s.nx; ++i) v[s.nu + i] = x[i];
    } else {
      for (int i = 0; i < s.nv; ++i) v[i] = 0.0;
    }
    double* __restrict pi = s.pi.data();
    for (int i = 0; i < s.nx1; ++i) pi[i] = 0.0;
  }
  if (fixed_x0_) {
    Stage& s = stages_[0];
    const double* __restrict x0 = qp.x0.data();
    double* __restrict x = s.v.data() + s.nu;
    for (int i = 0; i < s.nx; ++i) x[i] = x0[i];
  }
  if (!warm) {
    // Simulate the dynamics with u = 0 so the start is dynamically feasible:
    // x_{k+1} = [B A] [u; x]_k + b_k (the product first, then b, as the residuals).
    for (int k = 0; k + 1 < n; ++k) {
      const Stage& s = stages_[k];
      Stage& next = stages_[k + 1];
      const int nx1 = s.nx1;
      const double* __restrict b = s.b.data();
      double* __restrict x = next.v.data() + next.nu;
      Eigen::Map<Eigen::VectorXd>(x, nx1).noalias() = s.AB * s.v;
      for (int i = 0; i < nx1; ++i) x[i] += b[i];
    }
  }
  double l0 = settings_.initial_slack;
  double s0 = l0;
  if (!warm) s0 = std::max(s0, settings_.initial_slack_bound_fraction * bound_norm_);
  if (settings_.initial_multiplier_scale > 0.0) {
    // λ ≈ H v at a solution, v of the order of the slack scale s0 (see the setting).
    const double lam0 = settings_.initial_multiplier_scale * s0 * hessian_scale_;
    if (lam0 > 0.0 && std::isfinite(lam0)) l0 = lam0;
  }
  for (Stage& s : stages_) {
    const int nv = s.nv;
    const double* __restrict v = s.v.data();
    double* __restrict gv = s.gval.data();
    for (int i = 0; i < nv; ++i) gv[i] = v[i];
    StageKernels<Eigen::Dynamic, Eigen::Dynamic>::RowsTimes(s, v, gv + nv);
    const double* __restrict ml = s.ml.data(), * __restrict mu = s.mu.data();
    const double* __restrict lo = s.lo.data(), * __restrict up = s.up.data();
    double* __restrict tl = s.tl.data(), * __restrict tu = s.tu.data();
    double* __restrict ll = s.ll.data(), * __restrict lu = s.lu.data();
    // Slacks from the rows, at least s0, and multipliers l0 on present sides; the neutral
    // values (t = 1, λ = 0) on absent ones. Four rows at a time (vector selects: the
    // compiler branches on scalar ones), then the rest.
    const Vec4 zero = {0.0, 0.0, 0.0, 0.0}, one = {1.0, 1.0, 1.0, 1.0};
    const Vec4 s0v = {s0, s0, s0, s0}, l0v = {l0, l0, l0, l0};
    int i = 0;
    for (; i + 4 <= s.nr; i += 4) {
      const Mask4 has_l = Load4(ml + i) != zero, has_u = Load4(mu + i) != zero;
      const Vec4 row = Load4(gv + i);
      const Vec4 dl = row - Load4(lo + i), du = Load4(up + i) - row;
      Store4(tl + i, has_l ? (dl < s0v ? s0v : dl) : one);  // std::max(dl, s0)
      Store4(tu + i, has_u ? (du < s0v ? s0v : du) : one);
      Store4(ll + i, has_l ? l0v : zero);
      Store4(lu + i, has_u ? l0v : zero);
    }
    for (; i < s.nr; ++i) {
      tl[i] = ml[i] != 0.0 ? std::max(gv[i] - lo[i], s0) : 1.0;
      tu[i] = mu[i] != 0.0 ? std::max(up[i] - gv[i], s0) : 1.0;
      ll[i] = ml[i] != 0.0 ? l0 : 0.0;
      lu[i] = mu[i] != 0.0 ? l0 : 0.0;
    }
  }
  if (warm) {
    // The previous solution's multipliers (the same stage as the primal start) where they
    // are larger: constraints active before start with their λ instead of l0.
    for (int k = 0; k < n; ++k) {
      Stage& s = stages_[k];
      const int j = source(k);
      if (solution_.y_g[j].size() != s.ng) continue;
      const double* __restrict ml = s.ml.data(), * __restrict mu = s.mu.data();
      double* __restrict ll = s.ll.data(), * __restrict lu = s.lu.data();
      auto take = [&](int row, double y) {  // y > 0: upper side active (OSQP signs)
        if (ml[row] != 0.0) ll[row] = std::max(ll[row], -y);
        if (mu[row] != 0.0) lu[row] = std::max(lu[row], y);
      };
      const double* __restrict y_bu = solution_.y_bu[j].data();
      for (int i = 0; i < s.nu; ++i) take(i, y_bu[i]);
      if (!(j == 0 && fixed_x0_)) {  // (then y_bx[0] is the multiplier of x_0 = x0)
        const double* __restrict y_bx = solution_.y_bx[j].data();
        for (int i = 0; i < s.nx; ++i) take(s.nu + i, y_bx[i]);
      }
      const double* __restrict y_g = solution_.y_g[j].data();
      for (int r = 0; r < s.ng; ++r) take(s.nv + r, y_g[r]);
    }
  }
}

void RiccatiIpmSolver::Residuals(double* stat, double* eq, double* ineq) {
  const int n = static_cast<int>(stages_.size());
  ResidualNorms norms;
  for (int k = 0; k < n; ++k) {
    Stage& s = stages_[k];
    const double* prev_pi = k > 0 ? stages_[k - 1].pi.data() : nullptr;
    const double* x_next = s.nx1 > 0 ? stages_[k + 1].v.data() + stages_[k + 1].nu : nullptr;
    s.kernels->residual(s, prev_pi, x_next, k == 0 && fixed_x0_, &norms);
  }
  comp_max_ = norms.comp_max;
  lam_max_ = norms.lam_max;
  v_max_ = norms.v_max;
  mu_ = num_sides_ ? norms.comp / num_sides_ : 0.0;
  *stat = norms.stat;
  *eq = norms.eq;
  *ineq = norms.ineq;
}

void RiccatiIpmSolver::Step(double alpha, double f) {
  ResidualNorms norms;
  for (Stage& s : stages_) s.kernels->step(s, alpha, f, &norms);
  comp_max_ = norms.comp_max;
  lam_max_ = norms.lam_max;
  v_max_ = norms.v_max;
  mu_ = num_sides_ ? norms.comp / num_sides_ : 0.0;
}

bool RiccatiIpmSolver::Factorise() {
  const int n = static_cast<int>(stages_.size());
  const double reg = settings_.regularization;
  for (int k = n - 1; k >= 0; --k) {
    Stage& s = stages_[k];
    const Stage* next = (k + 1 < n) ? &stages_[k + 1] : nullptr;
    const FactorMode mode = k > 0       ? FactorMode::kInputsAndSchur
                            : fixed_x0_ ? FactorMode::kInputsOnly
                                        : FactorMode::kAll;
    if (!s.kernels->factor(s, next, reg, mode, scratch_.data())) return false;
  }
  return true;
}

// Solves the Newton system with the predictor's (sigma_mu < 0) or the corrector's
// complementarity right-hand sides, writing dv, dt, dλ and, with need_dpi, dpi; returns
// the step-length sums (StepSums).
RiccatiIpmSolver::StepSums RiccatiIpmSolver::SolveNewton(bool need_dpi, double sigma_mu) {
  const int n = static_cast<int>(stages_.size());
  for (int k = n - 1; k >= 0; --k) {
    Stage& s = stages_[k];
    const Stage* next = (k + 1 < n) ? &stages_[k + 1] : nullptr;
    const FactorMode mode = k > 0       ? FactorMode::kInputsAndSchur
                            : fixed_x0_ ? FactorMode::kInputsOnly
                                        : FactorMode::kAll;
    s.kernels->backward(s, next, mode, sigma_mu);
  }
  Stage& first = stages_[0];
  if (fixed_x0_) {
    first.dv.tail(first.nx).setZero();
  } else {
    first.dv.tail(first.nx) = -first.lvec.segment(first.nu, first.nx);
    LowerTransposeSolve(first.L.data() + first.nu * (first.ldv + 1), first.dinv.data() + first.nu,
                        first.nx, first.ldv, first.dv.data() + first.nu);
  }
  StepSums sums;
  for (int k = 0; k < n; ++k) {
    Stage& s = stages_[k];
    Stage* next = (k + 1 < n) ? &stages_[k + 1] : nullptr;
    s.kernels->forward(s, next, k == 0 && fixed_x0_, need_dpi, &sums);
  }
  return sums;
}

void RiccatiIpmSolver::WriteSolution(const OcpQp& qp) {
  const int n = static_cast<int>(stages_.size());
  double obj = 0.0, viol = 0.0;
  const Vec4 zero = {0.0, 0.0, 0.0, 0.0};
  Vec4 viol4 = zero;  // four lanes of viol (a max: the order does not matter)
  for (int k = 0; k < n; ++k) {
    Stage& s = stages_[k];
    const int nu = s.nu, nx = s.nx, nv = s.nv, ng = s.ng, ld = s.ldv;
    const double* __restrict v = s.v.data();
    const double* __restrict ll = s.ll.data(), * __restrict lu = s.lu.data();
    double* __restrict x = solution_.x[k].data(), * __restrict u = solution_.u[k].data();
    double* __restrict y_bu = solution_.y_bu[k].data(), * __restrict y_bx =
                                                            solution_.y_bx[k].data();
    double* __restrict y_g = solution_.y_g[k].data();
    for (int i = 0; i < nu; ++i) {
      u[i] = v[i];
      y_bu[i] = lu[i] - ll[i];
    }
    for (int i = 0; i < nx; ++i) {
      x[i] = v[nu + i];
      y_bx[i] = lu[nu + i] - ll[nu + i];
    }
    for (int r = 0; r < ng; ++r) y_g[r] = lu[nv + r] - ll[nv + r];
    if (s.nx1 > 0) {
      const double* __restrict pi = s.pi.data();
      double* __restrict out = solution_.pi[k].data();
      for (int i = 0; i < s.nx1; ++i) out[i] = pi[i];
    }
    // Objective ½ v'Hv + g'v; H v over whole padded columns (H's rows nv..ld are zero),
    // or from the diagonal (the same value: the other terms are exact zeros).
    double* __restrict hv = s.tmp_nv.data();
    if (s.h_diagonal) {
      const double* __restrict hdiag = s.hdiag.data();
      for (int i = 0; i < nv; ++i) hv[i] = hdiag[i] * v[i];
    } else {
      for (int i = 0; i < ld; ++i) hv[i] = 0.0;
      Gemv<Eigen::Dynamic, Eigen::Dynamic>(ld, nv, s.H.data(), ld, v, 1, hv);
    }
    obj += 0.5 * s.v.dot(s.tmp_nv.head(nv)) + s.g.dot(s.v);
    // Violation of the present sides at the returned point.
    double* __restrict gv = s.gval.data();
    for (int i = 0; i < nv; ++i) gv[i] = v[i];
    StageKernels<Eigen::Dynamic, Eigen::Dynamic>::RowsTimes(s, v, gv + nv);
    const double* __restrict ml = s.ml.data(), * __restrict mu = s.mu.data();
    const double* __restrict lo = s.lo.data(), * __restrict up = s.up.data();
    int i = 0;
    for (; i + 4 <= s.nr; i += 4) {  // absent sides give 0, which leaves viol >= 0 unchanged
      const Vec4 row = Load4(gv + i);
      const Vec4 dl = Load4(ml + i) != zero ? Load4(lo + i) - row : zero;
      const Vec4 du = Load4(mu + i) != zero ? row - Load4(up + i) : zero;
      viol4 = viol4 < dl ? dl : viol4;  // std::max(viol, dl)
      viol4 = viol4 < du ? du : viol4;
    }
    for (; i < s.nr; ++i) {
      viol = std::max(viol, ml[i] != 0.0 ? lo[i] - gv[i] : 0.0);
      viol = std::max(viol, mu[i] != 0.0 ? gv[i] - up[i] : 0.0);
    }
  }
  for (int lane = 0; lane < 4; ++lane) viol = std::max(viol, viol4[lane]);
  if (fixed_x0_) {
    // Multiplier of x_0 = x0 from stationarity in x_0: Q x0 + S'u + q + A'π + C'y_g + y = 0.
    // Eigen's products here (once a solve), as before: the same bits.
    Stage& s = stages_[0];
    const int nv = s.nv;
    s.tmp_nv.head(nv).noalias() = s.H.topRows(nv) * s.v;
    double* __restrict t = s.tmp_nv.data();
    const double* __restrict g = s.g.data();
    for (int i = 0; i < nv; ++i) t[i] += g[i];
    const double* __restrict y_g = solution_.y_g[0].data();
    for (int r = 0; r < s.ng; ++r) {
      const int* col = &s.g_col[static_cast<size_t>(r) * nv];
      const double* val = &s.g_val[static_cast<size_t>(r) * nv];
      for (int a = 0; a < s.g_cnt[r]; ++a) t[col[a]] += val[a] * y_g[r];
    }
    if (s.nx1 > 0) s.tmp_nv.head(nv).noalias() += s.AB.transpose() * s.pi;
    double* __restrict y_bx = solution_.y_bx[0].data();
    for (int i = 0; i < s.nx; ++i) y_bx[i] = -t[s.nu + i];
  }
  (void)qp;
  info_.objective = obj;
  info_.primal_residual = std::max(info_.primal_residual, viol);
}

SolveStatus RiccatiIpmSolver::Solve(const OcpQp& qp) {
  const auto t0 = std::chrono::steady_clock::now();
  auto finish = [&](SolveStatus st) {
    info_.status = st;
    info_.solve_time_s =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return st;
  };
  info_ = SolveInfo{};
  auto zero = [&]() {
    for (auto* vs : {&solution_.x, &solution_.u, &solution_.pi, &solution_.y_g, &solution_.y_bx,
                     &solution_.y_bu})
      for (Eigen::VectorXd& v : *vs) v.setZero();
  };
  if (!set_up_ || !SizesMatch(qp)) return finish(SolveStatus::kInvalidInput);
  equality_margin_ = 0.1 * settings_.common.eps_abs;
  // Non-finite data takes precedence over crossed bounds.
  switch (Load(qp)) {
    case LoadResult::kNonFinite:
      zero();
      return finish(SolveStatus::kNonFiniteInput);
    case LoadResult::kCrossedBounds:
      zero();
      return finish(SolveStatus::kInvalidInput);
    case LoadResult::kLoaded:
      break;
  }
  Initialise(qp);

  // Tolerance scales from the data.
  const double grad_norm = grad_norm_, b_norm = b_norm_, bound_norm = bound_norm_;
  const double eps_abs = settings_.common.eps_abs, eps_rel = settings_.common.eps_rel;
  const double eps_stat = eps_abs + eps_rel * grad_norm;
  const double eps_eq = eps_abs + eps_rel * b_norm;
  const double eps_ineq = eps_abs + eps_rel * bound_norm;
  const double eps_mu = settings_.eps_complementarity;
  const double tau = settings_.fraction_to_boundary;
  const bool adaptive_tau = settings_.adaptive_fraction_to_boundary;
  double mu_start = 1.0;  // μ at the start point
  const double big = settings_.divergence_threshold;

  SolveStatus status = SolveStatus::kMaxIterations;
  double stat = 0, eq = 0, ineq = 0;
  int stall = 0;
  int iter = 0;
  // The stationarity, dynamics and slack equations are linear, and the Newton step
  // solves them exactly: after a step of length α their residuals are (1 − α) times
  // the old ones (up to the regularisation and rounding). They are scaled so after a
  // step, and evaluated from the data at the start, after a regularisation retry, every
  // kResidualRefresh iterations and before any convergence decision.
  constexpr int kResidualRefresh = 4;
  double residual_scale = -1.0;  // < 0: evaluate from the data
  int since_refresh = 0;
  for (;; ++iter) {
    if (residual_scale < 0.0 || since_refresh >= kResidualRefresh) {
      Residuals(&stat, &eq, &ineq);
      since_refresh = 0;
    } else {  // Step() has scaled the residuals and gathered μ, max tλ, max λ, max |v|
      stat *= residual_scale;
      eq *= residual_scale;
      ineq *= residual_scale;
      ++since_refresh;
    }
    if (!std::isfinite(stat + eq + ineq + comp_max_)) {
      status = SolveStatus::kNonFiniteSolution;
      break;
    }
    if (stat <= eps_stat && eq <= eps_eq && ineq <= eps_ineq && comp_max_ <= eps_mu) {
      if (since_refresh > 0) {  // confirm on residuals from the data
        Residuals(&stat, &eq, &ineq);
        since_refresh = 0;
      }
      if (stat <= eps_stat && eq <= eps_eq && ineq <= eps_ineq && comp_max_ <= eps_mu) {
        status = SolveStatus::kSolved;
        break;
      }
    }
    if (iter == 0) mu_start = std::max(mu_, 1e-300);
    if (iter >= settings_.common.max_iterations) break;
    if (lam_max_ > big * std::max(1.0, grad_norm)) {
      status = SolveStatus::kPrimalInfeasible;
      break;
    }
    if (v_max_ > big * std::max({1.0, bound_norm, b_norm})) {
      status = SolveStatus::kDualInfeasible;
      break;
    }
    residual_scale = 0.0;  // set from the step below
    if (!Factorise()) {
      residual_scale = -1.0;  // the step will not solve the equations exactly
      // Retry once with a much larger regularisation before giving up.
      const double saved = settings_.regularization;
      settings_.regularization = std::max(1e-6, 1e4 * saved);
      const bool ok = Factorise();
      settings_.regularization = saved;
      if (!ok) {
        // Numerical breakdown (typically μ tiny and λ/t extreme at an accuracy floor):
        // the current point is kept if it is within 10x the tolerances (below).
        status = SolveStatus::kNonFiniteSolution;
        break;
      }
    }
    // Predictor (affine scaling) step; without any side it is the step.
    const StepSums predictor = SolveNewton(/*need_dpi=*/num_sides_ == 0, /*sigma_mu=*/-1.0);
    double alpha = predictor.alpha;
    if (num_sides_ > 0) {
      // μ after the predictor's longest step: Σ (t + αΔt)(λ + αΔλ) / sides.
      const double mu_aff = mu_ + alpha * (predictor.s1 + alpha * predictor.s2) / num_sides_;
      const double ratio = std::clamp(mu_aff / std::max(mu_, 1e-300), 0.0, 1.0);
      // Centring target σμ, floored at a tenth of the μ tolerance so that λ/t does not
      // grow far past what the termination test needs.
      const double sigma_mu = std::max(ratio * ratio * ratio * mu_, 0.1 * eps_mu);
      // Corrector: rc = tλ + Δt_aff Δλ_aff − σμ (the factorisation is reused).
      const double tau_k = adaptive_tau ? std::max(tau, 1.0 - mu_ / mu_start) : tau;
      alpha = std::min(1.0, tau_k * SolveNewton(/*need_dpi=*/true, sigma_mu).alpha);
    }
    if (residual_scale >= 0.0) residual_scale = 1.0 - alpha;
    Step(alpha, residual_scale >= 0.0 ? residual_scale : 1.0);
    if (alpha < settings_.min_step) {
      if (++stall >= settings_.max_stall_iterations) {
        Residuals(&stat, &eq, &ineq);
        ++iter;
        status = (eq > eps_eq || ineq > eps_ineq) ? SolveStatus::kPrimalInfeasible
                                                  : SolveStatus::kMaxIterations;
        break;
      }
    } else {
      stall = 0;
    }
  }
  if (since_refresh > 0) Residuals(&stat, &eq, &ineq);  // report values from the data
  info_.iterations = iter;
  info_.primal_residual = std::max(eq, ineq);
  info_.dual_residual = stat;
  if ((status == SolveStatus::kMaxIterations || status == SolveStatus::kNonFiniteSolution) &&
      std::isfinite(stat + eq + ineq + comp_max_) && stat <= 10 * eps_stat && eq <= 10 * eps_eq &&
      ineq <= 10 * eps_ineq && comp_max_ <= 10 * eps_mu) {
    status = SolveStatus::kSolvedInaccurate;
  }
  if (status == SolveStatus::kNonFiniteSolution) {
    zero();
    have_previous_ = false;
    return finish(status);
  }
  WriteSolution(qp);
  have_previous_ = IsSolved(status);
  return finish(status);
}

}  // namespace quadmpc::qp
