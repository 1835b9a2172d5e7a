// The Riccati IPM's data loading: the OcpQp's stages copied into the solver's padded
// column-major storage, with their bounds classified and scanned for NaN, crossed or
// missing sides, and the dynamics' sparsity recorded (RiccatiIpmSolver::Load).
#include "service/qp/riccati_ipm.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "service/qp/simd.h"
#include "service/qp/sparsity_pattern.h"

namespace quadmpc::qp {
namespace {
using namespace simd;  // NOLINT

// Appends the nonzeros of x[0], x[stride], ..., x[(n − 1)·stride] to (idx, val) at
// position count, with indices first + j; returns the new count. Branch-free: every
// entry is written, and the count advances only past a nonzero.
int AppendNonzeros(const double* __restrict x, int n, int stride, int first, int* __restrict idx,
                   double* __restrict val, int count) {
  for (int j = 0; j < n; ++j) {
    const double a = x[j * stride];
    idx[count] = first + j;
    val[count] = a;
    count += a != 0.0;
  }
  return count;
}

// What LoadBounds gathers over the rows it loads.
struct BoundScan {
  int nan = 0;        // an input bound is NaN
  int crossed = 0;    // an input lower bound > its upper bound
  int sides = 0;      // present sides
  double norm = 0.0;  // max |bound| over present sides (0 on absent ones)
};

// Loads n rows with input bounds lo_in, up_in into (lo, up, ml, mu): a side is present
// unless `off` or beyond ±kInfinity; an absent side gets mask 0 and bound 0 (keeps the
// arithmetic finite); a row with both sides closer than 2·margin (an equality) is widened
// to its midpoint ± margin. The checks look at the input values (a NaN bound would
// otherwise just become an absent side).
inline void LoadBounds(const double* __restrict lo_in, const double* __restrict up_in, int n,
                       bool off, double margin, double* __restrict lo, double* __restrict up,
                       double* __restrict ml, double* __restrict mu, BoundScan* scan) {
  int nan = 0, crossed = 0, sides = 0;
  double norm = scan->norm;
  int i = 0;
  {  // four rows at a time: the same operations as the scalar loop below, as vector selects
    const Vec4 zero = {0.0, 0.0, 0.0, 0.0}, one = {1.0, 1.0, 1.0, 1.0};
    const Vec4 half = {0.5, 0.5, 0.5, 0.5}, m = {margin, margin, margin, margin};
    const Vec4 two_m = m + m;
    const Vec4 lower_inf = {-kInfinity, -kInfinity, -kInfinity, -kInfinity};
    const Vec4 upper_inf = {kInfinity, kInfinity, kInfinity, kInfinity};
    const Bits4 no_sign = ~Bits4{} >> 1;
    const Mask4 on = off ? Mask4{0, 0, 0, 0} : Mask4{-1, -1, -1, -1};
    Mask4 nan4 = {0, 0, 0, 0}, crossed4 = nan4, sides4 = nan4;
    Vec4 norm4 = {norm, norm, norm, norm};
    for (; i + 4 <= n; i += 4) {
      const Vec4 a = Load4(lo_in + i), b = Load4(up_in + i);
      nan4 |= (a != a) | (b != b);
      crossed4 |= a > b;
      const Mask4 has_l = (a > lower_inf) & on, has_u = (b < upper_inf) & on;
      Vec4 l = has_l ? a : zero, u = has_u ? b : zero;
      const Mask4 widen = has_l & has_u & (u - l < two_m);
      const Vec4 mid = half * (l + u);
      l = widen ? mid - m : l;
      u = widen ? mid + m : u;
      Store4(lo + i, l);
      Store4(up + i, u);
      Store4(ml + i, has_l ? one : zero);
      Store4(mu + i, has_u ? one : zero);
      sides4 -= has_l;  // masks are -1 where true
      sides4 -= has_u;
      const Vec4 abs_l = reinterpret_cast<Vec4>(reinterpret_cast<Bits4>(l) & no_sign);
      const Vec4 abs_u = reinterpret_cast<Vec4>(reinterpret_cast<Bits4>(u) & no_sign);
      norm4 = norm4 < abs_l ? abs_l : norm4;  // std::max(norm, |l|)
      norm4 = norm4 < abs_u ? abs_u : norm4;
    }
    for (int lane = 0; lane < 4; ++lane) {
      nan |= nan4[lane] != 0;
      crossed |= crossed4[lane] != 0;
      sides += static_cast<int>(sides4[lane]);
      norm = std::max(norm, norm4[lane]);
    }
  }
  for (; i < n; ++i) {
    const double a = lo_in[i], b = up_in[i];
    nan |= (a != a) | (b != b);
    crossed |= a > b;
    const bool has_l = !off && a > -kInfinity;
    const bool has_u = !off && b < kInfinity;
    double l = has_l ? a : 0.0, u = has_u ? b : 0.0;
    if (has_l && has_u && u - l < 2.0 * margin) {
      const double mid = 0.5 * (l + u);
      l = mid - margin;
      u = mid + margin;
    }
    lo[i] = l;
    up[i] = u;
    ml[i] = has_l ? 1.0 : 0.0;
    mu[i] = has_u ? 1.0 : 0.0;
    sides += static_cast<int>(has_l) + static_cast<int>(has_u);
    norm = std::max(norm, std::max(std::abs(l), std::abs(u)));
  }
  scan->nan |= nan;
  scan->crossed |= crossed;
  scan->sides += sides;
  scan->norm = norm;
}

}  // namespace

template <int NX, int NU>
int RiccatiIpmSolver::LoadStageData(const OcpStage& q, Stage& s) {
  constexpr bool kFixed = NX != Eigen::Dynamic && NU != Eigen::Dynamic;
  const int nx = kFixed ? NX : s.nx, nu = kFixed ? NU : s.nu;
  const int nv = nx + nu, ld = kFixed ? RoundUp4(NX + NU) : s.ldv, ng = s.ng;
  // The fixed-size kernels serve stages with nx_{k+1} = nx only (or none).
  const int nx1 = s.nx1 == 0 ? 0 : (kFixed ? NX : s.nx1);
  const double* __restrict R = q.R.data(), * __restrict S = q.S.data(), * __restrict Q = q.Q.data();
  const double* __restrict B = q.B.data(), * __restrict A = q.A.data(), * __restrict b = q.b.data();
  const double* __restrict r = q.r.data(), * __restrict qv = q.q.data();
  const double* __restrict C = q.C.data(), * __restrict D = q.D.data();
  // Finiteness of every entry read (S once): Σ x·0 over them all.
  Bits4 times_zero = {0, 0, 0, 0};
  for (const auto& [p, size] : {std::pair{R, nu * nu},
                                {S, nu * nx},
                                {Q, nx * nx},
                                {r, nu},
                                {qv, nx},
                                {B, nx1 * nu},
                                {A, nx1 * nx},
                                {b, nx1},
                                {C, ng * nx},
                                {D, ng * nu}})
    OrTimesZero(p, size, times_zero);
  // H = [R S; S' Q] column by column (rows nv..ld stay zero): column j < nu is
  // [R(:, j); S(j, :)'], column nu + c is [S(:, c); Q(:, c)].
  double* __restrict H = s.H.data();
  for (int j = 0; j < nu; ++j) {
    double* __restrict h = H + j * ld;
    for (int i = 0; i < nu; ++i) h[i] = R[i + j * nu];
    for (int c = 0; c < nx; ++c) h[nu + c] = S[j + c * nu];
  }
  for (int c = 0; c < nx; ++c) {
    double* __restrict h = H + (nu + c) * ld;
    for (int i = 0; i < nu; ++i) h[i] = S[i + c * nu];
    for (int i = 0; i < nx; ++i) h[nu + i] = Q[i + c * nx];
  }
  // A diagonal H (the usual MPC weights: diagonal Q and R, S = 0) is also kept as its
  // diagonal, which the iteration then uses instead of H.
  double* __restrict hdiag = s.hdiag.data();
  int off_diagonal = 0;
  for (int j = 0; j < nv; ++j) {
    const double* __restrict h = H + j * ld;
    for (int i = 0; i < nv; ++i) off_diagonal |= (i != j) & (h[i] != 0.0);
    hdiag[j] = h[j];
  }
  s.h_diagonal = off_diagonal == 0;
  double* __restrict g = s.g.data();
  for (int i = 0; i < nu; ++i) g[i] = r[i];
  for (int i = 0; i < nx; ++i) g[nu + i] = qv[i];
  if (nx1 > 0) {
    // AB = [B A] (nx1×nv, column-major: B's columns, then A's), and its transpose.
    double* __restrict AB = s.AB.data();
    for (int i = 0; i < nx1 * nu; ++i) AB[i] = B[i];
    for (int i = 0; i < nx1 * nx; ++i) AB[nx1 * nu + i] = A[i];
    double* __restrict bs = s.b.data();
    for (int i = 0; i < nx1; ++i) bs[i] = b[i];
    double* __restrict ABt = s.ABt.data();
    for (int c = 0; c < nx1; ++c)
      for (int i = 0; i < nv; ++i) ABt[i + c * ld] = AB[c + i * nx1];
  }
  // General rows [D C] by row, columns ascending. An all-zero C (the MPC's rows act on
  // inputs only) is found by one contiguous pass and then not scanned by row.
  int c_nonzero = 0;
  for (int i = 0; i < ng * nx; ++i) c_nonzero |= (C[i] != 0.0);
  for (int row = 0; row < ng; ++row) {
    int* __restrict gc = &s.g_col[static_cast<size_t>(row) * nv];
    double* __restrict gv = &s.g_val[static_cast<size_t>(row) * nv];
    int cnt = AppendNonzeros(D + row, nu, ng, 0, gc, gv, 0);
    if (c_nonzero) cnt = AppendNonzeros(C + row, nx, ng, nu, gc, gv, cnt);
    s.g_cnt[row] = cnt;
  }
  s.rows_dense = kFixed && !c_nonzero && ng % 4 == 0;
  if (s.rows_dense) {
    double* __restrict Dd = s.D.data(), * __restrict Dt = s.Dt.data();
    constexpr int kLdu = kFixed ? RoundUp4(NU) : 1;
    for (int i = 0; i < ng * nu; ++i) Dd[i] = D[i];
    for (int row = 0; row < ng; ++row)
      for (int j = 0; j < nu; ++j) Dt[j + row * kLdu] = D[row + j * ng];
  }
  return NonFinite(times_zero);
}

RiccatiIpmSolver::LoadResult RiccatiIpmSolver::Load(const OcpQp& qp) {
  fixed_x0_ = qp.fix_initial_state;
  int bad = 0;  // non-finite matrix or vector entry
  BoundScan bounds;
  double grad_norm = 0.0, b_norm = 0.0, h_sum = 0.0;
  int h_cnt = 0;
  const int n = static_cast<int>(stages_.size());
  for (int k = 0; k < n; ++k) {
    const OcpStage& q = qp.stages[k];
    Stage& s = stages_[k];
    const int nu = s.nu, nx = s.nx, nv = s.nv, ng = s.ng;
    // The sizes the fixed-size kernels serve (see ChooseKernels).
    const bool fixed = nx == 12 && (s.nx1 == 12 || s.nx1 == 0);
    switch (fixed ? nu : -1) {
      case 0:
        bad |= LoadStageData<12, 0>(q, s);
        break;
      case 3:
        bad |= LoadStageData<12, 3>(q, s);
        break;
      case 6:
        bad |= LoadStageData<12, 6>(q, s);
        break;
      case 9:
        bad |= LoadStageData<12, 9>(q, s);
        break;
      case 12:
        bad |= LoadStageData<12, 12>(q, s);
        break;
      default:
        bad |= LoadStageData<Eigen::Dynamic, Eigen::Dynamic>(q, s);
        break;
    }
    if (nv > 0) grad_norm = std::max(grad_norm, s.g.lpNorm<Eigen::Infinity>());
    if (s.nx1 > 0) {
      b_norm = std::max(b_norm, s.b.lpNorm<Eigen::Infinity>());
      CompressDynamics(s);
    }
    // Rows [u bounds; x bounds; general rows]; a fixed x_0's bounds are ignored.
    const double m = equality_margin_;
    double* __restrict lo = s.lo.data(), * __restrict up = s.up.data();
    double* __restrict ml = s.ml.data(), * __restrict mu = s.mu.data();
    LoadBounds(q.lbu.data(), q.ubu.data(), nu, false, m, lo, up, ml, mu, &bounds);
    const int sides_before_x = bounds.sides;
    LoadBounds(q.lbx.data(), q.ubx.data(), nx, k == 0 && fixed_x0_, m, lo + nu, up + nu, ml + nu,
               mu + nu, &bounds);
    const bool state_bounds = bounds.sides != sides_before_x;
    LoadBounds(q.lg.data(), q.ug.data(), ng, false, m, lo + nv, up + nv, ml + nv, mu + nv, &bounds);
    // The Hessian diagonal of what each present side acts on (a row's variables weighted
    // by |entry|), for the mean hessian_scale_.
    const double* __restrict hdiag = s.hdiag.data();
    for (int i = 0; i < nv; ++i) {
      const int sides = (ml[i] != 0.0) + (mu[i] != 0.0);
      h_sum += sides * hdiag[i];
      h_cnt += sides;
    }
    for (int r = 0; r < ng; ++r) {
      const int sides = (ml[nv + r] != 0.0) + (mu[nv + r] != 0.0);
      const int* col = &s.g_col[static_cast<size_t>(r) * nv];
      const double* val = &s.g_val[static_cast<size_t>(r) * nv];
      double w = 0.0, a = 0.0;
      for (int e = 0; e < s.g_cnt[r]; ++e) {
        w += std::abs(val[e]) * hdiag[col[e]];
        a += std::abs(val[e]);
      }
      if (sides == 0 || a == 0.0) continue;
      h_sum += sides * (w / a);
      h_cnt += sides;
    }
    s.r1 = state_bounds ? nv : nu;
    s.r2 = nv;
    if (state_bounds) {
      s.state_rows_neutral = false;  // the iteration will write them
    } else if (!s.state_rows_neutral) {
      // The iteration skips these rows: give them the values of absent sides once (only
      // Initialise() and WriteSolution() touch them otherwise, and both keep those values).
      s.state_rows_neutral = true;
      for (Eigen::VectorXd* w : {&s.sigma, &s.itl, &s.itu, &s.wr, &s.rl, &s.ru, &s.rcl, &s.rcu,
                                 &s.dtl, &s.dtu, &s.dll, &s.dlu, &s.ll, &s.lu})
        w->segment(nu, nx).setZero();
      s.tl.segment(nu, nx).setOnes();
      s.tu.segment(nu, nx).setOnes();
    }
  }
  if (fixed_x0_) bad |= !AllFinite(qp.x0);
  num_sides_ = bounds.sides;
  grad_norm_ = grad_norm;
  b_norm_ = b_norm;
  bound_norm_ = bounds.norm;
  hessian_scale_ = h_cnt > 0 ? h_sum / h_cnt : 0.0;
  if (bad || bounds.nan) return LoadResult::kNonFinite;
  if (bounds.crossed) return LoadResult::kCrossedBounds;
  return LoadResult::kLoaded;
}

void RiccatiIpmSolver::CompressDynamics(Stage& s) {
  const int nx1 = s.nx1, size = nx1 * s.nv;
  const double* __restrict AB = s.AB.data();
  // The previous pattern still holding, only the values are gathered (the compressing
  // loop below carries its count from entry to entry, ~4 cycles an entry); ab_start,
  // ab_row and ab_sparse stand.
  if (GatherIfSamePattern(AB, size, s.ab_pos.data(), s.ab_nnz, s.ab_val.data())) return;
  int nnz = 0;
  for (int j = 0; j < s.nv; ++j) {
    s.ab_start[j] = nnz;
    nnz = AppendNonzeros(AB + static_cast<Eigen::Index>(j) * nx1, nx1, 1, 0, s.ab_row.data(),
                         s.ab_val.data(), nnz);
  }
  s.ab_start[s.nv] = nnz;
  for (int j = 0; j < s.nv; ++j)
    for (int a = s.ab_start[j]; a < s.ab_start[j + 1]; ++a) s.ab_pos[a] = s.ab_row[a] + j * nx1;
  s.ab_nnz = nnz;
  s.ab_sparse = 2 * nnz <= size;
}

}  // namespace quadmpc::qp
