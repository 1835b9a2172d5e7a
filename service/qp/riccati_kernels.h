// The Riccati IPM's kernels (private to service/qp/riccati_ipm*.cc): raw-loop Cholesky and
// triangular solves for run-time sizes, fixed-size Cholesky, GEMM and GEMV for the 12-state
// model, and the per-stage kernels (RiccatiIpmSolver::StageKernels) that factorise the
// stage's KKT block, run the backward and forward Riccati passes, and compute the
// residuals and the step. Numeric kernels: long functions by design.
#pragma once

#include <algorithm>
#include <cmath>
#include <limits>
#include <type_traits>

#include "service/qp/riccati_ipm.h"
#include "service/qp/simd.h"

namespace quadmpc::qp {
namespace riccati_kernels {
// Norms and sums gathered by the residual pass.
struct ResidualNorms {
  double stat = 0, eq = 0, ineq = 0, comp = 0, comp_max = 0, lam_max = 0, v_max = 0;
};

// Internal linkage, as when these lived in riccati_ipm.cc, the one file that includes this
// header: GCC inlines functions it can see whole more readily.
namespace {            // NOLINT(google-build-namespaces)
using namespace simd;  // NOLINT: the kernels are written in this vocabulary

// Raw-loop kernels on column-major storage for the run-time sizes (the fixed-size
// kernels below serve the 12-state model). Only the lower triangle of a factor is read or
// written; the strict upper triangle of the storage holds garbage.
// inv_diag receives 1 / L(j, j). With k < n only the first k pivots are taken: columns
// 0..k-1 become the first k columns of the factor and the trailing block (rows and
// columns k..n-1, lower triangle) becomes the Schur complement A22 − A21 A11⁻¹ A12.
inline bool CholeskyInPlace(double* a, int n, int ld, double* inv_diag, int k) {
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
inline void LowerSolve(const double* __restrict L, const double* __restrict inv_diag, int n, int ld,
                       double* __restrict x, int k) {
  for (int j = 0; j < k; ++j) {
    const double* cj = L + j * ld;
    const double xj = x[j] * inv_diag[j];
    x[j] = xj;
    for (int i = j + 1; i < n; ++i) x[i] -= cj[i] * xj;
  }
}

// x ← L⁻ᵀ x.
inline void LowerTransposeSolve(const double* __restrict L, const double* __restrict inv_diag,
                                int n, int ld, double* __restrict x) {
  for (int j = n - 1; j >= 0; --j) {
    const double* cj = L + j * ld;
    double acc = x[j];
    for (int i = j + 1; i < n; ++i) acc -= cj[i] * x[i];
    x[j] = acc * inv_diag[j];
  }
}

// α ← min(α, −t/Δt) where Δt < 0 (the longest step keeping t + αΔt >= 0).
inline void LimitStep(double t, double dt, double* alpha) {
  if (dt < 0) *alpha = std::min(*alpha, -t / dt);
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

// y[0:m] += A[0:m, 0:n] x: A column-major with leading dimension lda, x with stride incx.
// M, N: compile-time m, n or Eigen::Dynamic; with a fixed M, y is accumulated in
// registers (axpy form: no floating-point reductions, which would not vectorise).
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

// Element-wise loops of the iteration, on restrict pointers so that they vectorise.
inline void Axpy(int n, double alpha, const double* __restrict dx, double* __restrict x) {
  for (int i = 0; i < n; ++i) x[i] += alpha * dx[i];
}
// Calls f(b, e) for the row ranges of stage s that the iteration visits, [0, r1) and
// [r2, nr) (the state-bound rows between are skipped when the stage has none).
template <typename Stage, typename F>
void ForRowRanges(const Stage& s, F&& f) {
  f(0, s.r1);
  f(s.r2, s.nr);
}

}  // namespace
}  // namespace riccati_kernels

using namespace riccati_kernels;  // NOLINT: a private header, included by the solver only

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

}  // namespace quadmpc::qp
