// Sparse LDLᵀ factorisation of a symmetric quasi-definite matrix (the KKT
// matrices of the sparse QP solvers), in the manner of QDLDL: a fill-reducing ordering
// (AMD, from Eigen's OrderingMethods) and the elimination tree are computed once in
// Setup(), which also sizes every array of the numeric factor; Factor() and Solve() then
// run in that storage and never allocate.
//
//   P K Pᵀ = L D Lᵀ,  L unit lower triangular (stored strictly lower, CSC), D diagonal.
//
// K is given as its upper triangle (row <= col) in CSC form with every diagonal entry
// present. Values are supplied in the storage order of the pattern given to Setup(), so a
// caller updating K (e.g. the ADMM's ρ) writes into values() and calls Factor().
// Not thread-safe; one instance per solver.
#pragma once

#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCore>

namespace quadmpc::qp {

class SparseLdl {
 public:
  /// Analyses the pattern of `K_upper` (n×n, upper triangle, compressed, all diagonal
  /// entries present) and copies its values. Throws std::invalid_argument if the pattern
  /// is not square/upper/with a full diagonal. Allocates.
  void Setup(const Eigen::SparseMatrix<double>& K_upper);

  /// Values of K in the storage order of the matrix given to Setup(); write and Factor().
  double* values() { return k_values_.data(); }
  int num_values() const { return static_cast<int>(k_values_.size()); }

  /// Numeric factorisation of the current values. Returns false if a pivot is zero or
  /// non-finite. Allocation-free.
  [[nodiscard]] bool Factor();

  /// Number of positive entries of D after the last Factor() (n for a quasi-definite
  /// [n-block positive; m-block negative] matrix equals the size of the positive block).
  int num_positive_pivots() const { return num_positive_; }

  /// Solves K x = b in place (b overwritten by x, size n). Allocation-free.
  void Solve(Eigen::Ref<Eigen::VectorXd> b);

  int size() const { return n_; }
  int factor_nonzeros() const { return static_cast<int>(l_index_.size()); }

 private:
  int n_ = 0;
  std::vector<int> perm_;    // perm_[new] = old.
  std::vector<int> k_to_c_;  // K storage position -> position in permuted upper CSC C.
  std::vector<double> k_values_;
  // Permuted upper triangle C = P K Pᵀ (CSC).
  std::vector<int> c_outer_, c_inner_;
  std::vector<double> c_values_;
  // Elimination tree and factor.
  std::vector<int> etree_, l_nnz_col_, l_outer_, l_index_;
  std::vector<double> l_values_, d_, d_inv_;
  // Work arrays.
  std::vector<int> y_index_, elim_buffer_, next_space_;
  std::vector<char> y_marker_;
  std::vector<double> y_values_, work_;
  int num_positive_ = 0;
};

}  // namespace quadmpc::qp
