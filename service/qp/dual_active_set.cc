#include "service/qp/dual_active_set.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "service/qp/dense_cholesky.h"
#include "service/qp/sparsity_pattern.h"

namespace quadmpc::qp {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

using MatrixMap = Eigen::Map<Eigen::MatrixXd>;
using ConstMatrixMap = Eigen::Map<const Eigen::MatrixXd>;
using VectorMap = Eigen::Map<Eigen::VectorXd>;

std::string Join(const std::vector<std::string>& messages) {
  std::string all;
  for (const auto& m : messages) {
    if (!all.empty()) all += "; ";
    all += m;
  }
  return all;
}

std::string Describe(double value) {
  std::ostringstream s;
  s << value;
  return s.str();
}

void ThrowIfInvalid(const DualActiveSetSettings& settings) {
  const std::vector<std::string> messages = settings.Validate();
  if (!messages.empty()) throw std::invalid_argument("DualActiveSetSettings: " + Join(messages));
}

using StridedMap = Eigen::Map<Eigen::MatrixXd, 0, Eigen::OuterStride<>>;
using ConstStridedMap = Eigen::Map<const Eigen::MatrixXd, 0, Eigen::OuterStride<>>;

// Solves L v = v in place for lower-triangular L (n×n, column-major, leading dimension
// n), knowing v[0:start) == 0 (so only the trailing block takes part).
void ForwardSubstitute(const double* L, int n, int start, double* v) {
  const int size = n - start;
  if (size <= 0) return;
  const ConstStridedMap block(L + static_cast<std::ptrdiff_t>(start) * n + start, size, size,
                              Eigen::OuterStride<>(n));
  VectorMap tail(v + start, size);
  block.triangularView<Eigen::Lower>().solveInPlace(tail);
}

// Solves Lᵀ x = x in place, given U = Lᵀ (upper triangular, column-major, leading
// dimension n): column-oriented back substitution (axpy steps), measured 1.5x faster than
// the dot-product substitution with L's transposed view at n = 60–240.
void BackSubstituteTransposed(const double* U, int n, double* x) {
  const ConstMatrixMap Umap(U, n, n);
  VectorMap vec(x, n);
  Umap.triangularView<Eigen::Upper>().solveInPlace(vec);
}

// U = Lᵀ: the upper triangle of U (n×n, leading dimension n) from the lower one of L,
// by 8×8 tiles (a plain loop stores to a new cache line per entry).
void TransposeFactor(const double* L, int n, double* U) {
  constexpr int kTile = 8;
  for (int j0 = 0; j0 < n; j0 += kTile) {
    const int j1 = std::min(n, j0 + kTile);
    for (int i0 = j0; i0 < n; i0 += kTile) {
      const int i1 = std::min(n, i0 + kTile);
      if (i0 > j0 && i1 - i0 == kTile && j1 - j0 == kTile) {  // a full tile below the diagonal
        for (int i = 0; i < kTile; ++i) {
          double* row = U + static_cast<std::ptrdiff_t>(i0 + i) * n + j0;
          const double* column = L + static_cast<std::ptrdiff_t>(j0) * n + i0 + i;
          for (int j = 0; j < kTile; ++j) row[j] = column[static_cast<std::ptrdiff_t>(j) * n];
        }
        continue;
      }
      for (int i = i0; i < i1; ++i) {
        double* row = U + static_cast<std::ptrdiff_t>(i) * n;
        for (int j = j0; j < std::min(j1, i + 1); ++j)
          row[j] = L[static_cast<std::ptrdiff_t>(j) * n + i];
      }
    }
  }
}

// Solves Rᵀ u = u in place, R upper triangular (q×q, leading dimension ld).
void ForwardSubstituteUpperTransposed(const double* R, int ld, int q, double* u) {
  if (q == 0) return;
  const ConstStridedMap Rmap(R, q, q, Eigen::OuterStride<>(ld));
  VectorMap vec(u, q);
  Rmap.triangularView<Eigen::Upper>().transpose().solveInPlace(vec);
}

// Solves R w = w in place (R upper triangular, leading dimension ld).
void BackSubstituteUpper(const double* R, int ld, int q, double* w) {
  if (q == 0) return;
  const ConstStridedMap Rmap(R, q, q, Eigen::OuterStride<>(ld));
  VectorMap vec(w, q);
  Rmap.triangularView<Eigen::Upper>().solveInPlace(vec);
}

bool IsFiniteBound(double b) { return std::abs(b) < kInf; }

// SIMD zero tests in CompressRows(): blocks of 4 packets of rows, then single packets.
using Packet = Eigen::internal::packet_traits<double>::type;
constexpr int kPacketSize = Eigen::internal::packet_traits<double>::size;

// True when every bit of p is 0 (all entries +0.0): one test instruction with AVX-512 or
// AVX (a horizontal sum costs several times more and was the hot spot of CompressRows).
bool AllBitsZero(const Packet& p) {
#if defined(EIGEN_VECTORIZE_AVX512)
  const __m512i bits = _mm512_castpd_si512(p);
  return _mm512_test_epi64_mask(bits, bits) == 0;
#elif defined(EIGEN_VECTORIZE_AVX)
  const __m256i bits = _mm256_castpd_si256(p);
  return _mm256_testz_si256(bits, bits) != 0;
#else  // |OR of the bit patterns| sums to 0 only if they are all ±0.0 (NaN ≠ 0)
  return Eigen::internal::predux(Eigen::internal::pabs(p)) == 0.0;
#endif
}

// False when the bits of a[0 : kPackets·kPacketSize) are all zero; true otherwise (then an
// entry is nonzero, −0.0, NaN or ±inf, and the entries are looked at one by one).
template <int kPackets>
bool MayHoldNonzero(const double* a) {
  using namespace Eigen::internal;
  Packet bits = ploadu<Packet>(a);
  for (int k = 1; k < kPackets; ++k) bits = por(bits, ploadu<Packet>(a + k * kPacketSize));
  return !AllBitsZero(bits);
}

}  // namespace

std::vector<std::string> DualActiveSetSettings::Validate() const {
  std::vector<std::string> messages;
  if (!(common.eps_abs > 0.0) || !std::isfinite(common.eps_abs)) {
    messages.push_back("common.eps_abs must be finite and > 0, got " + Describe(common.eps_abs));
  }
  if (!(common.eps_rel >= 0.0) || !std::isfinite(common.eps_rel)) {
    messages.push_back("common.eps_rel must be finite and >= 0, got " + Describe(common.eps_rel));
  }
  if (common.max_iterations < 1) {
    messages.push_back("common.max_iterations must be >= 1, got " +
                       std::to_string(common.max_iterations));
  }
  if (!(dependency_tolerance > 0.0 && dependency_tolerance <= 1e-3)) {
    messages.push_back("dependency_tolerance must be in (0, 1e-3], got " +
                       Describe(dependency_tolerance));
  }
  if (!(hessian_regularization >= 0.0) || !std::isfinite(hessian_regularization)) {
    messages.push_back("hessian_regularization must be finite and >= 0, got " +
                       Describe(hessian_regularization));
  }
  if (!(min_pivot >= 0.0 && min_pivot <= 1e-3)) {
    messages.push_back("min_pivot must be in [0, 1e-3], got " + Describe(min_pivot));
  }
  return messages;
}

DualActiveSetSolver::DualActiveSetSolver(const DualActiveSetSettings& settings)
    : settings_(settings) {
  ThrowIfInvalid(settings_);
}

void DualActiveSetSolver::set_settings(const DualActiveSetSettings& settings) {
  ThrowIfInvalid(settings);
  settings_ = settings;
}

void DualActiveSetSolver::Setup(int max_variables, int max_constraints) {
  if (max_variables < 1) {
    throw std::invalid_argument("DualActiveSetSolver::Setup: max_variables must be >= 1, got " +
                                std::to_string(max_variables));
  }
  if (max_constraints < 0) {
    throw std::invalid_argument("DualActiveSetSolver::Setup: max_constraints must be >= 0, got " +
                                std::to_string(max_constraints));
  }
  max_n_ = max_variables;
  max_m_ = max_constraints;
  const std::size_t n = static_cast<std::size_t>(max_n_);
  const std::size_t nc = n + static_cast<std::size_t>(max_m_);
  l_.setZero(static_cast<Eigen::Index>(n * n));
  lt_.setZero(static_cast<Eigen::Index>(n * n));
  // Compressed A holds up to a quarter of the entries; a denser A uses dense products.
  nnz_capacity_ = static_cast<int>(n * static_cast<std::size_t>(max_m_) / 4);
  a_col_start_.assign(n + 1, 0);
  a_row_.assign(static_cast<std::size_t>(nnz_capacity_), 0);
  a_value_.setZero(nnz_capacity_);
  row_start_.assign(static_cast<std::size_t>(max_m_) + 1, 0);
  row_fill_.assign(static_cast<std::size_t>(max_m_), 0);
  row_col_.assign(static_cast<std::size_t>(nnz_capacity_), 0);
  row_value_.setZero(nnz_capacity_);
  row_pos_.assign(static_cast<std::size_t>(nnz_capacity_), 0);
  pattern_nnz_ = -1;
  inv_norm_.setOnes(static_cast<Eigen::Index>(nc));
  lower_.setZero(static_cast<Eigen::Index>(nc));
  upper_.setZero(static_cast<Eigen::Index>(nc));
  slot_constraint_.assign(n, -1);
  slot_side_.assign(n, ConstraintState::kInactive);
  w_.setZero(max_n_);
  v_.setZero(static_cast<Eigen::Index>(n * n));
  r_.setZero(static_cast<Eigen::Index>(n * n));
  state_.assign(nc, ConstraintState::kInactive);
  x_unconstrained_.setZero(max_n_);
  x_.setZero(max_n_);
  s_.setZero(static_cast<Eigen::Index>(nc));
  dx_.setZero(max_n_);
  ds_.setZero(max_m_);
  vp_.setZero(max_n_);
  xi_.setZero(max_n_);
  u_.setZero(max_n_);
  dw_.setZero(max_n_);
  rhs_.setZero(max_n_);
  y_.setZero(max_m_);
  z_.setZero(max_n_);
  working_set_.clear();
  working_set_.reserve(nc);
  num_active_ = 0;
  have_working_set_ = false;
  n_ = m_ = q_ = 0;
  info_ = SolveInfo{};
}

void DualActiveSetSolver::SetWorkingSet(const std::vector<ConstraintState>& working_set) {
  if (working_set.size() > static_cast<std::size_t>(max_n_ + max_m_)) {
    throw std::invalid_argument(
        "DualActiveSetSolver::SetWorkingSet: size " + std::to_string(working_set.size()) +
        " exceeds max_variables + max_constraints = " + std::to_string(max_n_ + max_m_));
  }
  working_set_.assign(working_set.begin(), working_set.end());  // within capacity
  num_active_ =
      static_cast<int>(std::count_if(working_set_.begin(), working_set_.end(),
                                     [](auto s) { return s != ConstraintState::kInactive; }));
  have_working_set_ = true;
}

void DualActiveSetSolver::ClearWorkingSet() {
  working_set_.clear();
  num_active_ = 0;
  have_working_set_ = false;
}

double DualActiveSetSolver::BoundOf(int constraint, ConstraintState side) const {
  return side == ConstraintState::kUpper ? upper_[constraint] : lower_[constraint];
}

int DualActiveSetSolver::ComputeScaledNormal(int constraint, double* v) const {
  const int n = n_;
  VectorMap vec(v, n);
  int start = 0;
  if (constraint < n) {
    vec.setZero();
    v[constraint] = 1.0;
    start = constraint;
  } else if (dense_rows_) {
    vec = qp_->A.row(constraint - n).transpose();
    while (start < n && v[start] == 0.0) ++start;
  } else {
    const int i = constraint - n;
    vec.setZero();
    for (int k = row_start_[i]; k < row_start_[i + 1]; ++k) v[row_col_[k]] = row_value_[k];
    start = row_start_[i] < row_start_[i + 1] ? row_col_[row_start_[i]] : n;
  }
  ForwardSubstitute(l_.data(), n, start, v);
  return start;
}

double DualActiveSetSolver::ProjectOnWorkingSet(const double* v, int start, double* norm2) {
  const int n = n_;
  const int size = n - start;  // v[0 : start) == 0
  const Eigen::Map<const Eigen::VectorXd> vec(v + start, size);
  *norm2 = vec.squaredNorm();
  if (q_ == 0) return *norm2;
  const ConstStridedMap V(v_.data() + start, size, q_, Eigen::OuterStride<>(n));
  u_.head(q_).noalias() = V.transpose() * vec;
  ForwardSubstituteUpperTransposed(r_.data(), n, q_, u_.data());
  return *norm2 - u_.head(q_).squaredNorm();
}

void DualActiveSetSolver::AppendToWorkingSet(int constraint, ConstraintState side,
                                             double multiplier, double schur) {
  const int n = n_;
  const int k = q_;
  double* column = r_.data() + static_cast<std::ptrdiff_t>(k) * n;
  for (int i = 0; i < k; ++i) column[i] = u_[i];
  column[k] = std::sqrt(schur);
  VectorMap(v_.data() + static_cast<std::ptrdiff_t>(k) * n, n) = vp_.head(n);
  slot_constraint_[k] = constraint;
  slot_side_[k] = side;
  w_[k] = multiplier;
  state_[constraint] = side;
  ++q_;
}

void DualActiveSetSolver::DropFromWorkingSet(int slot) {
  const int n = n_;
  state_[slot_constraint_[slot]] = ConstraintState::kInactive;
  double* R = r_.data();
  // Shift slots, V columns and R columns left by one.
  for (int j = slot; j + 1 < q_; ++j) {
    slot_constraint_[j] = slot_constraint_[j + 1];
    slot_side_[j] = slot_side_[j + 1];
    w_[j] = w_[j + 1];
    std::copy_n(v_.data() + static_cast<std::ptrdiff_t>(j + 1) * n, n,
                v_.data() + static_cast<std::ptrdiff_t>(j) * n);
    std::copy_n(R + static_cast<std::ptrdiff_t>(j + 1) * n, j + 2,
                R + static_cast<std::ptrdiff_t>(j) * n);
  }
  const int cols = q_ - 1;
  // R is now upper Hessenberg in columns slot..cols-1; rotate rows (j, j+1) to zero the
  // subdiagonal. Rotations keep RᵀR = M_WW of the remaining slots.
  for (int j = slot; j < cols; ++j) {
    double* cj = R + static_cast<std::ptrdiff_t>(j) * n;
    const double a = cj[j];
    const double b = cj[j + 1];
    const double rr = std::sqrt(a * a + b * b);  // entries of R are moderate: no hypot
    const double c = a / rr;
    const double s = b / rr;
    cj[j] = rr;
    cj[j + 1] = 0.0;
    for (int l = j + 1; l < cols; ++l) {
      double* cl = R + static_cast<std::ptrdiff_t>(l) * n;
      const double top = cl[j];
      const double bottom = cl[j + 1];
      cl[j] = c * top + s * bottom;
      cl[j + 1] = -s * top + c * bottom;
    }
  }
  q_ = cols;
}

void DualActiveSetSolver::RecomputeFromWorkingSet() {
  const int n = n_;
  if (q_ == 0) {
    x_.head(n) = x_unconstrained_.head(n);
    return;
  }
  // rhs_k = c_kᵀ x_u − b_k.
  for (int k = 0; k < q_; ++k) {
    const int c = slot_constraint_[k];
    const double value = c < n ? x_unconstrained_[c] : RowDot(c - n, x_unconstrained_.data());
    rhs_[k] = value - BoundOf(c, slot_side_[k]);
  }
  const ConstMatrixMap V(v_.data(), n, q_);
  w_.head(q_) = rhs_.head(q_);
  ForwardSubstituteUpperTransposed(r_.data(), n, q_, w_.data());
  BackSubstituteUpper(r_.data(), n, q_, w_.data());
  // One refinement step against M_WW = V_WᵀV_W itself.
  xi_.head(n).noalias() = V * w_.head(q_);
  dw_.head(q_) = rhs_.head(q_);
  dw_.head(q_).noalias() -= V.transpose() * xi_.head(n);
  ForwardSubstituteUpperTransposed(r_.data(), n, q_, dw_.data());
  BackSubstituteUpper(r_.data(), n, q_, dw_.data());
  w_.head(q_) += dw_.head(q_);
  // x = x_u − L⁻ᵀ V_W w.
  xi_.head(n).noalias() = V * w_.head(q_);
  BackSubstituteTransposed(lt_.data(), n, xi_.data());
  x_.head(n) = x_unconstrained_.head(n) - xi_.head(n);
  // Active bounds hold exactly (x_u − correction can lose digits when x_u is large).
  for (int k = 0; k < q_; ++k) {
    const int c = slot_constraint_[k];
    if (c < n) x_[c] = BoundOf(c, slot_side_[k]);
  }
}

void DualActiveSetSolver::ComputeConstraintValues() {
  const int n = n_;
  s_.head(n) = x_.head(n);
  MultiplyRows(x_.data(), s_.data() + n);
}

double DualActiveSetSolver::RowDot(int row, const double* x) const {
  if (dense_rows_) return qp_->A.row(row).dot(Eigen::Map<const Eigen::VectorXd>(x, n_));
  double sum = 0.0;
  for (int k = row_start_[row]; k < row_start_[row + 1]; ++k) sum += row_value_[k] * x[row_col_[k]];
  return sum;
}

void DualActiveSetSolver::MultiplyRows(const double* x, double* out) const {
  const int n = n_;
  const int m = m_;
  if (m == 0) return;
  if (dense_rows_) {
    VectorMap(out, m).noalias() = qp_->A * Eigen::Map<const Eigen::VectorXd>(x, n);
    return;
  }
  for (int i = 0; i < m; ++i) {
    double sum = 0.0;
    for (int k = row_start_[i]; k < row_start_[i + 1]; ++k) sum += row_value_[k] * x[row_col_[k]];
    out[i] = sum;
  }
}

bool DualActiveSetSolver::CompressRows() {
  const DenseQp& qp = *qp_;
  const int n = n_;
  const int m = m_;
  double* norm2 = inv_norm_.data() + n;
  int* count = row_fill_.data();
  // The previous pattern still holding (the MPC's A keeps it from tick to tick), only the
  // values are gathered.
  if (pattern_m_ == m && pattern_n_ == n &&
      GatherIfSamePattern(qp.A.data(), static_cast<std::ptrdiff_t>(m) * n, row_pos_.data(),
                          pattern_nnz_, row_value_.data())) {
    for (int i = 0; i < m; ++i) {  // ascending columns, as the column pass adds them
      double sum = 0.0;
      for (int k = row_start_[i]; k < row_start_[i + 1]; ++k) sum += row_value_[k] * row_value_[k];
      norm2[i] = sum > 0.0 ? 1.0 / std::sqrt(sum) : 1.0;
    }
    return AllFinite(row_value_.head(pattern_nnz_));
  }
  pattern_nnz_ = -1;
  // By columns first (one contiguous pass over A), with the squared row norms and the
  // nonzeros per row; the entries go to scratch (a_row_, a_value_) in column order.
  std::fill_n(norm2, m, 0.0);
  std::fill_n(count, m, 0);
  int nnz = 0;
  // Stops compressing (dense products) once a quarter of the entries are nonzero.
  const int capacity =
      std::min(nnz_capacity_, static_cast<int>(static_cast<std::int64_t>(m) * n / 4));
  dense_rows_ = false;
  bool finite = true;
  for (int j = 0; j < n && !dense_rows_; ++j) {
    a_col_start_[j] = nnz;
    const double* column = qp.A.data() + static_cast<std::ptrdiff_t>(j) * m;
    auto keep = [&](int row) {
      const double a = column[row];
      if (a == 0.0) return;
      if (nnz == capacity) {
        dense_rows_ = true;
        return;
      }
      finite = finite && std::isfinite(a);
      a_row_[nnz] = row;
      a_value_[nnz] = a;
      norm2[row] += a * a;
      ++count[row];
      ++nnz;
    };
    int i = 0;
    // Condensed MPC rows are very sparse: skip blocks of rows whose bits are all zero,
    // tested with SIMD (NaN and ±inf have nonzero bits, so those entries are looked at).
    constexpr int kBlock = 4 * kPacketSize;
    for (; i + kBlock <= m; i += kBlock) {
      if (!MayHoldNonzero<4>(column + i)) continue;
      for (int b = i; b < i + kBlock; b += kPacketSize) {
        if (!MayHoldNonzero<1>(column + b)) continue;
        for (int t = b; t < b + kPacketSize; ++t) keep(t);
      }
    }
    for (; i + kPacketSize <= m; i += kPacketSize) {
      if (!MayHoldNonzero<1>(column + i)) continue;
      for (int t = i; t < i + kPacketSize; ++t) keep(t);
    }
    for (; i < m; ++i) keep(i);
  }
  if (dense_rows_) {  // fairly dense A: Eigen's matrix-vector products beat index loops
    finite = AllFinite(qp.A);
    for (int i = 0; i < m; ++i) norm2[i] = qp.A.row(i).squaredNorm();
  }
  for (int i = 0; i < m; ++i)
    norm2[i] = norm2[i] > 0.0 ? 1.0 / std::sqrt(norm2[i]) : 1.0;  // now 1/‖row‖
  if (dense_rows_ || !finite) return finite;
  a_col_start_[n] = nnz;
  // Then by rows (counting sort of the column-ordered entries: columns stay sorted).
  row_start_[0] = 0;
  for (int i = 0; i < m; ++i) {
    row_start_[i + 1] = row_start_[i] + count[i];
    count[i] = row_start_[i];  // fill position
  }
  for (int j = 0; j < n; ++j) {
    for (int k = a_col_start_[j]; k < a_col_start_[j + 1]; ++k) {
      const int slot = count[a_row_[k]]++;
      row_col_[slot] = j;
      row_value_[slot] = a_value_[k];
      row_pos_[slot] = a_row_[k] + j * m;
    }
  }
  pattern_nnz_ = nnz;
  pattern_m_ = m;
  pattern_n_ = n;
  return true;
}

void DualActiveSetSolver::WarmStart() {
  const int n = n_;
  const int total = n_ + m_;
  for (int i = 0; i < total && q_ < n; ++i) {
    const ConstraintState side = working_set_[i];
    if (side == ConstraintState::kInactive || !IsFiniteBound(BoundOf(i, side))) continue;
    const int start = ComputeScaledNormal(i, vp_.data());
    double norm2 = 0.0;
    const double schur = ProjectOnWorkingSet(vp_.data(), start, &norm2);
    if (!(schur > settings_.dependency_tolerance * norm2)) continue;
    AppendToWorkingSet(i, side, 0.0, schur);
  }
  RecomputeFromWorkingSet();
  // Drop wrong-signed multipliers (most wrong first) until the start is dual feasible.
  for (;;) {
    int worst = -1;
    double worst_value = 0.0;
    for (int k = 0; k < q_; ++k) {
      const int c = slot_constraint_[k];
      if (lower_[c] == upper_[c]) continue;  // equality: free sign
      const double signed_w = slot_side_[k] == ConstraintState::kUpper ? w_[k] : -w_[k];
      if (signed_w < worst_value) {
        worst_value = signed_w;
        worst = k;
      }
    }
    if (worst < 0) break;
    DropFromWorkingSet(worst);
    RecomputeFromWorkingSet();
  }
}

SolveStatus DualActiveSetSolver::Iterate(int* iterations) {
  const int n = n_;
  const int total = n_ + m_;
  const double eps_abs = settings_.common.eps_abs;
  const double eps_rel = settings_.common.eps_rel;
  const double dependency = settings_.dependency_tolerance;
  for (;;) {
    // Most violated constraint, violations scaled by the row norm.
    // Branch-free scan (the only branch, a new maximum, is rarely taken).
    int p = -1;
    double best = 0.0;
    for (int i = 0; i < total; ++i) {
      const double above = s_[i] - upper_[i];
      const double below = lower_[i] - s_[i];
      const bool upper_side = above > below;
      const double violation = upper_side ? above : below;
      const double bound = std::abs(upper_side ? upper_[i] : lower_[i]);
      const bool candidate =
          state_[i] == ConstraintState::kInactive && violation > eps_abs + eps_rel * bound;
      const double scaled = candidate ? violation * inv_norm_[i] : 0.0;
      if (scaled > best) {
        best = scaled;
        p = i;
      }
    }
    if (p < 0) return SolveStatus::kSolved;
    if (!std::isfinite(best)) return SolveStatus::kNonFiniteSolution;
    const ConstraintState side =
        s_[p] - upper_[p] > lower_[p] - s_[p] ? ConstraintState::kUpper : ConstraintState::kLower;

    const double sigma = side == ConstraintState::kUpper ? 1.0 : -1.0;
    const double bound = BoundOf(p, side);
    const int start = ComputeScaledNormal(p, vp_.data());
    double wp = 0.0;
    for (;;) {
      if (*iterations >= settings_.common.max_iterations) return SolveStatus::kMaxIterations;
      ++*iterations;
      double norm2 = 0.0;
      const double schur = ProjectOnWorkingSet(vp_.data(), start, &norm2);
      const bool dependent = !(schur > dependency * norm2);
      // Multiplier direction of the working set per unit increase of |w_p|: dw = −R⁻¹u.
      for (int k = 0; k < q_; ++k) dw_[k] = -u_[k];
      BackSubstituteUpper(r_.data(), n, q_, dw_.data());
      const double tau_full = dependent ? kInf : sigma * (s_[p] - bound) / schur;
      double tau_partial = kInf;
      int blocking = -1;
      for (int k = 0; k < q_; ++k) {
        const int c = slot_constraint_[k];
        if (lower_[c] == upper_[c]) continue;  // equality multipliers are free
        const double change = sigma * dw_[k];
        const double side_k = slot_side_[k] == ConstraintState::kUpper ? 1.0 : -1.0;
        if (side_k * change < 0.0) {
          const double t = std::max(0.0, -w_[k] / change);
          if (t < tau_partial) {
            tau_partial = t;
            blocking = k;
          }
        }
      }
      if (blocking < 0 && dependent) return SolveStatus::kPrimalInfeasible;
      const bool full_step = tau_full <= tau_partial;
      const double tau = full_step ? tau_full : tau_partial;
      if (!std::isfinite(tau)) return SolveStatus::kNonFiniteSolution;
      const double step = sigma * tau;
      if (!dependent && tau > 0.0) {
        // dx = −L⁻ᵀ(V_W dw + v_p); x += step·dx; s += step·C dx.
        xi_.head(n) = vp_.head(n);
        if (q_ > 0) xi_.head(n).noalias() += ConstMatrixMap(v_.data(), n, q_) * dw_.head(q_);
        BackSubstituteTransposed(lt_.data(), n, xi_.data());
        x_.head(n).noalias() -= step * xi_.head(n);
        s_.head(n).noalias() -= step * xi_.head(n);
        if (m_ > 0) {
          MultiplyRows(xi_.data(), ds_.data());
          s_.segment(n, m_).noalias() -= step * ds_.head(m_);
        }
      }
      if (q_ > 0) w_.head(q_).noalias() += step * dw_.head(q_);
      wp += step;
      if (full_step) {
        AppendToWorkingSet(p, side, wp, schur);
        s_[p] = bound;
        break;
      }
      DropFromWorkingSet(blocking);
    }
  }
}

SolveStatus DualActiveSetSolver::Finish(SolveStatus status, std::int64_t start_ticks) {
  info_.status = status;
  const auto now = std::chrono::steady_clock::now().time_since_epoch().count();
  info_.solve_time_s = static_cast<double>(now - start_ticks) *
                       std::chrono::steady_clock::period::num /
                       std::chrono::steady_clock::period::den;
  return status;
}

SolveStatus DualActiveSetSolver::Solve(const DenseQp& qp) {
  const std::int64_t start = std::chrono::steady_clock::now().time_since_epoch().count();
  info_ = SolveInfo{};
  qp_ = &qp;
  const int n = qp.num_variables();
  const int m = qp.num_constraints();
  if (max_n_ == 0 || n < 1 || n > max_n_ || m > max_m_) {
    n_ = m_ = 0;
    return Finish(SolveStatus::kInvalidInput, start);
  }
  // The checks of CheckDenseQp(), fused with the passes over H and A the solver makes
  // anyway (a separate pass costs as much as the copy for large problems).
  if (qp.H.rows() != n || qp.H.cols() != n || qp.lb.size() != n || qp.ub.size() != n ||
      qp.A.rows() != m || (m > 0 && qp.A.cols() != n) || qp.ubA.size() != m) {
    n_ = m_ = 0;
    return Finish(SolveStatus::kInvalidInput, start);
  }
  n_ = n;
  m_ = m;
  x_.head(n).setZero();
  y_.head(m).setZero();
  z_.head(n).setZero();
  bool finite = AllFinite(qp.g);
  bool ordered = true;
  for (int j = 0; j < n; ++j) {
    const double lo = qp.lb[j], hi = qp.ub[j];
    finite = finite && !std::isnan(lo) && !std::isnan(hi);
    ordered = ordered && lo <= hi && lo < kInfinity && hi > -kInfinity;
    lower_[j] = lo <= -kInfinity ? -kInf : lo;
    upper_[j] = hi >= kInfinity ? kInf : hi;
    inv_norm_[j] = 1.0;
  }
  for (int i = 0; i < m; ++i) {
    const double lo = qp.lbA[i], hi = qp.ubA[i];
    finite = finite && !std::isnan(lo) && !std::isnan(hi);
    ordered = ordered && lo <= hi && lo < kInfinity && hi > -kInfinity;
    lower_[n + i] = lo <= -kInfinity ? -kInf : lo;
    upper_[n + i] = hi >= kInfinity ? kInf : hi;
  }
  // All of H finite (one vectorised sum over the contiguous matrix: a sum per column paid
  // a horizontal reduction each), then its lower triangle into the factor's storage.
  finite = finite && AllFinite(qp.H);
  MatrixMap L(l_.data(), n, n);
  for (int j = 0; j < n; ++j) L.col(j).tail(n - j) = qp.H.col(j).tail(n - j);
  finite = CompressRows() && finite;
  if (!finite) return Finish(SolveStatus::kNonFiniteInput, start);
  if (!ordered) return Finish(SolveStatus::kInvalidInput, start);

  // Cholesky factor of H (+ regularisation) in place.
  if (settings_.hessian_regularization > 0.0) {
    L.diagonal().array() += settings_.hessian_regularization;
  }
  const double max_diagonal = L.diagonal().cwiseAbs().maxCoeff();
  if (!CholeskyInPlace(l_.data(), n, n)) return Finish(SolveStatus::kInvalidInput, start);
  if (L.diagonal().cwiseAbs2().minCoeff() <= settings_.min_pivot * max_diagonal) {
    return Finish(SolveStatus::kInvalidInput, start);
  }
  TransposeFactor(l_.data(), n, lt_.data());

  // Unconstrained minimiser x_u = −H⁻¹g.
  x_unconstrained_.head(n) = -qp.g;
  ForwardSubstitute(l_.data(), n, 0, x_unconstrained_.data());
  BackSubstituteTransposed(lt_.data(), n, x_unconstrained_.data());

  const int total = n + m;
  std::fill_n(state_.begin(), total, ConstraintState::kInactive);
  q_ = 0;
  int iterations = 0;
  if (settings_.common.warm_start && have_working_set_ &&
      working_set_.size() == static_cast<std::size_t>(total)) {
    WarmStart();
  } else {
    x_.head(n) = x_unconstrained_.head(n);
  }
  ComputeConstraintValues();

  SolveStatus status = Iterate(&iterations);
  info_.iterations = iterations;
  if (status == SolveStatus::kSolved || status == SolveStatus::kMaxIterations) {
    RecomputeFromWorkingSet();
  }
  for (int k = 0; k < q_; ++k) {
    const int c = slot_constraint_[k];
    if (c < n) {
      z_[c] = w_[k];
    } else {
      y_[c - n] = w_[k];
    }
  }
  if (!x_.head(n).allFinite() || !y_.head(m).allFinite() || !z_.head(n).allFinite()) {
    x_.head(n).setZero();
    y_.head(m).setZero();
    z_.head(n).setZero();
    have_working_set_ = false;
    return Finish(SolveStatus::kNonFiniteSolution, start);
  }

  // Residuals and objective at the returned point (A products through the compressed A).
  ComputeConstraintValues();
  double primal = 0.0;
  for (int i = 0; i < total; ++i) primal = std::max({primal, s_[i] - upper_[i], lower_[i] - s_[i]});
  xi_.head(n).noalias() = qp.H * x_.head(n);
  info_.objective = 0.5 * x_.head(n).dot(xi_.head(n)) + qp.g.dot(x_.head(n));
  dx_.head(n) = xi_.head(n) + qp.g + z_.head(n);
  if (dense_rows_) {
    dx_.head(n).noalias() += qp.A.transpose() * y_.head(m);
  } else {  // Aᵀy: y is nonzero on working rows only
    for (int k = 0; k < q_; ++k) {
      const int i = slot_constraint_[k] - n;
      if (i < 0) continue;
      for (int e = row_start_[i]; e < row_start_[i + 1]; ++e)
        dx_[row_col_[e]] += row_value_[e] * y_[i];
    }
  }
  info_.primal_residual = primal;
  info_.dual_residual = dx_.head(n).cwiseAbs().maxCoeff();

  if (IsSolved(status) || status == SolveStatus::kMaxIterations) {
    // Keep the working set for the next warm start (equalities report their side).
    working_set_.resize(static_cast<std::size_t>(total));  // within capacity
    for (int i = 0; i < total; ++i) working_set_[i] = ConstraintState::kInactive;
    for (int k = 0; k < q_; ++k) {
      const int c = slot_constraint_[k];
      ConstraintState side = slot_side_[k];
      if (lower_[c] == upper_[c])
        side = w_[k] >= 0.0 ? ConstraintState::kUpper : ConstraintState::kLower;
      working_set_[c] = side;
    }
    num_active_ = q_;
    have_working_set_ = true;
  }
  return Finish(status, start);
}

}  // namespace quadmpc::qp
