#include "service/qp/riccati_ipm.h"

#include "service/qp/settings_check.h"
#include "service/qp/sparsity_pattern.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <type_traits>

namespace quadmpc::qp {
namespace {

constexpr int RoundUp4(int n) { return (n + 3) & ~3; }

// Raw-loop kernels on column-major storage for the run-time sizes (the fixed-size
// kernels below serve the 12-state model). Only the lower triangle of a factor is read or
// written; the strict upper triangle of the storage holds garbage.
// inv_diag receives 1 / L(j, j). With k < n only the first k pivots are taken: columns
// 0..k-1 become the first k columns of the factor and the trailing block (rows and
// columns k..n-1, lower triangle) becomes the Schur complement A22 − A21 A11⁻¹ A12.
bool CholeskyInPlace(double* a, int n, int ld, double* inv_diag, int k) {
  for (int j = 0; j < k; ++j) {
    double* cj = a + j * ld;
    const double d = cj[j];
    if (!(d > 0.0) || !std::isfinite(d)) return false;
    const double s = std::sqrt(d);
    const double inv = 1.0 / s;
    cj[j] = s;
    inv_diag[j] = inv;
    for (int i = j + 1; i < n; ++i) cj[i] *= inv;
    const double* __restrict cjr = cj;
    for (int c = j + 1; c < n; ++c) {
      double* __restrict cc = a + c * ld;
      const double f = cjr[c];
      for (int i = c; i < n; ++i) cc[i] -= f * cjr[i];
    }
  }
  return true;
}

// x ← L⁻¹ x (L lower, n×n, leading dimension ld; inv_diag[j] = 1 / L(j, j), so that no
// division lies on the dependency chain). With k < n, only the first k columns of L are
// applied (the forward substitution of a factor whose first k pivots were taken).
void LowerSolve(const double* __restrict L, const double* __restrict inv_diag, int n, int ld,
                double* __restrict x, int k) {
  for (int j = 0; j < k; ++j) {
    const double* cj = L + j * ld;
    const double xj = x[j] * inv_diag[j];
    x[j] = xj;
    for (int i = j + 1; i < n; ++i) x[i] -= cj[i] * xj;
  }
}

// x ← L⁻ᵀ x.
void LowerTransposeSolve(const double* __restrict L, const double* __restrict inv_diag, int n,
                         int ld, double* __restrict x) {
  for (int j = n - 1; j >= 0; --j) {
    const double* cj = L + j * ld;
    double acc = x[j];
    for (int i = j + 1; i < n; ++i) acc -= cj[i] * x[i];
    x[j] = acc * inv_diag[j];
  }
}

// y[0:m] += A[0:m, 0:n] x: A column-major with leading dimension lda, x with stride incx.
// M, N: compile-time m, n or Eigen::Dynamic; with a fixed M, y is accumulated in
// registers (axpy form: no floating-point reductions, which would not vectorise).
using Vec4 = double __attribute__((vector_size(32)));  // one AVX register
inline Vec4 Load4(const double* p) {
  Vec4 v;
  __builtin_memcpy(&v, p, sizeof(v));
  return v;
}
inline void Store4(double* p, Vec4 v) { __builtin_memcpy(p, &v, sizeof(v)); }

// In-register 4×4 transpose: on entry r_c holds column c of a 4×4 block, on exit row c.
using Vec4i = long long __attribute__((vector_size(32)));
inline void Transpose4(Vec4& r0, Vec4& r1, Vec4& r2, Vec4& r3) {
  const Vec4 t0 = __builtin_shuffle(r0, r1, Vec4i{0, 4, 2, 6});  // r0[0] r1[0] r0[2] r1[2]
  const Vec4 t1 = __builtin_shuffle(r0, r1, Vec4i{1, 5, 3, 7});  // r0[1] r1[1] r0[3] r1[3]
  const Vec4 t2 = __builtin_shuffle(r2, r3, Vec4i{0, 4, 2, 6});
  const Vec4 t3 = __builtin_shuffle(r2, r3, Vec4i{1, 5, 3, 7});
  r0 = __builtin_shuffle(t0, t2, Vec4i{0, 1, 4, 5});
  r1 = __builtin_shuffle(t1, t3, Vec4i{0, 1, 4, 5});
  r2 = __builtin_shuffle(t0, t2, Vec4i{2, 3, 6, 7});
  r3 = __builtin_shuffle(t1, t3, Vec4i{2, 3, 6, 7});
}

// Row-loop bodies are written once for T = double (one row) and T = Vec4 (four rows).
template <typename T>
inline T LoadAs(const double* p) {
  if constexpr (std::is_same_v<T, double>) {
    return *p;
  } else {
    return Load4(p);
  }
}
inline void StoreAs(double* p, double v) { *p = v; }
inline void StoreAs(double* p, Vec4 v) { Store4(p, v); }
inline double Max(double a, double b) { return std::max(a, b); }
inline Vec4 Max(Vec4 a, Vec4 b) { return a > b ? a : b; }
inline double Min(double a, double b) { return std::min(a, b); }
inline Vec4 Min(Vec4 a, Vec4 b) { return a < b ? a : b; }
inline double Abs(double a) { return std::abs(a); }
inline Vec4 Abs(Vec4 a) { return a < 0.0 ? -a : a; }
inline double Sum(double a) { return a; }
inline double Sum(Vec4 a) { return (a[0] + a[1]) + (a[2] + a[3]); }
inline double MaxOf(double a) { return a; }
inline double MaxOf(Vec4 a) { return std::max(std::max(a[0], a[1]), std::max(a[2], a[3])); }
inline double MinOf(double a) { return a; }
inline double MinOf(Vec4 a) { return std::min(std::min(a[0], a[1]), std::min(a[2], a[3])); }
// α ← min(α, −t/Δt) where Δt < 0 (the longest step keeping t + αΔt >= 0).
inline void LimitStep(double t, double dt, double* alpha) {
  if (dt < 0) *alpha = std::min(*alpha, -t / dt);
}

// Calls f(std::integral_constant<int, I>{}) for I = B..E-1, unrolled at compile time.
template <int B, int E, typename F>
inline __attribute__((always_inline)) void Unroll(F&& f) {
  if constexpr (B < E) {
    f(std::integral_constant<int, B>{});
    Unroll<B + 1, E>(f);
  }
}

// Cholesky for a compile-time size N with leading dimension LD (a multiple of 4), on the
// unscaled columns (A = L̃ D L̃'): only one division per pivot lies on the dependency
// chain from one column to the next (a square root and a division per pivot did, which
// made the factorisation latency-bound); the square roots are taken afterwards, all
// independent. Whole 4-row blocks are updated, so a few entries above the diagonal are
// written too (never read). Rows LD > i >= N must be zero; they stay zero.
// K < N: only the first K pivots (see CholeskyInPlace: the trailing block becomes the
// Schur complement, unscaled).
template <int N, int LD, int K = N>
__attribute__((flatten)) bool CholeskyFixed(double* a, double* inv_diag) {
  static_assert(LD % 4 == 0 && LD >= N, "LD must be a multiple of 4, >= N");
  static_assert(K >= 0 && K <= N, "K pivots of N");
  constexpr int kBlocks = LD / 4;
  double dinv[K > 0 ? K : 1];
  bool ok = true;
  // Fully unrolled (every loop bound is a compile-time constant), so the column updates
  // are straight-line code and the pivots' dependency chain is all that remains.
  Unroll<0, K>([&](auto jc) {
    constexpr int j = decltype(jc)::value;
    if (!ok) return;
    double* __restrict cj = a + j * LD;
    const double d = cj[j];
    if (!(d > 0.0) || !std::isfinite(d)) {
      ok = false;
      return;
    }
    const double r = 1.0 / d;
    dinv[j] = r;
    Unroll<j + 1, N>([&](auto cc_) {
      constexpr int c = decltype(cc_)::value;
      double* __restrict cc = a + c * LD;
      const double f = cj[c] * r;
      const Vec4 fv = {f, f, f, f};
      Unroll<c / 4, kBlocks>([&](auto bc) {
        constexpr int b = decltype(bc)::value;
        Store4(cc + 4 * b, Load4(cc + 4 * b) - Load4(cj + 4 * b) * fv);
      });
    });
  });
  if (!ok) return false;
  Unroll<0, K>([&](auto jc) {
    constexpr int j = decltype(jc)::value;
    double* __restrict cj = a + j * LD;
    const double is = std::sqrt(dinv[j]);  // 1/sqrt(d_j)
    const double s = cj[j] * is;
    inv_diag[j] = is;
    const Vec4 iv = {is, is, is, is};
    Unroll<j / 4, kBlocks>([&](auto bc) {
      constexpr int b = decltype(bc)::value;
      Store4(cj + 4 * b, Load4(cj + 4 * b) * iv);
    });
    cj[j] = s;
  });
  return true;
}

// The first NU pivots of the (NU + NX)-square matrix a (leading dimension LD), compile-time
// sizes, NX a multiple of 4: CholeskyFixed<NU> factors the input block and, since it
// updates whole columns, also yields L_xu below it; the trailing block then gets the
// Schur complement P = Z_xx − L_xu L_xu' (4×4 blocks accumulated in registers, so each
// entry is loaded and stored once), written to both triangles.
template <int NU, int NX, int LD>
__attribute__((flatten)) bool InputPivotsFixed(double* a, double* inv_diag) {
  static_assert(NX % 4 == 0, "NX must be a multiple of 4");
  if (!CholeskyFixed<NU, LD>(a, inv_diag)) return false;
  double* __restrict X = a + NU * (LD + 1);  // the trailing block
  const double* __restrict Lxu = a + NU;     // column p of L_xu at Lxu + p·LD
  Unroll<0, NX / 4>([&](auto jc) {
    constexpr int j0 = 4 * decltype(jc)::value;  // panel: columns j0..j0+3, rows j0..NX-1
    constexpr int kRb = (NX - j0) / 4;
    Vec4 acc[kRb][4];
    for (auto& r : acc)
      for (Vec4& v : r) v = Vec4{0.0, 0.0, 0.0, 0.0};
    Unroll<0, NU>([&](auto pc) {
      const double* col = Lxu + decltype(pc)::value * LD;
      Vec4 x[kRb];
      Unroll<0, kRb>([&](auto bc) { x[bc] = Load4(col + j0 + 4 * bc); });
      Unroll<0, 4>([&](auto cc) {
        const double f = col[j0 + cc];
        const Vec4 fv = {f, f, f, f};
        Unroll<0, kRb>([&](auto bc) { acc[bc][cc] += x[bc] * fv; });
      });
    });
    Unroll<0, 4>([&](auto cc) {
      double* xc = X + (j0 + cc) * LD + j0;
      Unroll<0, kRb>([&](auto bc) {
        acc[bc][cc] = Load4(xc + 4 * bc) - acc[bc][cc];
        Store4(xc + 4 * bc, acc[bc][cc]);
      });
    });
    // The upper triangle too (P is used by whole columns): the blocks below the diagonal
    // block transposed, and the diagonal block's own lower triangle.
    Unroll<1, kRb>([&](auto bc) {
      Transpose4(acc[bc][0], acc[bc][1], acc[bc][2], acc[bc][3]);
      Unroll<0, 4>([&](auto mc) { Store4(X + (j0 + 4 * bc + mc) * LD + j0, acc[bc][mc]); });
    });
    Unroll<1, 4>([&](auto cc) {
      Unroll<0, cc>(
          [&](auto ic) { X[(j0 + ic) + (j0 + cc) * LD] = X[(j0 + cc) + (j0 + ic) * LD]; });
    });
  });
  return true;
}

// x ← L⁻¹ x for a compile-time size N with leading dimension LD, fully unrolled: each
// column's update runs on whole 4-row blocks once past the diagonal's block (rows of x
// at or beyond N are never written, so a leading sub-block of a larger factor works).
// K < N: only the first K columns of L are applied (see LowerSolve).
template <int N, int LD, int K = N>
__attribute__((flatten)) inline void LowerSolveFixed(const double* __restrict L,
                                                     const double* __restrict inv_diag,
                                                     double* __restrict x) {
  Unroll<0, K>([&](auto jc) {
    constexpr int j = decltype(jc)::value;
    const double* cj = L + j * LD;
    const double xj = x[j] * inv_diag[j];
    x[j] = xj;
    constexpr int kHeadEnd = std::min(N, (j + 4) / 4 * 4);  // scalar up to a block edge
    constexpr int kFull = (N - kHeadEnd) / 4;               // then whole blocks
    constexpr int kTail = kHeadEnd + 4 * kFull;             // then the rest, scalar
    Unroll<j + 1, kHeadEnd>([&](auto ic) {
      constexpr int i = decltype(ic)::value;
      x[i] -= cj[i] * xj;
    });
    const Vec4 xv = {xj, xj, xj, xj};
    Unroll<0, kFull>([&](auto bc) {
      constexpr int i = kHeadEnd + 4 * decltype(bc)::value;
      Store4(x + i, Load4(x + i) - Load4(cj + i) * xv);
    });
    Unroll<kTail, N>([&](auto ic) {
      constexpr int i = decltype(ic)::value;
      x[i] -= cj[i] * xj;
    });
  });
}

// x ← L⁻ᵀ x for a compile-time size N, fully unrolled. Each x_j, once known, is taken
// out of all x_i, i < j (L's row j), so the dependency chain from one unknown to the next
// is one multiply-add and one multiply (a dot product per unknown chained N − 1 − j).
template <int N, int LD>
__attribute__((flatten)) inline void LowerTransposeSolveFixed(const double* __restrict L,
                                                              const double* __restrict inv_diag,
                                                              double* __restrict x) {
  Unroll<0, N>([&](auto jr) {
    constexpr int j = N - 1 - decltype(jr)::value;
    const double xj = x[j] * inv_diag[j];
    x[j] = xj;
    Unroll<0, j>([&](auto ic) {
      constexpr int i = decltype(ic)::value;
      x[i] -= L[j + i * LD] * xj;
    });
  });
}

// C(i, c) += Σ_{p0 <= p < p1} A(i, p) B(p, c) for the 4·RB rows i of a panel and its
// first `ncols` <= 4 columns c: A column-major (A(i, p) = A[i + p·lda]), B addressed by
// strides (B(p, c) = B[p·bp + c·bc], so B may be a transposed view), C column-major
// with leading dimension ldc. The 4·RB × 4 block is accumulated in registers (RB <= 6:
// at most 24 accumulators), so every loaded column of A serves four columns of C.
// Columns c >= ncols are computed but not stored (B must be readable there).
// kAssign: C = instead of C += (C need not be initialised).
template <int RB, bool kAssign = false>
inline void GemmPanel(const double* __restrict A, int lda, const double* __restrict B, int bp,
                      int bc, int p0, int p1, int ncols, double* __restrict C, int ldc) {
  Vec4 acc[RB][4];
  for (int c = 0; c < 4; ++c)
    for (int b = 0; b < RB; ++b) acc[b][c] = Vec4{0.0, 0.0, 0.0, 0.0};
  for (int p = p0; p < p1; ++p) {
    Vec4 a[RB];
    for (int b = 0; b < RB; ++b) a[b] = Load4(A + p * lda + 4 * b);
    for (int c = 0; c < 4; ++c) {
      const double f = B[p * bp + c * bc];
      const Vec4 fv = {f, f, f, f};
      for (int b = 0; b < RB; ++b) acc[b][c] += a[b] * fv;
    }
  }
  for (int c = 0; c < ncols; ++c) {
    for (int b = 0; b < RB; ++b) {
      if constexpr (kAssign) {
        Store4(C + c * ldc + 4 * b, acc[b][c]);
      } else {
        Store4(C + c * ldc + 4 * b, Load4(C + c * ldc + 4 * b) + acc[b][c]);
      }
    }
  }
}

// GemmPanel with the row-block count chosen at run time; taller panels in strips of 24.
inline void GemmPanelDispatch(int rb, const double* A, int lda, const double* B, int bp, int bc,
                              int p0, int p1, int ncols, double* C, int ldc) {
  for (int r = 0; r < rb; r += 6) {
    const double* Ar = A + 4 * r;
    double* Cr = C + 4 * r;
    switch (std::min(6, rb - r)) {
      case 1:
        GemmPanel<1>(Ar, lda, B, bp, bc, p0, p1, ncols, Cr, ldc);
        break;
      case 2:
        GemmPanel<2>(Ar, lda, B, bp, bc, p0, p1, ncols, Cr, ldc);
        break;
      case 3:
        GemmPanel<3>(Ar, lda, B, bp, bc, p0, p1, ncols, Cr, ldc);
        break;
      case 4:
        GemmPanel<4>(Ar, lda, B, bp, bc, p0, p1, ncols, Cr, ldc);
        break;
      case 5:
        GemmPanel<5>(Ar, lda, B, bp, bc, p0, p1, ncols, Cr, ldc);
        break;
      default:
        GemmPanel<6>(Ar, lda, B, bp, bc, p0, p1, ncols, Cr, ldc);
        break;
    }
  }
}

template <int M, int N>
inline void Gemv(int m_rt, int n_rt, const double* __restrict A, int lda,
                 const double* __restrict x, int incx, double* __restrict y) {
  const int n = (N == Eigen::Dynamic) ? n_rt : N;
  if constexpr (M != Eigen::Dynamic && M % 4 == 0) {
    // Two accumulator sets (even and odd columns) halve the chain of dependent FMAs.
    constexpr int kBlocks = M / 4;
    Vec4 acc[kBlocks], acc2[kBlocks];
    for (int b = 0; b < kBlocks; ++b) {
      acc[b] = Load4(y + 4 * b);
      acc2[b] = Vec4{0.0, 0.0, 0.0, 0.0};
    }
    int j = 0;
    for (; j + 1 < n; j += 2) {
      const double f = x[j * incx], f2 = x[(j + 1) * incx];
      const Vec4 fv = {f, f, f, f}, fv2 = {f2, f2, f2, f2};
      const double* __restrict a = A + j * lda;
      for (int b = 0; b < kBlocks; ++b) {
        acc[b] += Load4(a + 4 * b) * fv;
        acc2[b] += Load4(a + lda + 4 * b) * fv2;
      }
    }
    if (j < n) {
      const double f = x[j * incx];
      const Vec4 fv = {f, f, f, f};
      const double* __restrict a = A + j * lda;
      for (int b = 0; b < kBlocks; ++b) acc[b] += Load4(a + 4 * b) * fv;
    }
    for (int b = 0; b < kBlocks; ++b) Store4(y + 4 * b, acc[b] + acc2[b]);
  } else {
    const int m = (M == Eigen::Dynamic) ? m_rt : M;
    for (int j = 0; j < n; ++j) {
      const double f = x[j * incx];
      const double* __restrict a = A + j * lda;
      for (int i = 0; i < m; ++i) y[i] += a[i] * f;
    }
  }
}

// Appends the nonzeros of x[0], x[stride], ..., x[(n − 1)·stride] to (idx, val) at
// position count, with indices first + j; returns the new count. Branch-free: every
// entry is written, and the count advances only past a nonzero.
inline int AppendNonzeros(const double* __restrict x, int n, int stride, int first,
                          int* __restrict idx, double* __restrict val, int count) {
  for (int j = 0; j < n; ++j) {
    const double a = x[j * stride];
    idx[count] = first + j;
    val[count] = a;
    count += a != 0.0;
  }
  return count;
}

// Element-wise loops of the iteration, on restrict pointers so that they vectorise.
void Axpy(int n, double alpha, const double* __restrict dx, double* __restrict x) {
  for (int i = 0; i < n; ++i) x[i] += alpha * dx[i];
}
// Calls f(b, e) for the row ranges of stage s that the iteration visits, [0, r1) and
// [r2, nr) (the state-bound rows between are skipped when the stage has none).
template <typename Stage, typename F>
void ForRowRanges(const Stage& s, F&& f) {
  f(0, s.r1);
  f(s.r2, s.nr);
}

// Norms and sums gathered by the residual pass.
struct ResidualNorms {
  double stat = 0, eq = 0, ineq = 0, comp = 0, comp_max = 0, lam_max = 0, v_max = 0;
};

}  // namespace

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

// Gathered by the forward pass of a Newton step (Δt, Δλ): the longest step α <= 1 that
// keeps t, λ >= 0, and the sums that give Σ (t + αΔt)(λ + αΔλ) = Σtλ + α s1 + α² s2
// for any α without another pass.
struct RiccatiIpmSolver::StepSums {
  double alpha = 1.0, s1 = 0.0, s2 = 0.0;
};

struct RiccatiIpmSolver::KernelTable {
  // scratch: room for nx1·ldv doubles.
  bool (*factor)(Stage& s, const Stage* next, double reg, FactorMode mode, double* scratch);
  // sigma_mu < 0: predictor (rc = tλ); else corrector, rc = tλ + Δt_aff Δλ_aff − σμ.
  void (*backward)(Stage& s, const Stage* next, FactorMode mode, double sigma_mu);
  // u_only: Δx_k = 0 (fixed x_0); need_dpi: compute Δπ_k.
  void (*forward)(Stage& s, Stage* next, bool u_only, bool need_dpi, StepSums* sums);
  // prev_pi: π_{k-1} (nullptr at k = 0); x_next: x_{k+1} (nullptr on the last stage);
  // u_only: the stationarity norm covers u only (fixed x_0).
  void (*residual)(Stage& s, const double* prev_pi, const double* x_next, bool u_only,
                   ResidualNorms* out);
  // The step α along the Newton direction, linear residuals scaled by f (see Step()).
  void (*step)(Stage& s, double alpha, double f, ResidualNorms* out);
};

// The per-stage kernels. With NX, NU fixed every size but ng is a compile-time constant
// (and nx_{k+1} is NX or 0); with Eigen::Dynamic they read the stage's sizes.
template <int NX, int NU>
struct RiccatiIpmSolver::StageKernels {
  static constexpr bool kFixed = NX != Eigen::Dynamic && NU != Eigen::Dynamic;
  static constexpr int kNv = kFixed ? NX + NU : Eigen::Dynamic;
  static constexpr int kNu = kFixed ? NU : Eigen::Dynamic;
  static constexpr int kNx = kFixed ? NX : Eigen::Dynamic;
  static int Nx(const Stage& s) { return kFixed ? NX : s.nx; }
  static int Nu(const Stage& s) { return kFixed ? NU : s.nu; }
  static int Nv(const Stage& s) { return kFixed ? NX + NU : s.nv; }
  static int Ld(const Stage& s) { return kFixed ? RoundUp4(NX + NU) : s.ldv; }
  static int Nx1(const Stage& s) { return kFixed ? NX : s.nx1; }  // when s.nx1 > 0

  static constexpr int kLdu = kFixed ? RoundUp4(NU) : Eigen::Dynamic;  // Dt's rows

  // out[r] = row r of [D C] times v.
  static void RowsTimes(const Stage& s, const double* __restrict v, double* __restrict out) {
    if constexpr (kFixed) {
      if (s.rows_dense) {  // four rows at a time: Σ_j D(r0:r0+4, j) v_j
        const int ng = s.ng;
        const double* __restrict D = s.D.data();
        for (int r0 = 0; r0 < ng; r0 += 4) {
          Vec4 acc = {0.0, 0.0, 0.0, 0.0};
          Unroll<0, NU>([&](auto jc) {
            constexpr int j = decltype(jc)::value;
            acc += Load4(D + r0 + j * ng) * v[j];
          });
          Store4(out + r0, acc);
        }
        return;
      }
    }
    const int nv = Nv(s);
    for (int r = 0; r < s.ng; ++r) {
      const int* col = &s.g_col[r * nv];
      const double* val = &s.g_val[r * nv];
      double acc = 0.0;
      for (int a = 0; a < s.g_cnt[r]; ++a) acc += val[a] * v[col[a]];
      out[r] = acc;
    }
  }
  // out += [D C]' w.
  static void RowsTransposeTimes(const Stage& s, const double* __restrict w,
                                 double* __restrict out) {
    if constexpr (kFixed) {
      if (s.rows_dense) {  // out(0:ldu) += Σ_r Dt(:, r) w_r (Dt's padding rows add zero)
        constexpr int kBlocks = kLdu / 4;
        const double* __restrict Dt = s.Dt.data();
        Vec4 acc[kBlocks > 0 ? kBlocks : 1];
        Unroll<0, kBlocks>([&](auto b) { acc[b] = Load4(out + 4 * b); });
        for (int r = 0; r < s.ng; ++r) {
          const double wr = w[r];
          Unroll<0, kBlocks>([&](auto b) { acc[b] += Load4(Dt + r * kLdu + 4 * b) * wr; });
        }
        Unroll<0, kBlocks>([&](auto b) { Store4(out + 4 * b, acc[b]); });
        return;
      }
    }
    const int nv = Nv(s);
    for (int r = 0; r < s.ng; ++r) {
      const double wr = w[r];
      if (wr == 0.0) continue;
      const int* col = &s.g_col[r * nv];
      const double* val = &s.g_val[r * nv];
      for (int a = 0; a < s.g_cnt[r]; ++a) out[col[a]] += val[a] * wr;
    }
  }

  static constexpr int kLd = kFixed ? RoundUp4(NX + NU) : Eigen::Dynamic;

  // Calls f(T{}, i) for the rows the iteration visits, [0, r1) and [r2, nr). With the
  // MPC's rows (no state bound, ng = 4 nu / 3: a friction pyramid per stance leg) both
  // ranges are compile-time constants, taken in blocks of four (T = Vec4, rows i..i+3),
  // the first rounded up to a multiple of four (the extra rows are state rows with the
  // neutral values of absent sides, which every row loop leaves as they are and which
  // add nothing to its sums); else one row at a time (T = double).
  template <typename F>
  static void ForRowBlocks(const Stage& s, F&& f) {
    if constexpr (kFixed) {
      constexpr int kNg = 4 * NU / 3;
      if (s.r1 == NU && s.r2 == NX + NU && s.ng == kNg && s.state_rows_neutral) {
        static_assert(RoundUp4(NU) <= NX + NU && kNg % 4 == 0, "MPC row layout");
        Unroll<0, RoundUp4(NU) / 4>([&](auto b) { f(Vec4{}, 4 * decltype(b)::value); });
        Unroll<0, kNg / 4>([&](auto b) { f(Vec4{}, NX + NU + 4 * decltype(b)::value); });
        return;
      }
    }
    ForRowRanges(s, [&](int b, int e) {
      for (int i = b; i < e; ++i) f(0.0, i);
    });
  }

  // Cholesky with K of N pivots taken (K = N: all), compile-time sizes where fixed.
  static constexpr bool kUsesInputPivots = kFixed && NX % 4 == 0;  // (K, N) = (NU, NX + NU)
  template <int N, int K>
  static bool Cholesky(double* L, int n, int k, int ld, double* inv_diag) {
    if constexpr (kFixed) {
      if constexpr (K == NU && N == NX + NU && kUsesInputPivots) {
        return InputPivotsFixed<NU, NX, kLd>(L, inv_diag);
      } else {
        return CholeskyFixed<N, kLd, K>(L, inv_diag);
      }
    } else {
      return CholeskyInPlace(L, n, ld, inv_diag, k);
    }
  }

  // Lower triangle of L(:, 0:ncol) += [B A]' P [B A], P = P_{k+1} (n1×n1, both triangles,
  // leading dimension ldp). W (scratch) = [B A]' P, ld×n1.
  // What the cost-to-go product starts from: L itself (+=), or, with fixed sizes and
  // sparse [B A] only, H or zero (L(:, 0:ncol) = H(:, 0:ncol) + ..., or = ...), so that L
  // need not be initialised first.
  enum class Start { kL, kH, kZero };
  static void AddCostToGo(const Stage& s, const double* __restrict P, int ldp, int ncol,
                          double* __restrict W, double* __restrict L, Start start) {
    const int nv = Nv(s), ld = Ld(s), n1 = Nx1(s);
    const double* __restrict ABt = s.ABt.data();
    if (s.ab_sparse) {
      // Row i of W is Σ_p AB(p, i) P(p, :), P symmetric: a combination of the columns of
      // P over the nonzeros of column i of [B A] (stored as row i of W).
      if constexpr (kFixed && NX % 4 == 0) {
        // Four rows of W at a time, computed as columns in registers and transposed in
        // 4×4 blocks, so that W is written (and read below) in whole vectors; rows
        // nv..ld-1 (padding) come out zero.
        for (int i0 = 0; i0 < kLd; i0 += 4) {
          Vec4 acc[4][NX / 4];
          Unroll<0, 4>([&](auto cc) {
            constexpr int c = decltype(cc)::value;
            for (Vec4& v : acc[c]) v = Vec4{0.0, 0.0, 0.0, 0.0};
            const int i = i0 + c;
            if (i >= nv) return;
            const int cnt = s.ab_start[i + 1] - s.ab_start[i];
            const int* row = &s.ab_row[s.ab_start[i]];
            const double* val = &s.ab_val[s.ab_start[i]];
            for (int a = 0; a < cnt; ++a) {
              const double f = val[a];
              const Vec4 fv = {f, f, f, f};
              const double* pc = P + row[a] * ldp;
              Unroll<0, NX / 4>([&](auto bc) {
                constexpr int b = decltype(bc)::value;
                acc[c][b] += Load4(pc + 4 * b) * fv;
              });
            }
          });
          Unroll<0, NX / 4>([&](auto bc) {
            constexpr int b = decltype(bc)::value;
            Transpose4(acc[0][b], acc[1][b], acc[2][b], acc[3][b]);
            Unroll<0, 4>([&](auto mc) {
              constexpr int m = decltype(mc)::value;
              Store4(W + i0 + (4 * b + m) * ld, acc[m][b]);
            });
          });
        }
      } else {
        for (int i = 0; i < nv; ++i) {
          const int cnt = s.ab_start[i + 1] - s.ab_start[i];
          const int* row = &s.ab_row[s.ab_start[i]];
          const double* val = &s.ab_val[s.ab_start[i]];
          for (int q = 0; q < n1; ++q) W[i + q * ld] = 0.0;
          for (int a = 0; a < cnt; ++a) {
            const double f = val[a];
            const double* pc = P + row[a] * ldp;
            for (int q = 0; q < n1; ++q) W[i + q * ld] += f * pc[q];
          }
        }
      }
      // Column j of [B A]'P[B A] is Σ_q AB(q, j) W(:, q); rows from j's 4-block down.
      for (int j = 0; j < ncol; ++j) {
        const int cnt = s.ab_start[j + 1] - s.ab_start[j];
        const int* row = &s.ab_row[s.ab_start[j]];
        const double* val = &s.ab_val[s.ab_start[j]];
        double* __restrict lj = L + j * ld;
        if constexpr (kFixed) {  // the whole column in registers (upper part: never read)
          constexpr int kBlocks = kLd / 4;
          Vec4 acc[kBlocks];
          const double* __restrict init = (start == Start::kH ? s.H.data() : L) + j * ld;
          Unroll<0, kBlocks>([&](auto bc) {
            acc[bc] = start == Start::kZero ? Vec4{0.0, 0.0, 0.0, 0.0} : Load4(init + 4 * bc);
          });
          for (int a = 0; a < cnt; ++a) {
            const double f = val[a];
            const Vec4 fv = {f, f, f, f};
            const double* __restrict wq = W + row[a] * ld;
            Unroll<0, kBlocks>([&](auto bc) { acc[bc] += Load4(wq + 4 * bc) * fv; });
          }
          Unroll<0, kBlocks>([&](auto bc) { Store4(lj + 4 * bc, acc[bc]); });
        } else {
          for (int a = 0; a < cnt; ++a) {
            const double f = val[a];
            const double* __restrict wq = W + row[a] * ld;
            for (int r = j; r < nv; ++r) lj[r] += f * wq[r];
          }
        }
      }
      return;
    }
    if constexpr (kFixed && NX % 4 == 0) {
      // W = [B A]' P in 4-column panels (padding rows of ABt are zero, so are W's).
      constexpr int kBlocks = kLd / 4;
      for (int c0 = 0; c0 < n1; c0 += 4)
        GemmPanel<kBlocks, true>(ABt, ld, P + c0 * ldp, 1, ldp, 0, n1, 4, W + c0 * ld, ld);
      // Lower triangle of L += W [B A], 4-column panels from the diagonal block down (a
      // few entries above the diagonal inside those blocks are written too, never read).
      for (int j0 = 0; j0 < ncol; j0 += 4) {
        GemmPanelDispatch(kBlocks - j0 / 4, W + j0, ld, ABt + j0, ld, 1, 0, n1,
                          std::min(4, ncol - j0), L + j0 * (ld + 1), ld);
      }
    } else {
      for (int c = 0; c < n1; ++c) {
        double* wc = W + c * ld;
        for (int r = 0; r < ld; ++r) wc[r] = 0.0;
        Gemv<kLd, Eigen::Dynamic>(ld, n1, ABt, ld, P + c * ldp, 1, wc);
      }
      // L(:, j) += W [B A](:, j) (whole columns; only the lower triangle is read later).
      for (int j = 0; j < ncol; ++j) Gemv<kLd, kNx>(ld, n1, W, ld, ABt + j, ld, L + j * ld);
    }
  }

  // P_k = L(nu:, nu:): the pivots left its lower triangle; copy it to the upper one, so
  // that P's columns can be used whole.
  static void MirrorSchur(Stage& s) {
    const int nu = Nu(s), nx = Nx(s), ld = Ld(s);
    double* __restrict P = s.L.data() + nu * (ld + 1);
    for (int c = 0; c < nx; ++c)
      for (int i = c + 1; i < nx; ++i) P[c + i * ld] = P[i + c * ld];
  }

  static bool Factor(Stage& s, const Stage* next, double reg, FactorMode mode, double* scratch) {
    const int nv = Nv(s), nu = Nu(s), ld = Ld(s);
    const double* __restrict ml = s.ml.data(), * __restrict mu = s.mu.data(), * __restrict tl = s.tl.data(), * __restrict tu = s.tu.data();
    const double* __restrict ll = s.ll.data(), * __restrict lu = s.lu.data();
    double *__restrict itl = s.itl.data(), *__restrict itu = s.itu.data(), *__restrict sigma = s.sigma.data();
    ForRowBlocks(s, [&](auto tag, int i) {
      using T = decltype(tag);
      const T a = LoadAs<T>(ml + i) / LoadAs<T>(tl + i), c = LoadAs<T>(mu + i) / LoadAs<T>(tu + i);
      StoreAs(itl + i, a);
      StoreAs(itu + i, c);
      StoreAs(sigma + i, LoadAs<T>(ll + i) * a + LoadAs<T>(lu + i) * c);
    });
    double* __restrict L = s.L.data();
    const bool inputs_only = mode == FactorMode::kInputsOnly;
    const bool has_next = next != nullptr && s.nx1 > 0;
    // Z = H + [B A]'P[B A] + diag(reg + σ) + Σ σ_r g_r g_r'. The sparse fixed-size product
    // writes its columns of L (those the mode reads) from H itself, or, with a diagonal H,
    // from zero, the diagonal of H being added below (then H is not read at all).
    const bool fused = kFixed && NX % 4 == 0 && has_next && s.ab_sparse;
    const bool add_hdiag = fused && s.h_diagonal;
    if (!fused) {
      const double* __restrict H = s.H.data();
      for (int j = 0; j < nv; ++j)
        for (int i = 0; i < nv; ++i) L[i + j * ld] = H[i + j * ld];
    }
    if (has_next) {
      const int ld1 = next->ldv;
      AddCostToGo(s, next->L.data() + next->nu * (ld1 + 1), ld1, inputs_only ? nu : nv, scratch, L,
                  !fused      ? Start::kL
                  : add_hdiag ? Start::kZero
                              : Start::kH);
    }
    const double* __restrict hdiag = s.hdiag.data();
    for (int j = 0; j < nv; ++j) L[j + j * ld] += reg + sigma[j] + (add_hdiag ? hdiag[j] : 0.0);
    // General rows: Σ σ_r g_r g_r' (lower triangle; columns ascend within a row).
    if constexpr (kFixed) {
      if (s.rows_dense) {  // the input block's columns in registers: += σ_r D(r, j) Dt(:, r)
        constexpr int kBlocks = kLdu / 4;
        const double* __restrict Dt = s.Dt.data();
        Vec4 acc[NU > 0 ? NU : 1][kBlocks > 0 ? kBlocks : 1];
        Unroll<0, NU>([&](auto j) {
          Unroll<0, kBlocks>([&](auto b) { acc[j][b] = Load4(L + j * kLd + 4 * b); });
        });
        for (int r = 0; r < s.ng; ++r) {
          const double w = sigma[nv + r];
          const double* __restrict d = Dt + r * kLdu;
          Vec4 dr[kBlocks > 0 ? kBlocks : 1];
          Unroll<0, kBlocks>([&](auto b) { dr[b] = Load4(d + 4 * b); });
          Unroll<0, NU>([&](auto j) {
            const double f = w * d[j];
            Unroll<0, kBlocks>([&](auto b) { acc[j][b] += dr[b] * f; });
          });
        }
        Unroll<0, NU>([&](auto j) {
          Unroll<0, kBlocks>([&](auto b) { Store4(L + j * kLd + 4 * b, acc[j][b]); });
        });
        return FactorPivots(s, mode);
      }
    }
    for (int r = 0; r < s.ng; ++r) {
      const double w = sigma[nv + r];
      if (w == 0.0) continue;
      const int cnt = s.g_cnt[r];
      const int* col = &s.g_col[r * nv];
      const double* val = &s.g_val[r * nv];
      for (int a = 0; a < cnt; ++a) {
        const double wa = w * val[a];
        double* la = L + col[a];
        for (int b = 0; b <= a; ++b) la[col[b] * ld] += wa * val[b];
      }
    }
    return FactorPivots(s, mode);
  }

  // Factor()'s last part: the pivots of Z (in L) that the mode takes.
  static bool FactorPivots(Stage& s, FactorMode mode) {
    const int nv = Nv(s), nu = Nu(s), ld = Ld(s);
    double* L = s.L.data();
    double* dinv = s.dinv.data();
    switch (mode) {
      case FactorMode::kInputsOnly:
        return Cholesky<kNu, kNu>(L, nu, nu, ld, dinv);
      case FactorMode::kAll:
        return Cholesky<kNv, kNv>(L, nv, nv, ld, dinv);
      case FactorMode::kInputsAndSchur:
        break;
    }
    if (!Cholesky<kNv, kNu>(L, nv, nu, ld, dinv)) return false;
    if constexpr (!kUsesInputPivots) MirrorSchur(s);  // InputPivotsFixed writes both triangles
    return true;
  }

  static void Backward(Stage& s, const Stage* next, FactorMode mode, double sigma_mu) {
    const int nv = Nv(s), nu = Nu(s), ld = Ld(s);
    const double* __restrict ll = s.ll.data(), * __restrict lu = s.lu.data(), * __restrict tl = s.tl.data(), * __restrict tu = s.tu.data();
    const double *__restrict rl = s.rl.data(), *__restrict ru = s.ru.data(), *__restrict itl = s.itl.data(), *__restrict itu = s.itu.data();
    double* __restrict rcl = s.rcl.data(), * __restrict rcu = s.rcu.data(), * __restrict wr = s.wr.data();
    // Complementarity right-hand sides rc, then r̃_v = r_v + G'[(rcl + λl rl)/tl − (rcu + λu ru)/tu].
    const double* __restrict ml = s.ml.data(), * __restrict mu = s.mu.data();
    const double *__restrict dtl = s.dtl.data(), *__restrict dtu = s.dtu.data(), *__restrict dll = s.dll.data(), *__restrict dlu = s.dlu.data();
    const bool corrector = sigma_mu >= 0.0;
    ForRowBlocks(s, [&](auto tag, int i) {
      using T = decltype(tag);
      const T l_l = LoadAs<T>(ll + i), l_u = LoadAs<T>(lu + i);
      T cl = LoadAs<T>(tl + i) * l_l, cu = LoadAs<T>(tu + i) * l_u;
      if (corrector) {
        cl = LoadAs<T>(ml + i) * (cl + LoadAs<T>(dtl + i) * LoadAs<T>(dll + i) - sigma_mu);
        cu = LoadAs<T>(mu + i) * (cu + LoadAs<T>(dtu + i) * LoadAs<T>(dlu + i) - sigma_mu);
      }
      StoreAs(rcl + i, cl);
      StoreAs(rcu + i, cu);
      StoreAs(wr + i, (cl + l_l * LoadAs<T>(rl + i)) * LoadAs<T>(itl + i) -
                          (cu + l_u * LoadAs<T>(ru + i)) * LoadAs<T>(itu + i));
    });
    double* __restrict l = s.lvec.data();
    const double* __restrict rv = s.rv.data();
    for (int i = 0; i < nv; ++i) l[i] = rv[i] + wr[i];
    RowsTransposeTimes(s, wr + nv, l);
    if (next != nullptr && s.nx1 > 0) {
      const int n1 = Nx1(s), ld1 = next->ldv;
      double* __restrict t = s.tmp_nx1.data();
      // t = P_{k+1} b̃ + p_{k+1};  l += [B A]' t.
      const double* ln = next->lvec.data() + next->nu;
      for (int c = 0; c < n1; ++c) t[c] = ln[c];
      Gemv<kNx, kNx>(n1, n1, next->L.data() + next->nu * (ld1 + 1), ld1, s.rb.data(), 1, t);
      Gemv<kLd, kNx>(ld, n1, s.ABt.data(), ld, t, 1, l);
    }
    // l ← [L_uu⁻¹ l_u; p_k = l_x − L_xu L_uu⁻¹ l_u] (kAll: l ← L⁻¹ l; kInputsOnly: l_u only).
    const double* L = s.L.data();
    const double* dinv = s.dinv.data();
    if constexpr (kFixed) {
      switch (mode) {
        case FactorMode::kInputsOnly:
          LowerSolveFixed<NU, kLd>(L, dinv, l);
          break;
        case FactorMode::kAll:
          LowerSolveFixed<NX + NU, kLd>(L, dinv, l);
          break;
        case FactorMode::kInputsAndSchur:
          LowerSolveFixed<NX + NU, kLd, NU>(L, dinv, l);
          break;
      }
    } else {
      switch (mode) {
        case FactorMode::kInputsOnly:
          LowerSolve(L, dinv, nu, ld, l, nu);
          break;
        case FactorMode::kAll:
          LowerSolve(L, dinv, nv, ld, l, nv);
          break;
        case FactorMode::kInputsAndSchur:
          LowerSolve(L, dinv, nv, ld, l, nu);
          break;
      }
    }
  }

  // need_dpi: compute Δπ (the predictor's is never used).
  static void Forward(Stage& s, Stage* next, bool u_only, bool need_dpi, StepSums* sums) {
    const int nv = Nv(s), nu = Nu(s), nx = Nx(s), ld = Ld(s);
    double* __restrict dv = s.dv.data();
    const double* __restrict l = s.lvec.data();
    const double* __restrict L = s.L.data();
    if (nu > 0) {
      for (int i = 0; i < nu; ++i) dv[i] = -l[i];
      if (!u_only) {
        for (int i = 0; i < nu; ++i) {
          const double* li = L + i * ld + nu;     // L_xu column i
          if constexpr (kFixed && NX % 4 == 0) {  // four partial sums, one per lane
            Vec4 acc4 = {0.0, 0.0, 0.0, 0.0};
            Unroll<0, NX / 4>([&](auto bc) {
              constexpr int b = 4 * decltype(bc)::value;
              acc4 += Load4(li + b) * Load4(dv + nu + b);
            });
            dv[i] -= (acc4[0] + acc4[1]) + (acc4[2] + acc4[3]);
          } else {
            double acc = 0.0;
            for (int p = 0; p < nx; ++p) acc += li[p] * dv[nu + p];
            dv[i] -= acc;
          }
        }
      }
      if constexpr (kFixed) {
        LowerTransposeSolveFixed<NU, kLd>(L, s.dinv.data(), dv);
      } else {
        LowerTransposeSolve(L, s.dinv.data(), nu, ld, dv);
      }
    }
    if (next != nullptr && s.nx1 > 0) {
      const int n1 = Nx1(s), ld1 = next->ldv;
      double* dx1 = next->dv.data() + next->nu;
      const double* __restrict rb = s.rb.data();
      for (int i = 0; i < n1; ++i) dx1[i] = rb[i];
      Gemv<kNx, kNv>(n1, nv, s.AB.data(), n1, dv, 1, dx1);
      if (need_dpi) {  // Δπ = P_{k+1} Δx_{k+1} + p_{k+1}
        const double* ln = next->lvec.data() + next->nu;
        double* __restrict dpi = s.dpi.data();
        for (int c = 0; c < n1; ++c) dpi[c] = ln[c];
        Gemv<kNx, kNx>(n1, n1, next->L.data() + next->nu * (ld1 + 1), ld1, dx1, 1, dpi);
      }
    }
    // Slack and multiplier steps.
    double* __restrict gv = s.gval.data();
    for (int i = 0; i < nv; ++i) gv[i] = dv[i];
    RowsTimes(s, dv, gv + nv);
    const double* __restrict ml = s.ml.data(), * __restrict mu = s.mu.data(), * __restrict rl = s.rl.data(), * __restrict ru = s.ru.data();
    const double* __restrict rcl = s.rcl.data(), * __restrict rcu = s.rcu.data(), * __restrict ll = s.ll.data(), * __restrict lu = s.lu.data();
    const double* __restrict itl = s.itl.data(), * __restrict itu = s.itu.data();
    const double* __restrict tl = s.tl.data(), * __restrict tu = s.tu.data();
    double *__restrict dtl = s.dtl.data(), *__restrict dtu = s.dtu.data(), *__restrict dll = s.dll.data(), *__restrict dlu = s.dlu.data();
    double alpha = sums->alpha, s1 = 0.0, s2 = 0.0;
    Vec4 s1v = {0.0, 0.0, 0.0, 0.0}, s2v = s1v;
    ForRowBlocks(s, [&](auto tag, int i) {
      using T = decltype(tag);
      const T g = LoadAs<T>(gv + i), t_l = LoadAs<T>(tl + i), t_u = LoadAs<T>(tu + i);
      const T l_l = LoadAs<T>(ll + i), l_u = LoadAs<T>(lu + i);
      const T a = LoadAs<T>(ml + i) * (g + LoadAs<T>(rl + i));
      const T c = LoadAs<T>(mu + i) * (LoadAs<T>(ru + i) - g);
      const T da = -(LoadAs<T>(rcl + i) + l_l * a) * LoadAs<T>(itl + i);
      const T dc = -(LoadAs<T>(rcu + i) + l_u * c) * LoadAs<T>(itu + i);
      StoreAs(dtl + i, a);
      StoreAs(dtu + i, c);
      StoreAs(dll + i, da);
      StoreAs(dlu + i, dc);
      // Absent sides have Δt = Δλ = 0 (and λ = 0): they add nothing.
      const T p1 = (t_l * da + l_l * a) + (t_u * dc + l_u * c), p2 = a * da + c * dc;
      if constexpr (std::is_same_v<T, double>) {
        s1 += p1;
        s2 += p2;
        LimitStep(t_l, a, &alpha);
        LimitStep(l_l, da, &alpha);
        LimitStep(t_u, c, &alpha);
        LimitStep(l_u, dc, &alpha);
      } else {
        s1v += p1;
        s2v += p2;
        // Divisions only where the current α would cross a bound (rare past the first
        // rows): t + αΔt < 0 in some lane.
        const T av = {alpha, alpha, alpha, alpha};
        if (MinOf(Min(Min(t_l + av * a, l_l + av * da), Min(t_u + av * c, l_u + av * dc))) < 0.0) {
          for (int m = 0; m < 4; ++m) {
            LimitStep(t_l[m], a[m], &alpha);
            LimitStep(l_l[m], da[m], &alpha);
            LimitStep(t_u[m], c[m], &alpha);
            LimitStep(l_u[m], dc[m], &alpha);
          }
        }
      }
    });
    sums->alpha = alpha;
    sums->s1 += s1 + Sum(s1v);
    sums->s2 += s2 + Sum(s2v);
  }

  static void Residual(Stage& s, const double* prev_pi, const double* x_next, bool u_only,
                       ResidualNorms* out) {
    const int nv = Nv(s), nu = Nu(s), nx = Nx(s), ld = Ld(s);
    const double* __restrict v = s.v.data();
    double* __restrict gv = s.gval.data(), * __restrict y = s.wr.data(), * __restrict rv = s.rv.data();
    const double* __restrict ll = s.ll.data(), * __restrict lu = s.lu.data(), * __restrict g = s.g.data(), * __restrict H = s.H.data();
    for (int i = 0; i < nv; ++i) gv[i] = v[i];
    RowsTimes(s, v, gv + nv);
    ForRowBlocks(s, [&](auto tag, int i) {  // y = λ_u − λ_l per row
      using T = decltype(tag);
      StoreAs(y + i, LoadAs<T>(lu + i) - LoadAs<T>(ll + i));
    });
    for (int i = 0; i < nv; ++i) rv[i] = g[i] + y[i];
    RowsTransposeTimes(s, y + nv, rv);
    if (s.h_diagonal) {
      const double* __restrict hdiag = s.hdiag.data();
      for (int i = 0; i < nv; ++i) rv[i] += hdiag[i] * v[i];
    } else {
      Gemv<kLd, kNv>(ld, nv, H, ld, v, 1, rv);
    }
    if (s.nx1 > 0) {
      const int n1 = Nx1(s);
      Gemv<kLd, kNx>(ld, n1, s.ABt.data(), ld, s.pi.data(), 1, rv);
      double* __restrict rb = s.rb.data();
      const double* __restrict b = s.b.data();
      for (int i = 0; i < n1; ++i) rb[i] = b[i] - x_next[i];
      Gemv<kNx, kNv>(n1, nv, s.AB.data(), n1, v, 1, rb);
      double eq = out->eq;
      for (int i = 0; i < n1; ++i) eq = std::max(eq, std::abs(rb[i]));
      out->eq = eq;
    }
    if (prev_pi != nullptr) {
      for (int i = 0; i < nx; ++i) rv[nu + i] -= prev_pi[i];
    }
    double stat = out->stat, vmax = out->v_max;
    const int nstat = u_only ? nu : nv;
    for (int i = 0; i < nstat; ++i) stat = std::max(stat, std::abs(rv[i]));
    for (int i = 0; i < nv; ++i) vmax = std::max(vmax, std::abs(v[i]));
    out->stat = stat;
    out->v_max = vmax;
    const double* __restrict ml = s.ml.data(), * __restrict mu = s.mu.data(), * __restrict lo = s.lo.data(), * __restrict up = s.up.data();
    const double* __restrict tl = s.tl.data(), * __restrict tu = s.tu.data();
    double* __restrict rl = s.rl.data(), * __restrict ru = s.ru.data();
    double ineq = out->ineq, comp = 0.0, cmax = out->comp_max, lmax = out->lam_max;
    Vec4 ineqv = {0.0, 0.0, 0.0, 0.0}, compv = ineqv, cmaxv = ineqv, lmaxv = ineqv;
    ForRowBlocks(s, [&](auto tag, int i) {
      using T = decltype(tag);
      const T g = LoadAs<T>(gv + i), t_l = LoadAs<T>(tl + i), t_u = LoadAs<T>(tu + i);
      const T l_l = LoadAs<T>(ll + i), l_u = LoadAs<T>(lu + i);
      const T a = LoadAs<T>(ml + i) * (g - LoadAs<T>(lo + i) - t_l);
      const T b = LoadAs<T>(mu + i) * (LoadAs<T>(up + i) - g - t_u);
      StoreAs(rl + i, a);
      StoreAs(ru + i, b);
      // Absent sides have λ = 0, so their products vanish.
      const T pl = t_l * l_l, pu = t_u * l_u;
      const T in = Max(Abs(a), Abs(b)), cm = Max(pl, pu), lm = Max(Abs(l_l), Abs(l_u));
      if constexpr (std::is_same_v<T, double>) {
        ineq = std::max(ineq, in);
        comp += pl + pu;
        cmax = std::max(cmax, cm);
        lmax = std::max(lmax, lm);
      } else {
        ineqv = Max(ineqv, in);
        compv += pl + pu;
        cmaxv = Max(cmaxv, cm);
        lmaxv = Max(lmaxv, lm);
      }
    });
    out->ineq = std::max(ineq, MaxOf(ineqv));
    out->comp += comp + Sum(compv);
    out->comp_max = std::max(cmax, MaxOf(cmaxv));
    out->lam_max = std::max(lmax, MaxOf(lmaxv));
  }

  // The step of length α from the Newton direction; residuals scaled by f; gathers the
  // comp, comp_max, lam_max and v_max of `out` at the new point.
  static void TakeStep(Stage& s, double alpha, double f, ResidualNorms* out) {
    Axpy(s.nx1, alpha, s.dpi.data(), s.pi.data());
    double* __restrict v = s.v.data();
    double* __restrict rv = s.rv.data();
    double* __restrict rb = s.rb.data();
    const double* __restrict dv = s.dv.data();
    double vmax = out->v_max;
    for (int i = 0; i < Nv(s); ++i) {
      v[i] += alpha * dv[i];
      rv[i] *= f;
      vmax = std::max(vmax, std::abs(v[i]));
    }
    for (int i = 0; i < s.nx1; ++i) rb[i] *= f;
    out->v_max = vmax;
    double* __restrict tl = s.tl.data(), * __restrict tu = s.tu.data();
    double* __restrict ll = s.ll.data(), * __restrict lu = s.lu.data();
    double* __restrict rl = s.rl.data(), * __restrict ru = s.ru.data();
    const double* __restrict dtl = s.dtl.data(), * __restrict dtu = s.dtu.data();
    const double* __restrict dll = s.dll.data(), * __restrict dlu = s.dlu.data();
    double comp = 0.0, cmax = out->comp_max, lmax = out->lam_max;
    Vec4 compv = {0.0, 0.0, 0.0, 0.0}, cmaxv = compv, lmaxv = compv;
    ForRowBlocks(s, [&](auto tag, int i) {
      using T = decltype(tag);
      const T t_l = LoadAs<T>(tl + i) + alpha * LoadAs<T>(dtl + i);
      const T t_u = LoadAs<T>(tu + i) + alpha * LoadAs<T>(dtu + i);
      const T l_l = LoadAs<T>(ll + i) + alpha * LoadAs<T>(dll + i);
      const T l_u = LoadAs<T>(lu + i) + alpha * LoadAs<T>(dlu + i);
      StoreAs(tl + i, t_l);
      StoreAs(tu + i, t_u);
      StoreAs(ll + i, l_l);
      StoreAs(lu + i, l_u);
      StoreAs(rl + i, f * LoadAs<T>(rl + i));
      StoreAs(ru + i, f * LoadAs<T>(ru + i));
      const T pl = t_l * l_l, pu = t_u * l_u;
      const T cm = Max(pl, pu), lm = Max(Abs(l_l), Abs(l_u));
      if constexpr (std::is_same_v<T, double>) {
        comp += pl + pu;
        cmax = std::max(cmax, cm);
        lmax = std::max(lmax, lm);
      } else {
        compv += pl + pu;
        cmaxv = Max(cmaxv, cm);
        lmaxv = Max(lmaxv, lm);
      }
    });
    out->comp += comp + Sum(compv);
    out->comp_max = std::max(cmax, MaxOf(cmaxv));
    out->lam_max = std::max(lmax, MaxOf(lmaxv));
  }

  static constexpr KernelTable kTable{&Factor, &Backward, &Forward, &Residual, &TakeStep};
};

template <int NX, int NU>
constexpr RiccatiIpmSolver::KernelTable RiccatiIpmSolver::StageKernels<NX, NU>::kTable;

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

namespace {

// acc |= the bits of p[i]·0 for i < n, four entries at a time (the tail into lane 0). x·0
// is ±0 for a finite x and NaN for ±Inf or NaN, so an exponent bit of acc is set iff an
// entry is not finite (NonFinite()). Bit operations on vectors, since a floating-point
// sum (the x·0 test of AllFinite) would not vectorise here without -ffast-math.
using Bits4 = unsigned long long __attribute__((vector_size(32)));
inline void OrTimesZero(const double* p, int n, Bits4& acc) {
  const Vec4 zero = {0.0, 0.0, 0.0, 0.0};
  int i = 0;
  for (; i + 8 <= n; i += 8) {
    acc |= reinterpret_cast<Bits4>(Load4(p + i) * zero);
    acc |= reinterpret_cast<Bits4>(Load4(p + i + 4) * zero);
  }
  for (; i + 4 <= n; i += 4) acc |= reinterpret_cast<Bits4>(Load4(p + i) * zero);
  for (; i < n; ++i) {
    unsigned long long b;
    const double z = p[i] * 0.0;
    __builtin_memcpy(&b, &z, sizeof(b));
    acc[0] |= b;
  }
}
inline bool NonFinite(const Bits4& acc) {
  constexpr unsigned long long kExponent = 0x7ff0000000000000ull;
  return (((acc[0] | acc[1]) | (acc[2] | acc[3])) & kExponent) != 0;
}
using Mask4 = decltype(Vec4{} != Vec4{});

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
