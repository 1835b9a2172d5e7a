// QP problem files: a directory of Matrix Market files in OSQP form,
//
//   P.mtx  n×n   cost Hessian: "coordinate" or "array", "real" or "integer";
//                 - header "symmetric": one triangle is stored (either one), mirrored;
//                 - header "general" with no entry below the diagonal: the upper
//                   triangle (OSQP's convention);
//                 - header "general" with an entry below the diagonal: the whole
//                   symmetric matrix (checked: P(i,j) must equal P(j,i) to 1e-12 relative).
//  q.mtx  n×1   linear cost,
//  A.mtx  m×n   constraint matrix (m may be 0),
//  l.mtx  m×1   row lower bounds,  u.mtx  m×1  row upper bounds,
//
// for  minimise ½xᵀPx + qᵀx  s.t.  l ≤ Ax ≤ u. Vectors may be in array or coordinate
// format (coordinate: absent entries are 0) and may also be given as 1×k. Values of
// magnitude ≥ 1e20 (kInfinity) — and "inf"/"-inf" — in l and u are ±∞. If A.mtx, l.mtx
// and u.mtx are all absent the problem has m = 0. Duplicate coordinate entries are summed.
// "pattern", "complex", "skew-symmetric" and "hermitian" files are rejected.
//
// Errors: a malformed or inconsistent file throws ProblemFileError whose what() reads
// "FILE:LINE: message" (LINE omitted when the problem is not on one line). Also errors:
// a NaN anywhere, ±Inf (or an overflowing number) in P, q or A; declared sizes whose
// reading and sparse solve would need more than the memory budget (checked before
// anything is sized by them; entry storage is never sized beyond what the file's bytes
// can hold).
//
// Everything here allocates and does I/O: tools and tests, not control loops.
#pragma once

#include <filesystem>
#include <stdexcept>
#include <string>

#include "service/qp/dense_qp.h"
#include "service/qp/sparse_qp.h"

namespace quadmpc::qp {

/// A malformed or inconsistent problem file.
class ProblemFileError : public std::runtime_error {
 public:
  ProblemFileError(std::string file, int line, const std::string& message);
  const std::string& file() const { return file_; }
  /// 1-based line, 0 when the error concerns the file as a whole.
  int line() const { return line_; }

 private:
  std::string file_;
  int line_;
};

/// Default memory budget of ReadProblemDirectory (and of the registered solvers), bytes.
inline constexpr double kDefaultMemoryBudgetBytes = 2e9;

/// Relative shift of FindIndefiniteHessian: P is taken as semidefinite when P + shift I,
/// shift = this × max |P_ij|, is positive definite.
inline constexpr double kIndefiniteTolerance = 1e-9;

/// Reads DIR/{P,q,A,l,u}.mtx. P is returned as its upper triangle, compressed.
/// Throws ProblemFileError (malformed, non-finite, inconsistent sizes, sizes beyond
/// `memory_budget_bytes`, unreadable file, DIR not a directory).
[[nodiscard]] SparseQp ReadProblemDirectory(const std::filesystem::path& directory,
                                            double memory_budget_bytes = kDefaultMemoryBudgetBytes);

/// Why P (upper triangle) is not positive semidefinite, "" if it is (to
/// kIndefiniteTolerance): a sparse LDL^T of the shifted P, whose pivots have the signs of
/// its eigenvalues. Allocates (fill-in of P's factor).
[[nodiscard]] std::string FindIndefiniteHessian(const SparseQp& qp);

/// Writes `qp` to DIR/{P,q,A,l,u}.mtx (creating DIR): P as its upper triangle and A in
/// coordinate format, q, l, u in array format, every value with 17 significant digits,
/// infinite bounds as ±1e20. Throws std::runtime_error if a file cannot be written.
void WriteProblemDirectory(const std::filesystem::path& directory, const SparseQp& qp);

/// The OSQP form of a dense QP: P = upper triangle of H (nonzeros), q = g, and
/// A = [A; E], l = [lbA; lb_E], u = [ubA; ub_E], where E has one unit row for each
/// variable with at least one finite bound (in variable order). Infinite bounds are
/// written as ±kInfinity. The multipliers of the OSQP form are then [y; z_E].
[[nodiscard]] SparseQp ToSparseQp(const DenseQp& qp);

/// Exports a dense QP (e.g. a condensed MPC QP) for other solvers: ToSparseQp + write.
void WriteProblemDirectory(const std::filesystem::path& directory, const DenseQp& qp);

/// The dense form of an OSQP-form QP: H = P (mirrored to full storage), g = q, the rows
/// of A as general rows with [l, u], no variable bounds (lb = −∞, ub = +∞). A row's y is
/// the OSQP multiplier of that row.
[[nodiscard]] DenseQp ToDenseQp(const SparseQp& qp);

}  // namespace quadmpc::qp
