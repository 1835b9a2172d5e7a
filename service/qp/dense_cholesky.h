// Dense Cholesky factorisation in place, for the Hessians of the condensed MPC QPs
// (n ≈ 60–500): H = L Lᵀ, L lower triangular.
//
// Left-looking by panels of a few columns: each panel is updated with one register-tiled
// product (the accumulators of a block of rows × the panel's columns stay in SIMD
// registers over the whole inner dimension), then factored column by column. On the
// condensed trot QP it takes about half the time of a column-by-column left-looking
// Cholesky (Eigen matrix-vector products) at n = 60–120 and about 0.75 of Eigen's blocked
// LLT kernel at n = 240.
#pragma once

namespace quadmpc::qp {

/// Replaces the lower triangle of the n×n column-major matrix at `L` (leading dimension
/// ld ≥ n) by its Cholesky factor. Reads and writes only the lower triangle (the strict
/// upper triangle is neither read nor written). Returns false, leaving L partly
/// overwritten, as soon as a pivot is not positive (also for a NaN pivot): the matrix is
/// not positive definite to working precision. Does not allocate; n ≥ 0.
[[nodiscard]] bool CholeskyInPlace(double* L, int n, int ld);

}  // namespace quadmpc::qp
