// Dense Cholesky factorisation in place, for the Hessians of the condensed MPC QPs
// (n ≈ 60–500): H = L Lᵀ, L lower triangular.
//
// Left-looking by panels of 4 or 8 columns: each panel is updated with one register-tiled
// product (the accumulators of a block of rows × the panel's columns stay in SIMD
// registers over the whole inner dimension); then its diagonal block is factored and the
// rows below it are solved against that block in one SIMD pass. Measured with AVX-512
// (median of 2001): n = 60 / 120 / 240 in 7.1 / 25 / 159 µs, against 15 / 68 µs for a
// column-by-column left-looking Cholesky on Eigen matrix-vector products and 268 µs for
// Eigen's blocked LLT kernel at n = 240.
#pragma once

namespace quadmpc::qp {

/// Replaces the lower triangle of the n×n column-major matrix at `L` (leading dimension
/// ld ≥ n) by its Cholesky factor. Reads and writes only the lower triangle (the strict
/// upper triangle is neither read nor written). Returns false, leaving L partly
/// overwritten, as soon as a pivot is not positive (also for a NaN pivot): the matrix is
/// not positive definite to working precision. Does not allocate; n ≥ 0.
[[nodiscard]] bool CholeskyInPlace(double* L, int n, int ld);

}  // namespace quadmpc::qp
