// ADMM solver for the sparse QP in OSQP form (service/qp/sparse_qp.h), the OSQP
// algorithm (Stellato et al. 2020):
//   - modified Ruiz equilibration of [P A'; A 0] plus a cost scaling;
//   - each iteration solves the quasi-definite KKT system
//       [P + σI   A'         ] [x̃]   [σx − q    ]
//       [A        −diag(1/ρ) ] [ν ] = [z − y/ρ   ]
//     with a cached sparse LDLᵀ (SparseLdl: AMD ordering + elimination tree at Setup),
//     relaxation α, projection of z onto [l, u] and the dual update;
//   - per-row ρ (equality rows 1e3·ρ, free rows 1e-6), adaptive ρ with refactorisation
//     into the storage sized at Setup;
//   - termination on the unscaled residuals ‖Ax − z‖∞ ≤ eps_abs + eps_rel·max(‖Ax‖,‖z‖),
//     ‖Px + q + A'y‖∞ ≤ eps_abs + eps_rel·max(‖Px‖, ‖A'y‖, ‖q‖);
//   - primal/dual infeasibility certificates from the iterate differences δy, δx;
//   - solution polishing: a guess of the active set, one regularised reduced KKT solve
//     (same sparsity pattern, zero values for inactive rows) plus iterative refinement,
//     kept only if it does not worsen the residuals and the multiplier signs agree.
//
// Allocation contract: Setup() allocates everything; Update*() and Solve() never
// allocate (proved by tests with the allocation counter). Not thread-safe.
// Multipliers y follow OSQP's sign (y > 0 at an active upper bound).
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "service/qp/qp_types.h"
#include "service/qp/sparse_ldl.h"
#include "service/qp/sparse_qp.h"

namespace quadmpc::qp {

struct AdmmSettings {
  /// Tolerances, iteration cap (ADMM default 4000), warm start (reuse the last x, y).
  CommonSettings common{1e-6, 1e-6, 4000, true};
  double rho = 0.1;                     ///< Initial step size ρ, > 0.
  double sigma = 1e-6;                  ///< Primal regularisation σ, > 0.
  double alpha = 1.6;                   ///< Relaxation α, in (0, 2).
  int scaling_iterations = 10;          ///< Ruiz iterations, in [0, 100]; 0: no scaling.
  bool adaptive_rho = true;             ///< Adapt ρ from the residual ratio.
  int adaptive_rho_interval = 25;       ///< Iterations between ρ updates, >= 1.
  double adaptive_rho_tolerance = 5.0;  ///< Refactor only if ρ changes by this factor, >= 1.
  int check_termination = 5;            ///< Iterations between termination checks, >= 1.
  double eps_primal_infeasible = 1e-5;  ///< Primal infeasibility tolerance, > 0.
  double eps_dual_infeasible = 1e-5;    ///< Dual infeasibility tolerance, > 0.
  bool polish = true;                   ///< Polish the solution (exact active-set solve).
  double polish_delta = 1e-6;           ///< Polishing regularisation δ, > 0.
  /// Iterative-refinement steps, in [0, 50]. With degenerate active sets (dependent
  /// rows) the refinement contracts slowly: 3 left stationarity ~5e-7 on MPC QPs, 10
  /// reach ~1e-11.
  int polish_refine_iterations = 10;

  /// One message per invalid field ("alpha must be in (0, 2), got 2.5"); empty if valid.
  [[nodiscard]] std::vector<std::string> Validate() const;
};

class AdmmSolver {
 public:
  /// Copies `qp`, fixes its sparsity pattern, sizes every buffer and factors the KKT
  /// matrix. Throws std::invalid_argument if `settings.Validate()` or CheckSparseQp(qp)
  /// fails (message naming the field). Non-finite data is not an error here: Solve()
  /// reports kNonFiniteInput. Allocates.
  void Setup(const SparseQp& qp, const AdmmSettings& settings);

  /// Replaces q, l, u (sizes n, m, m). kInvalidInput if sizes differ or l > u somewhere
  /// (the old data is kept), else kSolved. Allocation-free.
  [[nodiscard]] SolveStatus UpdateVectors(const Eigen::Ref<const Eigen::VectorXd>& q,
                                          const Eigen::Ref<const Eigen::VectorXd>& l,
                                          const Eigen::Ref<const Eigen::VectorXd>& u);

  /// Replaces all the data of the problem; P and A must have exactly the sparsity pattern
  /// given to Setup() (same outer/inner index arrays), else kInvalidInput and nothing
  /// changes. Rescaling and refactorisation happen in the next Solve(). Allocation-free.
  [[nodiscard]] SolveStatus Update(const SparseQp& qp);

  /// Changes tolerances / iteration cap / warm start / polish at run time (fields that
  /// need no new factorisation: rho, sigma, scaling are ignored until the next Setup()).
  /// Throws std::invalid_argument on an invalid settings struct.
  void UpdateSettings(const AdmmSettings& settings);

  /// Sets the starting point of the next Solve() (sizes n, m). Allocation-free.
  [[nodiscard]] SolveStatus WarmStart(const Eigen::Ref<const Eigen::VectorXd>& x,
                                      const Eigen::Ref<const Eigen::VectorXd>& y);

  /// Runs ADMM. x(), y() and info() hold the result (zeros unless the status is solved,
  /// solved-inaccurate, max-iterations or an infeasibility status; for infeasibility,
  /// the normalised certificate δy (primal) or δx (dual) is in y() / x()).
  /// Allocation-free.
  [[nodiscard]] SolveStatus Solve();

  const Eigen::VectorXd& x() const { return x_out_; }  ///< n, unscaled primal solution.
  const Eigen::VectorXd& y() const { return y_out_; }  ///< m, multipliers of l <= Ax <= u.
  const SolveInfo& info() const { return info_; }
  double rho() const { return rho_; }  ///< Current (scaled) ρ.
  int num_refactorisations() const { return num_refactor_; }
  bool polished() const { return polished_; }  ///< The last solution was polished.
  int num_variables() const { return n_; }
  int num_constraints() const { return m_; }

 private:
  void Scale();             // Ruiz scaling of the stored problem into the scaled copies.
  void ScaleVectors();      // q, l, u only.
  void ComputeRhoVector();  // Per-row ρ from constraint types.
  bool FillAndFactorKkt();  // ADMM KKT values from scaled data, σ, ρ; factor.
  void MultiplyP(const Eigen::VectorXd& x, Eigen::VectorXd& out) const;   // P̄ x (scaled)
  void MultiplyA(const Eigen::VectorXd& x, Eigen::VectorXd& out) const;   // Ā x
  void MultiplyAt(const Eigen::VectorXd& y, Eigen::VectorXd& out) const;  // Ā' y
  void ComputeResiduals(double* prim, double* dual, double* eps_prim, double* eps_dual,
                        double* prim_scaled_norm, double* dual_scaled_norm);
  bool PrimalInfeasible();
  bool DualInfeasible();
  bool Polish(double prim, double dual);
  void Unscale();
  void ZeroOutputs();

  AdmmSettings settings_;
  int n_ = 0, m_ = 0;
  bool set_up_ = false;
  bool matrices_dirty_ = true, vectors_dirty_ = true, non_finite_ = false;

  // Unscaled problem (fixed pattern) and its scaled copy.
  Eigen::SparseMatrix<double> P_, A_, Ps_, As_;
  Eigen::VectorXd q_, l_, u_, qs_, ls_, us_;
  Eigen::VectorXd D_, E_, D_inv_, E_inv_;  // Variable and row scalings.
  double c_ = 1.0, c_inv_ = 1.0;           // Cost scaling.
  Eigen::VectorXd ruiz_d_, ruiz_e_;        // Ruiz work.

  // KKT.
  SparseLdl kkt_, polish_kkt_;
  std::vector<int> p_to_k_, a_to_k_, p_diag_k_, c_diag_k_;
  Eigen::VectorXi row_type_;  // -1 free, 0 inequality, 1 equality.
  Eigen::VectorXd rho_vec_, rho_inv_vec_;
  double rho_ = 0.1;
  int num_refactor_ = 0;

  // Iterates (scaled) and work vectors.
  Eigen::VectorXd x_, z_, y_, x_prev_, z_prev_, y_prev_, delta_x_, delta_y_;
  Eigen::VectorXd rhs_, work_n_, work_n2_, work_m_, work_m2_;
  Eigen::VectorXd sol_, res_;                    // Polishing (n + m).
  Eigen::VectorXd x_saved_, y_saved_, z_saved_;  // Polishing: the ADMM iterate (n, m, m).
  Eigen::VectorXi active_;                       // Polishing: -1 lower, +1 upper, 0 inactive.
  Eigen::VectorXd x_out_, y_out_, x_start_, y_start_;
  bool have_start_ = false;
  bool polished_ = false;
  SolveInfo info_;
};

}  // namespace quadmpc::qp
