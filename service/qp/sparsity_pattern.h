// Reuse of a sparsity pattern from one solve to the next: the MPC's matrices keep their
// nonzero positions from tick to tick while their values change, so a solver that
// compressed a matrix once need only gather the values again.
#pragma once

#include <cstddef>

namespace quadmpc::qp {

/// True if the `size` entries at `a` have exactly the nonzeros at the positions
/// pos[0 : nnz) (as many nonzeros as that, and every one of these positions nonzero;
/// NaN and ±inf count as nonzero, −0.0 as zero); then val[k] = a[pos[k]]. False when
/// nnz < 0 (no pattern) or the pattern differs; val may then hold a mix of old and new
/// values. One vectorised counting pass over a, then nnz gathers. Does not allocate.
inline bool GatherIfSamePattern(const double* a, std::ptrdiff_t size, const int* pos, int nnz,
                                double* val) {
  if (nnz < 0) return false;
  int count = 0;
  for (std::ptrdiff_t i = 0; i < size; ++i) count += a[i] != 0.0;
  if (count != nnz) return false;
  int still = 0;
  for (int k = 0; k < nnz; ++k) {
    val[k] = a[pos[k]];
    still += val[k] != 0.0;
  }
  return still == nnz;
}

}  // namespace quadmpc::qp
