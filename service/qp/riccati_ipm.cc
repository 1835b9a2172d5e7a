#include "service/qp/riccati_ipm.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <type_traits>

namespace quadmpc::qp {
namespace {

using Eigen::Lower;

// Raw-loop kernels on column-major storage with a compile-time size where known
// (N = Eigen::Dynamic: the runtime n), so the compiler can unroll and vectorise them.
template <int N>
bool CholeskyInPlace(double* a, int n_runtime, int ld) {
  const int n = (N == Eigen::Dynamic) ? n_runtime : N;
  for (int j = 0; j < n; ++j) {
    double* cj = a + j * ld;
    const double d = cj[j];
    if (!(d > 0.0) || !std::isfinite(d)) return false;
    const double s = std::sqrt(d);
    const double inv = 1.0 / s;
    cj[j] = s;
    for (int i = j + 1; i < n; ++i) cj[i] *= inv;
    for (int c = j + 1; c < n; ++c) {
      double* cc = a + c * ld;
      const double f = cj[c];
      for (int i = c; i < n; ++i) cc[i] -= f * cj[i];
    }
  }
  // Zero the strict upper triangle so that the factor can be used as a full matrix.
  for (int c = 1; c < n; ++c) {
    double* cc = a + c * ld;
    for (int i = 0; i < c; ++i) cc[i] = 0.0;
  }
  return true;
}

// x ← L⁻¹ x (L lower, n×n, leading dimension ld).
template <int N>
void LowerSolve(const double* L, int n_runtime, int ld, double* x) {
  const int n = (N == Eigen::Dynamic) ? n_runtime : N;
  for (int j = 0; j < n; ++j) {
    const double* cj = L + j * ld;
    const double xj = x[j] / cj[j];
    x[j] = xj;
    for (int i = j + 1; i < n; ++i) x[i] -= cj[i] * xj;
  }
}

// x ← L⁻ᵀ x.
template <int N>
void LowerTransposeSolve(const double* L, int n_runtime, int ld, double* x) {
  const int n = (N == Eigen::Dynamic) ? n_runtime : N;
  for (int j = n - 1; j >= 0; --j) {
    const double* cj = L + j * ld;
    double acc = x[j];
    for (int i = j + 1; i < n; ++i) acc -= cj[i] * x[i];
    x[j] = acc / cj[j];
  }
}
}  // namespace

std::vector<std::string> RiccatiIpmSettings::Validate() const {
  std::vector<std::string> errors;
  auto add = [&](const char* field, const char* range, double value) {
    std::ostringstream msg;
    msg << field << " must be " << range << ", got " << value;
    errors.push_back(msg.str());
  };
  if (!(common.eps_abs > 0)) add("eps_abs", "> 0", common.eps_abs);
  if (!(common.eps_rel >= 0)) add("eps_rel", ">= 0", common.eps_rel);
  if (common.max_iterations < 1) add("max_iterations", ">= 1", common.max_iterations);
  if (!(eps_complementarity > 0)) add("eps_complementarity", "> 0", eps_complementarity);
  if (!(fraction_to_boundary > 0 && fraction_to_boundary < 1))
    add("fraction_to_boundary", "in (0, 1)", fraction_to_boundary);
  if (!(regularization >= 0) || !std::isfinite(regularization))
    add("regularization", ">= 0", regularization);
  if (!(initial_slack > 0) || !std::isfinite(initial_slack))
    add("initial_slack", "> 0", initial_slack);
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
  const bool fixed = s.nx == 12 && s.nx1 == 12 && s.nu % 3 == 0 && s.nu <= 12;
  auto set = [&](auto nu_tag) {
    constexpr int NU = decltype(nu_tag)::value;
    s.factor = &RiccatiIpmSolver::FactorStage<12, NU>;
    s.backward = &RiccatiIpmSolver::BackwardStage<12, NU>;
    s.forward = &RiccatiIpmSolver::ForwardStage<12, NU>;
  };
  if (fixed) {
    switch (s.nu) {
      case 0: set(std::integral_constant<int, 0>{}); return;
      case 3: set(std::integral_constant<int, 3>{}); return;
      case 6: set(std::integral_constant<int, 6>{}); return;
      case 9: set(std::integral_constant<int, 9>{}); return;
      case 12: set(std::integral_constant<int, 12>{}); return;
      default: break;
    }
  }
  s.factor = &RiccatiIpmSolver::FactorStage<Eigen::Dynamic, Eigen::Dynamic>;
  s.backward = &RiccatiIpmSolver::BackwardStage<Eigen::Dynamic, Eigen::Dynamic>;
  s.forward = &RiccatiIpmSolver::ForwardStage<Eigen::Dynamic, Eigen::Dynamic>;
}

void RiccatiIpmSolver::Setup(const OcpQp& qp, const RiccatiIpmSettings& settings) {
  ThrowIfInvalid(settings);
  if (const std::string msg = CheckOcpQp(qp); !msg.empty()) {
    throw std::invalid_argument("RiccatiIpmSolver::Setup: " + msg);
  }
  settings_ = settings;
  const int n = static_cast<int>(qp.stages.size());
  stages_.assign(n, Stage{});
  for (int k = 0; k < n; ++k) {
    const OcpStage& q = qp.stages[k];
    Stage& s = stages_[k];
    s.nx = q.num_states();
    s.nu = q.num_inputs();
    s.ng = q.num_constraints();
    s.nx1 = q.num_next_states();
    s.nv = s.nu + s.nx;
    s.nr = s.nv + s.ng;
    s.Hc.setZero(s.nv, s.nv);
    s.AB.setZero(s.nx1, s.nv);
    s.DC.setZero(s.ng, s.nv);
    s.L.setZero(s.nv, s.nv);
    s.M.setZero(s.nx1, s.nv);
    s.W.setZero(s.ng, s.nv);
    for (Eigen::VectorXd* v : {&s.gc, &s.v, &s.dv, &s.rv, &s.rvt, &s.lvec, &s.tmp_nv}) v->setZero(s.nv);
    for (Eigen::VectorXd* v : {&s.b, &s.pi, &s.dpi, &s.rb, &s.tmp_nx1, &s.tmp_nx1b}) v->setZero(s.nx1);
    ChooseKernels(s);
    for (Eigen::VectorXd* v : {&s.lo, &s.up, &s.ml, &s.mu, &s.gval, &s.tl, &s.tu, &s.ll, &s.lu,
                               &s.rl, &s.ru, &s.dtl, &s.dtu, &s.dll, &s.dlu, &s.rcl, &s.rcu,
                               &s.sigma, &s.wr, &s.dtl_aff, &s.dtu_aff, &s.dll_aff, &s.dlu_aff})
      v->setZero(s.nr);
  }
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

void RiccatiIpmSolver::Load(const OcpQp& qp) {
  fixed_x0_ = qp.fix_initial_state;
  num_sides_ = 0;
  const int n = static_cast<int>(stages_.size());
  for (int k = 0; k < n; ++k) {
    const OcpStage& q = qp.stages[k];
    Stage& s = stages_[k];
    const int nu = s.nu, nx = s.nx;
    s.Hc.topLeftCorner(nu, nu) = q.R;
    s.Hc.bottomLeftCorner(nx, nu) = q.S.transpose();
    s.Hc.topRightCorner(nu, nx) = q.S;
    s.Hc.bottomRightCorner(nx, nx) = q.Q;
    s.gc.head(nu) = q.r;
    s.gc.tail(nx) = q.q;
    if (s.nx1 > 0) {
      s.AB.leftCols(nu) = q.B;
      s.AB.rightCols(nx) = q.A;
      s.b = q.b;
    }
    s.DC.leftCols(nu) = q.D;
    s.DC.rightCols(nx) = q.C;
    s.has_c = s.ng > 0 && nx > 0 && (q.C.array() != 0.0).any();
    s.lo.head(nu) = q.lbu;
    s.up.head(nu) = q.ubu;
    s.lo.segment(nu, nx) = q.lbx;
    s.up.segment(nu, nx) = q.ubx;
    s.lo.tail(s.ng) = q.lg;
    s.up.tail(s.ng) = q.ug;
    for (int i = 0; i < s.nr; ++i) {
      const bool state_row = i >= nu && i < nu + nx;
      const bool off = (k == 0 && fixed_x0_ && state_row);
      s.ml[i] = (!off && s.lo[i] > -kInfinity) ? 1.0 : 0.0;
      s.mu[i] = (!off && s.up[i] < kInfinity) ? 1.0 : 0.0;
      if (s.ml[i] == 0.0) s.lo[i] = 0.0;  // keep arithmetic finite on absent sides
      if (s.mu[i] == 0.0) s.up[i] = 0.0;
      // An equality (lo == up) has no interior: widen it to ±equality_margin_ so the
      // slacks stay positive; the returned point then satisfies it to that margin.
      if (s.ml[i] != 0.0 && s.mu[i] != 0.0 && s.up[i] - s.lo[i] < 2.0 * equality_margin_) {
        const double mid = 0.5 * (s.lo[i] + s.up[i]);
        s.lo[i] = mid - equality_margin_;
        s.up[i] = mid + equality_margin_;
      }
      num_sides_ += static_cast<int>(s.ml[i] + s.mu[i]);
    }
  }
}

void RiccatiIpmSolver::Initialise(const OcpQp& qp) {
  const int n = static_cast<int>(stages_.size());
  const bool warm = settings_.common.warm_start && have_previous_;
  for (int k = 0; k < n; ++k) {
    Stage& s = stages_[k];
    if (warm) {
      s.v.head(s.nu) = solution_.u[k];
      s.v.tail(s.nx) = solution_.x[k];
    } else {
      s.v.setZero();
    }
    s.pi.setZero();
  }
  if (fixed_x0_) stages_[0].v.tail(stages_[0].nx) = qp.x0;
  if (!warm) {
    // Simulate the dynamics with u = 0 so the start is dynamically feasible.
    for (int k = 0; k + 1 < n; ++k) {
      Stage& s = stages_[k];
      stages_[k + 1].v.tail(stages_[k + 1].nx).noalias() = s.AB * s.v;
      stages_[k + 1].v.tail(stages_[k + 1].nx) += s.b;
    }
  }
  const double s0 = settings_.initial_slack;
  for (Stage& s : stages_) {
    s.gval.head(s.nv) = s.v;
    s.gval.tail(s.ng).noalias() = s.DC * s.v;
    for (int i = 0; i < s.nr; ++i) {
      s.tl[i] = s.ml[i] ? std::max(s.gval[i] - s.lo[i], s0) : 1.0;
      s.tu[i] = s.mu[i] ? std::max(s.up[i] - s.gval[i], s0) : 1.0;
      s.ll[i] = s.ml[i] ? s0 : 0.0;
      s.lu[i] = s.mu[i] ? s0 : 0.0;
    }
  }
}

void RiccatiIpmSolver::Residuals(double* stat, double* eq, double* ineq) {
  const int n = static_cast<int>(stages_.size());
  double rs = 0, re = 0, ri = 0, comp = 0;
  comp_max_ = 0.0;
  for (int k = 0; k < n; ++k) {
    Stage& s = stages_[k];
    s.gval.head(s.nv) = s.v;
    s.gval.tail(s.ng).noalias() = s.DC.lazyProduct(s.v);
    // y = λ_u − λ_l per row; G'y.
    s.wr = s.lu - s.ll;
    s.rv.noalias() = s.Hc.lazyProduct(s.v);
    s.rv += s.gc + s.wr.head(s.nv);
    s.rv.noalias() += s.DC.transpose().lazyProduct(s.wr.tail(s.ng));
    if (s.nx1 > 0) {
      s.rv.noalias() += s.AB.transpose().lazyProduct(s.pi);
      s.rb.noalias() = s.AB.lazyProduct(s.v);
      s.rb += s.b - stages_[k + 1].v.tail(s.nx1);
      re = std::max(re, s.rb.lpNorm<Eigen::Infinity>());
    }
    if (k > 0) s.rv.tail(s.nx) -= stages_[k - 1].pi;
    if (k == 0 && fixed_x0_) {
      if (s.nu) rs = std::max(rs, s.rv.head(s.nu).lpNorm<Eigen::Infinity>());
    } else if (s.nv) {
      rs = std::max(rs, s.rv.lpNorm<Eigen::Infinity>());
    }
    s.rl = s.ml.cwiseProduct(s.gval - s.lo - s.tl);
    s.ru = s.mu.cwiseProduct(s.up - s.gval - s.tu);
    if (s.nr) ri = std::max({ri, s.rl.lpNorm<Eigen::Infinity>(), s.ru.lpNorm<Eigen::Infinity>()});
    comp += s.ml.dot(s.tl.cwiseProduct(s.ll)) + s.mu.dot(s.tu.cwiseProduct(s.lu));
    if (s.nr) {
      comp_max_ = std::max({comp_max_, s.ml.cwiseProduct(s.tl.cwiseProduct(s.ll)).maxCoeff(),
                            s.mu.cwiseProduct(s.tu.cwiseProduct(s.lu)).maxCoeff()});
    }
  }
  mu_ = num_sides_ ? comp / num_sides_ : 0.0;
  *stat = rs;
  *eq = re;
  *ineq = ri;
}

template <int NX, int NU>
bool RiccatiIpmSolver::FactorStage(Stage& s, const Stage* next, double reg, bool u_only) {
  constexpr int NV = (NX == Eigen::Dynamic || NU == Eigen::Dynamic) ? Eigen::Dynamic : NX + NU;
  using MatVV = Eigen::Matrix<double, NV, NV>;
  using MatXV = Eigen::Matrix<double, NX, NV>;
  using MatXX = Eigen::Matrix<double, NX, NX>;
  const int nv = s.nv, nu = s.nu;
  s.sigma = s.ml.cwiseProduct(s.ll.cwiseQuotient(s.tl)) + s.mu.cwiseProduct(s.lu.cwiseQuotient(s.tu));
  Eigen::Map<MatVV> L(s.L.data(), nv, nv);
  L = Eigen::Map<const MatVV>(s.Hc.data(), nv, nv);
  L.diagonal().array() += reg;
  L.diagonal() += s.sigma.head(nv);
  if (s.ng > 0) {
    s.W = s.sigma.tail(s.ng).cwiseSqrt().asDiagonal() * s.DC;
    if (s.has_c) {
      L.noalias() += s.W.transpose().lazyProduct(s.W);
    } else if (nu > 0) {
      Eigen::Map<const Eigen::Matrix<double, Eigen::Dynamic, NU>> Wu(s.W.data(), s.ng, nu);
      L.template topLeftCorner<NU, NU>(nu, nu).noalias() += Wu.transpose().lazyProduct(Wu);
    }
  }
  if (next != nullptr && s.nx1 > 0) {
    const int nx1 = s.nx1;
    Eigen::Map<const MatXX, 0, Eigen::OuterStride<>> Lxx(
        next->L.data() + next->nu * (next->nv + 1), nx1, nx1, Eigen::OuterStride<>(next->nv));
    Eigen::Map<const MatXV> AB(s.AB.data(), nx1, nv);
    Eigen::Map<MatXV> M(s.M.data(), nx1, nv);
    M.noalias() = Lxx.transpose().lazyProduct(AB);  // Lxx has a zeroed upper triangle
    L.template triangularView<Eigen::Lower>() += M.transpose().lazyProduct(M);  // lower half only
  }
  if (u_only) return CholeskyInPlace<NU>(s.L.data(), nu, nv);
  return CholeskyInPlace<NV>(s.L.data(), nv, nv);
}

bool RiccatiIpmSolver::Factorise() {
  const int n = static_cast<int>(stages_.size());
  const double reg = settings_.regularization;
  for (int k = n - 1; k >= 0; --k) {
    Stage& s = stages_[k];
    const Stage* next = (k + 1 < n) ? &stages_[k + 1] : nullptr;
    const bool u_only = (k == 0 && fixed_x0_);
    if (!(this->*(s.factor))(s, next, reg, u_only)) return false;
  }
  return true;
}

template <int NX, int NU>
void RiccatiIpmSolver::BackwardStage(Stage& s, const Stage* next, bool u_only) {
  constexpr int NV = (NX == Eigen::Dynamic || NU == Eigen::Dynamic) ? Eigen::Dynamic : NX + NU;
  using MatXV = Eigen::Matrix<double, NX, NV>;
  using MatXX = Eigen::Matrix<double, NX, NX>;
  using VecX = Eigen::Matrix<double, NX, 1>;
  using VecV = Eigen::Matrix<double, NV, 1>;
  const int nv = s.nv, nu = s.nu;
  // r̃_v = r_v + G'[(rcl + λl rl)/tl − (rcu + λu ru)/tu].
  s.wr = s.ml.cwiseProduct((s.rcl + s.ll.cwiseProduct(s.rl)).cwiseQuotient(s.tl)) -
         s.mu.cwiseProduct((s.rcu + s.lu.cwiseProduct(s.ru)).cwiseQuotient(s.tu));
  Eigen::Map<VecV> lvec(s.lvec.data(), nv);
  lvec = Eigen::Map<const VecV>(s.rv.data(), nv) + Eigen::Map<const VecV>(s.wr.data(), nv);
  if (s.ng > 0) s.lvec.noalias() += s.DC.transpose().lazyProduct(s.wr.tail(s.ng));
  if (next != nullptr && s.nx1 > 0) {
    const int nx1 = s.nx1;
    Eigen::Map<const MatXX, 0, Eigen::OuterStride<>> Lxx(
        next->L.data() + next->nu * (next->nv + 1), nx1, nx1, Eigen::OuterStride<>(next->nv));
    Eigen::Map<const MatXV> AB(s.AB.data(), nx1, nv);
    Eigen::Map<VecX> tmp(s.tmp_nx1.data(), nx1), tmp2(s.tmp_nx1b.data(), nx1);
    tmp.noalias() = Lxx.transpose().lazyProduct(Eigen::Map<const VecX>(s.rb.data(), nx1));
    tmp += Eigen::Map<const VecX>(next->lvec.data() + next->nu, nx1);
    tmp2.noalias() = Lxx.lazyProduct(tmp);
    lvec.noalias() += AB.transpose().lazyProduct(tmp2);
  }
  if (u_only) {
    LowerSolve<NU>(s.L.data(), nu, nv, s.lvec.data());
  } else {
    LowerSolve<NV>(s.L.data(), nv, nv, s.lvec.data());
  }
}

template <int NX, int NU>
void RiccatiIpmSolver::ForwardStage(Stage& s, Stage* next, bool u_only) {
  constexpr int NV = (NX == Eigen::Dynamic || NU == Eigen::Dynamic) ? Eigen::Dynamic : NX + NU;
  using MatXV = Eigen::Matrix<double, NX, NV>;
  using MatXX = Eigen::Matrix<double, NX, NX>;
  using MatXU = Eigen::Matrix<double, NX, NU>;
  using VecX = Eigen::Matrix<double, NX, 1>;
  using VecU = Eigen::Matrix<double, NU, 1>;
  using VecV = Eigen::Matrix<double, NV, 1>;
  const int nv = s.nv, nu = s.nu, nx = s.nx;
  if (nu > 0) {
    Eigen::Map<VecU> du(s.dv.data(), nu);
    du = -Eigen::Map<const VecU>(s.lvec.data(), nu);
    if (!u_only) {
      Eigen::Map<const MatXU, 0, Eigen::OuterStride<>> Lxu(s.L.data() + nu, nx, nu,
                                                           Eigen::OuterStride<>(nv));
      du.noalias() -= Lxu.transpose().lazyProduct(Eigen::Map<const VecX>(s.dv.data() + nu, nx));
    }
    LowerTransposeSolve<NU>(s.L.data(), nu, nv, s.dv.data());
  }
  if (next != nullptr && s.nx1 > 0) {
    const int nx1 = s.nx1;
    Eigen::Map<const MatXV> AB(s.AB.data(), nx1, nv);
    Eigen::Map<VecX> dx1(next->dv.data() + next->nu, nx1);
    dx1.noalias() = AB.lazyProduct(Eigen::Map<const VecV>(s.dv.data(), nv));
    dx1 += Eigen::Map<const VecX>(s.rb.data(), nx1);
    Eigen::Map<const MatXX, 0, Eigen::OuterStride<>> Lxx(
        next->L.data() + next->nu * (next->nv + 1), nx1, nx1, Eigen::OuterStride<>(next->nv));
    Eigen::Map<VecX> tmp(s.tmp_nx1.data(), nx1);
    tmp.noalias() = Lxx.transpose().lazyProduct(dx1);
    tmp += Eigen::Map<const VecX>(next->lvec.data() + next->nu, nx1);
    Eigen::Map<VecX>(s.dpi.data(), nx1).noalias() = Lxx.lazyProduct(tmp);
  }
  // Slack and multiplier steps.
  s.gval.head(nv) = s.dv;
  if (s.ng > 0) s.gval.tail(s.ng).noalias() = s.DC.lazyProduct(s.dv);
  s.dtl = s.ml.cwiseProduct(s.gval + s.rl);
  s.dtu = s.mu.cwiseProduct(s.ru - s.gval);
  s.dll = -s.ml.cwiseProduct((s.rcl + s.ll.cwiseProduct(s.dtl)).cwiseQuotient(s.tl));
  s.dlu = -s.mu.cwiseProduct((s.rcu + s.lu.cwiseProduct(s.dtu)).cwiseQuotient(s.tu));
}

// Solves the Newton system for the current rcl/rcu (complementarity right-hand sides),
// writing dv, dpi, dt, dλ.
void RiccatiIpmSolver::SolveNewton() {
  const int n = static_cast<int>(stages_.size());
  for (int k = n - 1; k >= 0; --k) {
    Stage& s = stages_[k];
    const Stage* next = (k + 1 < n) ? &stages_[k + 1] : nullptr;
    (this->*(s.backward))(s, next, k == 0 && fixed_x0_);
  }
  Stage& first = stages_[0];
  if (fixed_x0_) {
    first.dv.tail(first.nx).setZero();
  } else {
    first.dv.tail(first.nx) = -first.lvec.tail(first.nx);
    LowerTransposeSolve<Eigen::Dynamic>(first.L.data() + first.nu * (first.nv + 1), first.nx,
                                        first.nv, first.dv.data() + first.nu);
  }
  for (int k = 0; k < n; ++k) {
    Stage& s = stages_[k];
    Stage* next = (k + 1 < n) ? &stages_[k + 1] : nullptr;
    (this->*(s.forward))(s, next, k == 0 && fixed_x0_);
  }
}

double RiccatiIpmSolver::MaxStep() const {
  double alpha = 1.0;
  for (const Stage& s : stages_) {
    for (int i = 0; i < s.nr; ++i) {
      if (s.ml[i]) {
        if (s.dtl[i] < 0) alpha = std::min(alpha, -s.tl[i] / s.dtl[i]);
        if (s.dll[i] < 0) alpha = std::min(alpha, -s.ll[i] / s.dll[i]);
      }
      if (s.mu[i]) {
        if (s.dtu[i] < 0) alpha = std::min(alpha, -s.tu[i] / s.dtu[i]);
        if (s.dlu[i] < 0) alpha = std::min(alpha, -s.lu[i] / s.dlu[i]);
      }
    }
  }
  return alpha;
}

void RiccatiIpmSolver::WriteSolution(const OcpQp& qp) {
  const int n = static_cast<int>(stages_.size());
  double obj = 0.0, viol = 0.0;
  for (int k = 0; k < n; ++k) {
    Stage& s = stages_[k];
    solution_.x[k] = s.v.tail(s.nx);
    solution_.u[k] = s.v.head(s.nu);
    s.wr = s.lu - s.ll;
    solution_.y_bu[k] = s.wr.head(s.nu);
    solution_.y_bx[k] = s.wr.segment(s.nu, s.nx);
    solution_.y_g[k] = s.wr.tail(s.ng);
    if (s.nx1 > 0) solution_.pi[k] = s.pi;
    s.tmp_nv.noalias() = s.Hc * s.v;
    obj += 0.5 * s.v.dot(s.tmp_nv) + s.gc.dot(s.v);
    s.gval.head(s.nv) = s.v;
    s.gval.tail(s.ng).noalias() = s.DC * s.v;
    for (int i = 0; i < s.nr; ++i) {
      if (s.ml[i]) viol = std::max(viol, s.lo[i] - s.gval[i]);
      if (s.mu[i]) viol = std::max(viol, s.gval[i] - s.up[i]);
    }
  }
  if (fixed_x0_) {
    // Multiplier of x_0 = x0 from stationarity in x_0: Q x0 + S'u + q + A'π + C'y_g + y = 0.
    Stage& s = stages_[0];
    s.tmp_nv.noalias() = s.Hc * s.v;
    s.tmp_nv += s.gc;
    s.tmp_nv.noalias() += s.DC.transpose() * s.wr.tail(s.ng);
    if (s.nx1 > 0) s.tmp_nv.noalias() += s.AB.transpose() * s.pi;
    solution_.y_bx[0] = -s.tmp_nv.tail(s.nx);
  }
  (void)qp;
  info_.objective = obj;
  info_.primal_residual = std::max(info_.primal_residual, viol);
}

SolveStatus RiccatiIpmSolver::Solve(const OcpQp& qp) {
  const auto t0 = std::chrono::steady_clock::now();
  auto finish = [&](SolveStatus st) {
    info_.status = st;
    info_.solve_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return st;
  };
  info_ = SolveInfo{};
  auto zero = [&]() {
    for (auto* vs : {&solution_.x, &solution_.u, &solution_.pi, &solution_.y_g, &solution_.y_bx,
                     &solution_.y_bu})
      for (Eigen::VectorXd& v : *vs) v.setZero();
  };
  if (!set_up_ || !SizesMatch(qp)) return finish(SolveStatus::kInvalidInput);
  if (HasNonFiniteData(qp)) {
    zero();
    return finish(SolveStatus::kNonFiniteInput);
  }
  for (const OcpStage& q : qp.stages) {
    if ((q.lg.array() > q.ug.array()).any() || (q.lbx.array() > q.ubx.array()).any() ||
        (q.lbu.array() > q.ubu.array()).any()) {
      zero();
      return finish(SolveStatus::kInvalidInput);
    }
  }
  equality_margin_ = 0.1 * settings_.common.eps_abs;
  Load(qp);
  Initialise(qp);

  // Tolerance scales from the data.
  double grad_norm = 0, b_norm = 0, bound_norm = 0;
  for (const Stage& s : stages_) {
    if (s.nv) grad_norm = std::max(grad_norm, s.gc.lpNorm<Eigen::Infinity>());
    if (s.nx1) b_norm = std::max(b_norm, s.b.lpNorm<Eigen::Infinity>());
    for (int i = 0; i < s.nr; ++i) {
      if (s.ml[i]) bound_norm = std::max(bound_norm, std::abs(s.lo[i]));
      if (s.mu[i]) bound_norm = std::max(bound_norm, std::abs(s.up[i]));
    }
  }
  const double eps_abs = settings_.common.eps_abs, eps_rel = settings_.common.eps_rel;
  const double eps_stat = eps_abs + eps_rel * grad_norm;
  const double eps_eq = eps_abs + eps_rel * b_norm;
  const double eps_ineq = eps_abs + eps_rel * bound_norm;
  const double eps_mu = settings_.eps_complementarity;
  const double tau = settings_.fraction_to_boundary;
  const double big = settings_.divergence_threshold;

  SolveStatus status = SolveStatus::kMaxIterations;
  double stat = 0, eq = 0, ineq = 0;
  int stall = 0;
  int iter = 0;
  for (;; ++iter) {
    Residuals(&stat, &eq, &ineq);
    if (!std::isfinite(stat + eq + ineq + comp_max_)) {
      status = SolveStatus::kNonFiniteSolution;
      break;
    }
    if (stat <= eps_stat && eq <= eps_eq && ineq <= eps_ineq && comp_max_ <= eps_mu) {
      status = SolveStatus::kSolved;
      break;
    }
    if (iter >= settings_.common.max_iterations) break;
    double lam_max = 0, v_max = 0;
    for (const Stage& s : stages_) {
      if (s.nr) lam_max = std::max({lam_max, s.ll.lpNorm<Eigen::Infinity>(), s.lu.lpNorm<Eigen::Infinity>()});
      if (s.nv) v_max = std::max(v_max, s.v.lpNorm<Eigen::Infinity>());
    }
    if (lam_max > big * std::max(1.0, grad_norm)) {
      status = SolveStatus::kPrimalInfeasible;
      break;
    }
    if (v_max > big * std::max({1.0, bound_norm, b_norm})) {
      status = SolveStatus::kDualInfeasible;
      break;
    }
    if (!Factorise()) {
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
    // Predictor (affine scaling) step.
    for (Stage& s : stages_) {
      s.rcl = s.ml.cwiseProduct(s.tl.cwiseProduct(s.ll));
      s.rcu = s.mu.cwiseProduct(s.tu.cwiseProduct(s.lu));
    }
    SolveNewton();
    double alpha = MaxStep();
    if (num_sides_ > 0) {
      double mu_aff = 0;
      for (Stage& s : stages_) {
        mu_aff += s.ml.dot((s.tl + alpha * s.dtl).cwiseProduct(s.ll + alpha * s.dll)) +
                  s.mu.dot((s.tu + alpha * s.dtu).cwiseProduct(s.lu + alpha * s.dlu));
      }
      mu_aff /= num_sides_;
      const double ratio = std::clamp(mu_aff / std::max(mu_, 1e-300), 0.0, 1.0);
      // Centring target σμ, floored at a tenth of the μ tolerance so that λ/t does not
      // grow far past what the termination test needs.
      const double sigma_mu = std::max(ratio * ratio * ratio * mu_, 0.1 * eps_mu);
      // Corrector: rc = tλ + Δt_aff Δλ_aff − σμ.
      for (Stage& s : stages_) {
        s.rcl = s.ml.cwiseProduct(s.tl.cwiseProduct(s.ll) + s.dtl.cwiseProduct(s.dll) -
                                  Eigen::VectorXd::Constant(s.nr, sigma_mu));
        s.rcu = s.mu.cwiseProduct(s.tu.cwiseProduct(s.lu) + s.dtu.cwiseProduct(s.dlu) -
                                  Eigen::VectorXd::Constant(s.nr, sigma_mu));
      }
      SolveNewton();
      alpha = std::min(1.0, tau * MaxStep());
    }
    for (Stage& s : stages_) {
      s.v += alpha * s.dv;
      s.pi += alpha * s.dpi;
      s.tl += alpha * s.dtl;
      s.tu += alpha * s.dtu;
      s.ll += alpha * s.dll;
      s.lu += alpha * s.dlu;
    }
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
