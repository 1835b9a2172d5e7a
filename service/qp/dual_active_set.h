// Dual active-set solver (Goldfarb–Idnani family) for strictly convex dense QPs, the
// condensed MPC problem (DenseQp, see dense_qp.h):
//
//   minimise ½ xᵀH x + gᵀx  s.t.  lbA ≤ A x ≤ ubA,  lb ≤ x ≤ ub,   H positive definite.
//
// Method. H = L Lᵀ is factored once per Solve(). The iterate is always the minimiser of
// the objective with the working set W held as equalities, with multipliers of the right
// sign (dual feasible); the most violated constraint (scaled by its row norm) is added,
// dropping working constraints whose multiplier would change sign (partial steps), until
// no constraint is violated. Instead of Goldfarb–Idnani's dense J = L⁻ᵀQ, the solver keeps
// vᵢ = L⁻¹cᵢ for the working constraints and the Cholesky factor R of M_WW = V_WᵀV_W
// (= cᵢᵀH⁻¹cⱼ), updated by one column on an add and by Givens rotations on a drop, so an
// iteration costs O(n² + q·n) (q = |W|) and exploits the sparsity of the rows of A (each
// row is stored compressed once per Solve). Equality rows (lbA == ubA) enter like any
// violated row and are never dropped; linearly dependent constraints are recognised by
// their Schur complement (dependency_tolerance); a violated constraint that can be
// neither added nor made addable by dropping is a certificate of primal infeasibility.
// After the last step x and the multipliers are recomputed from the final factors with
// one step of iterative refinement.
//
// Multipliers: OSQP's sign convention (qp_types.h): y (rows of A) and z (bounds) are > 0
// at an active upper bound and < 0 at an active lower bound; H x + g + Aᵀy + z = 0.
//
// Warm start: with settings.common.warm_start, Solve() starts from the working set of the
// previous successful solve (or from SetWorkingSet()), if it has the same n + m: those
// constraints are made active in index order (dependent ones skipped), constraints with
// wrong-signed multipliers are dropped, and the dual iteration continues from there.
//
// Sizes: Setup(max_variables, max_constraints) allocates everything; Solve() takes any
// problem with n ≤ max_variables, m ≤ max_constraints and does not allocate. Not
// thread-safe (one solver per thread).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "service/qp/dense_qp.h"
#include "service/qp/qp_types.h"

namespace quadmpc::qp {

/// State of one constraint in the working set.
enum class ConstraintState : std::int8_t {
  kInactive = 0,  ///< Not in the working set.
  kLower = -1,    ///< Held at its lower bound (an equality row reports its multiplier's side).
  kUpper = 1,     ///< Held at its upper bound.
};

struct DualActiveSetSettings {
  /// eps_abs, eps_rel: a constraint counts as violated when it is off its bound by more
  /// than eps_abs + eps_rel·|bound| (so the returned x is feasible to that tolerance; the
  /// active constraints hold to rounding). max_iterations caps the adds plus drops of the
  /// dual iteration. warm_start: start from the previous working set.
  CommonSettings common;
  /// A constraint is linearly dependent on the working set when its Schur complement
  /// cᵀH⁻¹c − (projection on the working set) ≤ dependency_tolerance·cᵀH⁻¹c. In (0, 1e-3].
  double dependency_tolerance = 1e-12;
  /// Added to the diagonal of H before factorising (0: none). ≥ 0 and finite. A positive
  /// value makes a positive semidefinite H usable at the price of a perturbed solution.
  double hessian_regularization = 0.0;
  /// H is rejected (kInvalidInput) when a Cholesky pivot squared falls below
  /// min_pivot·max|Hᵢᵢ| (singular or indefinite to working precision). In [0, 1e-3].
  double min_pivot = 1e-14;

  /// One message per bad field ("dependency_tolerance must be in (0, 1e-3], got 0");
  /// empty when all are valid.
  [[nodiscard]] std::vector<std::string> Validate() const;
};

class DualActiveSetSolver {
 public:
  /// Throws std::invalid_argument listing every message of settings.Validate().
  explicit DualActiveSetSolver(const DualActiveSetSettings& settings = {});

  /// Sizes the workspace for problems with up to max_variables variables and up to
  /// max_constraints rows of A (allocates; clears the working set). Throws
  /// std::invalid_argument if max_variables < 1 or max_constraints < 0.
  void Setup(int max_variables, int max_constraints);

  /// Replaces the settings (may be called between solves; does not allocate once valid).
  /// Throws std::invalid_argument listing every message of settings.Validate().
  void set_settings(const DualActiveSetSettings& settings);
  const DualActiveSetSettings& settings() const { return settings_; }

  /// Solves `qp`. Allocation-free after Setup(). Statuses:
  ///  kSolved           x optimal: no constraint violated beyond tolerance;
  ///  kSolvedInaccurate not returned by this solver (it stops only when done or capped);
  ///  kMaxIterations    iteration cap hit; x is the last (dual-feasible) iterate;
  ///  kPrimalInfeasible the constraints cannot be satisfied (a certificate was found);
  ///  kNonFiniteInput   NaN/Inf in H, g or A, or NaN in a bound;
  ///  kNonFiniteSolution the iteration broke down numerically; x, y, z are zero;
  ///  kInvalidInput     not set up, sizes above the set-up maximum or inconsistent, a lower
  ///                    bound above its upper one, or H not positive definite.
  /// On kInvalidInput and kNonFiniteInput x, y, z are zero and the working set is kept.
  [[nodiscard]] SolveStatus Solve(const DenseQp& qp);

  /// Status, iterations, objective, residuals and time of the last Solve().
  const SolveInfo& info() const { return info_; }
  /// Primal solution (size n of the last problem).
  Eigen::Ref<const Eigen::VectorXd> x() const { return x_.head(n_); }
  /// Multipliers of the rows of A (size m).
  Eigen::Ref<const Eigen::VectorXd> y() const { return y_.head(m_); }
  /// Multipliers of the variable bounds (size n).
  Eigen::Ref<const Eigen::VectorXd> z() const { return z_.head(n_); }

  /// Working set after the last successful solve: n + m entries, bounds first (index j
  /// is x_j's bound), then the rows of A (index n + i is row i). Empty before any solve.
  const std::vector<ConstraintState>& working_set() const { return working_set_; }
  /// Number of constraints in working_set() that are not kInactive.
  int num_active() const { return num_active_; }
  /// Sets the working set the next warm-started Solve() starts from, e.g. the previous
  /// one shifted by a stage. Its size must be n + m of that problem (else it is ignored
  /// there) and at most max_variables + max_constraints (else std::invalid_argument).
  /// Entries for an infinite bound are ignored. Does not allocate.
  void SetWorkingSet(const std::vector<ConstraintState>& working_set);
  /// Forgets the working set: the next Solve() starts cold.
  void ClearWorkingSet();

  int max_variables() const { return max_n_; }
  int max_constraints() const { return max_m_; }

 private:
  // Cholesky of M_WW with the column [u; sqrt(S)] appended for slot q_ (constraint p).
  void AppendToWorkingSet(int constraint, ConstraintState side, double multiplier, double schur);
  // Removes working slot k, restoring the triangular factor with Givens rotations.
  void DropFromWorkingSet(int slot);
  // v = L⁻¹ c_i (c_i the normal of constraint i; v has n entries).
  // Returns the index of its first possibly nonzero entry (v[0 : start) == 0).
  int ComputeScaledNormal(int constraint, double* v) const;
  // u = R⁻ᵀ(V_Wᵀ v) for the current slots; returns S = ‖v‖² − ‖u‖² (Schur complement) and
  // sets *norm2 = ‖v‖².
  // v[0 : start) must be 0 (only the rest of v and of V_W is read).
  double ProjectOnWorkingSet(const double* v, int start, double* norm2);
  // Multipliers w_W from R'R w = C_W x_u − b_W plus one refinement step; x from them.
  void RecomputeFromWorkingSet();
  // s = [x; A x] for the current x.
  void ComputeConstraintValues();
  // A.row(row)·x, through the compressed row or the dense A.
  double RowDot(int row, const double* x) const;
  // out = A x (m), through the compressed rows or the dense A.
  void MultiplyRows(const double* x, double* out) const;
  // Compresses A by rows, computes the inverse row norms, picks dense_rows_.
  // Returns false if A holds a NaN or ±inf.
  bool CompressRows();
  // Dual iteration from the current working set. Returns the status.
  SolveStatus Iterate(int* iterations);
  void WarmStart();
  SolveStatus Finish(SolveStatus status, std::int64_t start_ticks);
  double BoundOf(int constraint, ConstraintState side) const;

  DualActiveSetSettings settings_;
  int max_n_ = 0;
  int max_m_ = 0;

  // The current problem (valid during Solve()).
  const DenseQp* qp_ = nullptr;
  int n_ = 0;
  int m_ = 0;

  // Cholesky factor of H (n×n, leading dimension n) in l_; its transpose Lᵀ in lt_ (for
  // column-oriented back substitutions).
  Eigen::VectorXd l_;
  Eigen::VectorXd lt_;
  // A compressed by rows (row_start_ m+1, row_col_ and row_value_ nnz, columns sorted),
  // unless dense_rows_: then products with A use the dense matrix. Scratch of the
  // compression: A by columns (a_col_start_ n+1, a_row_ and a_value_ nnz), row_fill_ (m).
  std::vector<int> a_col_start_;
  std::vector<int> a_row_;
  Eigen::VectorXd a_value_;
  std::vector<int> row_start_;
  std::vector<int> row_fill_;
  std::vector<int> row_col_;
  Eigen::VectorXd row_value_;
  // The sparsity pattern of the last compression, kept while the MPC's A keeps it:
  // row_pos_[k] = index in A (column-major) of row entry k; pattern_nnz_ < 0: none.
  std::vector<int> row_pos_;
  int pattern_nnz_ = -1, pattern_m_ = 0, pattern_n_ = 0;
  bool dense_rows_ = false;
  int nnz_capacity_ = 0;
  Eigen::VectorXd inv_norm_;  // 1 / ‖c_i‖ per constraint (n + m); 1 for a zero row.
  Eigen::VectorXd lower_;     // lo_i per constraint (n + m), ±inf for absent.
  Eigen::VectorXd upper_;     // hi_i per constraint (n + m).

  // Working set: q_ slots; slot k holds constraint slot_constraint_[k], its side, its
  // multiplier w_[k], v_k = L⁻¹c in column k of v_ (leading dimension n), and column k
  // of the upper-triangular factor R (leading dimension n) in r_.
  int q_ = 0;
  std::vector<int> slot_constraint_;
  std::vector<ConstraintState> slot_side_;
  Eigen::VectorXd w_;
  Eigen::VectorXd v_;
  Eigen::VectorXd r_;
  std::vector<ConstraintState> state_;  // per constraint (n + m)

  // Iterates and scratch.
  Eigen::VectorXd x_unconstrained_;  // -H⁻¹g
  Eigen::VectorXd x_;
  Eigen::VectorXd s_;    // constraint values [x; A x]
  Eigen::VectorXd dx_;   // primal direction
  Eigen::VectorXd ds_;   // constraint-value direction
  Eigen::VectorXd vp_;   // L⁻¹c_p of the constraint being added
  Eigen::VectorXd xi_;   // n scratch
  Eigen::VectorXd u_;    // q scratch: R⁻ᵀV_Wᵀv_p
  Eigen::VectorXd dw_;   // q scratch: multiplier direction
  Eigen::VectorXd rhs_;  // q scratch
  Eigen::VectorXd y_;
  Eigen::VectorXd z_;

  std::vector<ConstraintState> working_set_;
  int num_active_ = 0;
  bool have_working_set_ = false;

  SolveInfo info_;
};

}  // namespace quadmpc::qp
