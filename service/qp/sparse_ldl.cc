#include "service/qp/sparse_ldl.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <Eigen/OrderingMethods>

namespace quadmpc::qp {

void SparseLdl::Setup(const Eigen::SparseMatrix<double>& K_upper) {
  if (K_upper.rows() != K_upper.cols()) {
    throw std::invalid_argument("SparseLdl: matrix is " + std::to_string(K_upper.rows()) + "x" +
                                std::to_string(K_upper.cols()) + ", expected square");
  }
  if (!K_upper.isCompressed()) {
    throw std::invalid_argument("SparseLdl: matrix must be compressed (makeCompressed())");
  }
  n_ = static_cast<int>(K_upper.rows());
  const int nnz = static_cast<int>(K_upper.nonZeros());
  const int* outer = K_upper.outerIndexPtr();
  const int* inner = K_upper.innerIndexPtr();
  std::vector<char> has_diag(n_, 0);
  for (int j = 0; j < n_; ++j) {
    for (int p = outer[j]; p < outer[j + 1]; ++p) {
      if (inner[p] > j) {
        throw std::invalid_argument("SparseLdl: entry below the diagonal at (" +
                                    std::to_string(inner[p]) + ", " + std::to_string(j) + ")");
      }
      if (inner[p] == j) has_diag[j] = 1;
    }
  }
  for (int j = 0; j < n_; ++j) {
    if (!has_diag[j]) {
      throw std::invalid_argument("SparseLdl: diagonal entry " + std::to_string(j) + " missing");
    }
  }

  // Fill-reducing ordering on the symmetric pattern.
  Eigen::SparseMatrix<double> pattern = K_upper;
  for (int p = 0; p < nnz; ++p) pattern.valuePtr()[p] = 1.0;
  Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> amd_perm;
  Eigen::AMDOrdering<int> amd;
  amd(pattern.selfadjointView<Eigen::Upper>(), amd_perm);
  perm_.assign(amd_perm.indices().data(), amd_perm.indices().data() + n_);
  std::vector<int> pinv(n_);
  for (int k = 0; k < n_; ++k) pinv[perm_[k]] = k;

  // Permuted upper triangle: entry (i, j) of K goes to (min, max) of (pinv i, pinv j).
  c_outer_.assign(n_ + 1, 0);
  for (int j = 0; j < n_; ++j) {
    for (int p = outer[j]; p < outer[j + 1]; ++p) {
      const int col = std::max(pinv[inner[p]], pinv[j]);
      ++c_outer_[col + 1];
    }
  }
  for (int j = 0; j < n_; ++j) c_outer_[j + 1] += c_outer_[j];
  c_inner_.assign(nnz, 0);
  c_values_.assign(nnz, 0.0);
  k_to_c_.assign(nnz, 0);
  std::vector<int> fill(c_outer_.begin(), c_outer_.end() - 1);
  for (int j = 0; j < n_; ++j) {
    for (int p = outer[j]; p < outer[j + 1]; ++p) {
      const int a = pinv[inner[p]], b = pinv[j];
      const int col = std::max(a, b);
      const int pos = fill[col]++;
      c_inner_[pos] = std::min(a, b);
      k_to_c_[p] = pos;
    }
  }
  k_values_.assign(K_upper.valuePtr(), K_upper.valuePtr() + nnz);

  // Elimination tree and column counts of L (QDLDL_etree).
  etree_.assign(n_, -1);
  l_nnz_col_.assign(n_, 0);
  std::vector<int> work(n_, 0);
  for (int j = 0; j < n_; ++j) {
    work[j] = j;
    for (int p = c_outer_[j]; p < c_outer_[j + 1]; ++p) {
      int i = c_inner_[p];
      while (work[i] != j) {
        if (etree_[i] == -1) etree_[i] = j;
        ++l_nnz_col_[i];
        work[i] = j;
        i = etree_[i];
      }
    }
  }
  l_outer_.assign(n_ + 1, 0);
  for (int i = 0; i < n_; ++i) l_outer_[i + 1] = l_outer_[i] + l_nnz_col_[i];
  l_index_.assign(l_outer_[n_], 0);
  l_values_.assign(l_outer_[n_], 0.0);
  d_.assign(n_, 0.0);
  d_inv_.assign(n_, 0.0);
  y_index_.assign(n_, 0);
  elim_buffer_.assign(n_, 0);
  next_space_.assign(n_, 0);
  y_marker_.assign(n_, 0);
  y_values_.assign(n_, 0.0);
  work_.assign(n_, 0.0);
  num_positive_ = 0;
}

bool SparseLdl::Factor() {
  const int nnz = static_cast<int>(k_values_.size());
  for (int p = 0; p < nnz; ++p) c_values_[k_to_c_[p]] = k_values_[p];
  num_positive_ = 0;
  for (int i = 0; i < n_; ++i) {
    y_marker_[i] = 0;
    y_values_[i] = 0.0;
    d_[i] = 0.0;
    next_space_[i] = l_outer_[i];
  }
  // Up-looking factorisation (QDLDL_factor): row k of L from the k-th column of C.
  for (int k = 0; k < n_; ++k) {
    int nnz_y = 0;
    for (int p = c_outer_[k]; p < c_outer_[k + 1]; ++p) {
      const int b = c_inner_[p];
      if (b == k) {
        d_[k] += c_values_[p];
        continue;
      }
      y_values_[b] += c_values_[p];
      if (!y_marker_[b]) {
        y_marker_[b] = 1;
        elim_buffer_[0] = b;
        int count = 1;
        int next = etree_[b];
        while (next != -1 && next < k) {
          if (y_marker_[next]) break;
          y_marker_[next] = 1;
          elim_buffer_[count++] = next;
          next = etree_[next];
        }
        while (count) y_index_[nnz_y++] = elim_buffer_[--count];
      }
    }
    for (int i = nnz_y - 1; i >= 0; --i) {
      const int c = y_index_[i];
      const int space = next_space_[c];
      const double yc = y_values_[c];
      for (int j = l_outer_[c]; j < space; ++j) y_values_[l_index_[j]] -= l_values_[j] * yc;
      l_index_[space] = k;
      l_values_[space] = yc * d_inv_[c];
      d_[k] -= yc * l_values_[space];
      ++next_space_[c];
      y_values_[c] = 0.0;
      y_marker_[c] = 0;
    }
    if (d_[k] == 0.0 || !std::isfinite(d_[k])) return false;
    if (d_[k] > 0) ++num_positive_;
    d_inv_[k] = 1.0 / d_[k];
  }
  return true;
}

void SparseLdl::Solve(Eigen::Ref<Eigen::VectorXd> b) {
  // Raw restrict pointers: the factor's values, its indices and the work vector do not
  // alias, so the compiler need not reload x[i] after every scattered update.
  double* __restrict x = work_.data();
  const int* __restrict perm = perm_.data();
  const int* __restrict outer = l_outer_.data();
  const int* __restrict index = l_index_.data();
  const double* __restrict value = l_values_.data();
  const double* __restrict d_inv = d_inv_.data();
  double* __restrict bp = b.data();
  const int n = n_;
  for (int k = 0; k < n; ++k) x[k] = bp[perm[k]];
  for (int i = 0; i < n; ++i) {
    const double xi = x[i];
    if (xi == 0.0) continue;  // sparse right-hand sides (polishing, unit vectors)
    for (int j = outer[i]; j < outer[i + 1]; ++j) x[index[j]] -= value[j] * xi;
  }
  for (int i = 0; i < n; ++i) x[i] *= d_inv[i];
  for (int i = n - 1; i >= 0; --i) {
    double xi = x[i];
    for (int j = outer[i]; j < outer[i + 1]; ++j) xi -= value[j] * x[index[j]];
    x[i] = xi;
  }
  for (int k = 0; k < n; ++k) bp[perm[k]] = x[k];
}

}  // namespace quadmpc::qp
