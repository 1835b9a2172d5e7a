// Primal–dual interior-point solver for OCP-structured QPs (ocp_qp.h), Mehrotra
// predictor–corrector, with the Newton system solved by a Riccati recursion over the
// stages (the HPIPM pattern), O(N) per iteration:
//   - every finite side of a box bound or general row gets a slack t >= 0 and a
//     multiplier λ >= 0; slacks and multipliers are eliminated, leaving the stage Hessians
//     H̃_k = [R S; S' Q] + Gᵀ diag(λ/t) G (G: box selections and [D C]);
//   - classical Riccati backward pass: with P_{k+1} the cost-to-go Hessian, the stage
//     matrix Z_k = H̃_k + [B A]ᵀ P_{k+1} [B A] = [R̃ + BᵀPB, ·; AᵀPB + S̃ᵀ, Q̃ + AᵀPA] is
//     formed (from the nonzeros of [B A] when they are few, as in the MPC's forward-Euler
//     dynamics, else by dense products), its first nu_k pivots are taken (Cholesky of
//     the input block, the feedback), and the trailing Schur complement is P_k, so no
//     factorisation of a state block is needed; the forward pass recovers Δu, Δx, Δπ;
//   - the factorisation is shared by the predictor and the corrector solve.
// A fixed x_0 stays at x0 (Δx_0 = 0; only the u_0 block of stage 0 is factored); a free
// x_0 is solved from P_0 (stage 0's whole Z_0 is factored). Stages may have nu_k = 0. A
// diagonal [R S; S' Q] (the MPC's weights) is used as its diagonal. A row or bound with
// lower == upper (an equality, which has no interior) is widened to ±0.1·eps_abs around
// its value.
//
// Termination: ‖stationarity‖∞, ‖dynamics‖∞ and ‖row − bound − slack‖∞ below
// eps_abs + eps_rel·(data norm), and the largest complementarity product t·λ below
// eps_complementarity. Infeasibility heuristics: multipliers beyond divergence_threshold
// (primal infeasible), primal iterates beyond it (dual infeasible / unbounded), or
// max_stall_iterations successive steps shorter than min_step (primal infeasible if the
// primal residual is still large); the iteration cap always ends the loop.
//
// Allocation contract: Setup() sizes the whole workspace for the stage sizes of the QP;
// Solve() never allocates (tested), reads the QP in place and writes solution().
// Not thread-safe. Multiplier signs as OcpSolution (OSQP convention).
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "service/qp/ocp_qp.h"
#include "service/qp/qp_types.h"

namespace quadmpc::qp {

struct RiccatiIpmSettings {
  /// Tolerances on stationarity/feasibility, iteration cap, warm start (start from the
  /// previous primal solution, slacks pushed back into the interior, each λ the larger of
  /// the rule below and the previous solution's).
  CommonSettings common{1e-6, 1e-6, 100, false};
  /// Tolerance on max(t·λ) over all pairs, > 0. 1e-6 (the KKT tolerance of the QP
  /// tests) would save one iteration of seven on the A1 trot QP, but the MPC's forces
  /// then differ from the other solvers' by up to 7e-3 N (1e-7: 2e-3 N), beyond the
  /// 1e-3 N the MPC agreement test allows (R = 1e-5 makes forces sensitive to it).
  double eps_complementarity = 1e-8;
  /// With warm start: each Solve() is one stage (dt) later than the previous one, so
  /// stage k starts from the previous solution's stage k + 1 (the receding horizon
  /// shift); stages whose sizes differ from their successor's keep their own values.
  bool warm_start_shift = false;
  double fraction_to_boundary = 0.995;  ///< Step back from the boundary, in (0, 1).
  /// The step back from the boundary shrinks as μ falls: each step is τ = max(
  /// fraction_to_boundary, 1 − μ/μ0) of the longest feasible one (μ0: μ at the start),
  /// so the last iterations take nearly full steps, as superlinear convergence needs
  /// (Ipopt's τ = max(τ_min, 1 − μ), made independent of the problem's scale).
  /// false: fraction_to_boundary throughout. Mean iterations over 16 ticks at N = 40,
  /// cold, false → true: A1 trot 5.00 → 4.18; f_z boxed 10.0 → 9.9; friction μ = 0.02
  /// 8.94 → 8.94; random OCPs 15.06 → 15.00 (N = 80: trot 5.31 → 4.38). 150
  /// ill-conditioned OCPs: all solved, 11.33 → 10.96 iterations.
  bool adaptive_fraction_to_boundary = true;
  double regularization = 1e-10;  ///< Added to every Hessian diagonal, >= 0.
  /// Lower limit of the initial slacks, > 0; also the initial λ with
  /// initial_multiplier_scale = 0.
  double initial_slack = 1.0;
  /// Cold start: slacks are also at least this × the largest finite bound magnitude
  /// (|lbx|, |ubu|, |lg|, ...), so the start scales with the problem (>= 0; 0: off).
  /// On the A1 trot QP (bounds up to 150 N) 1/3 takes 7 iterations instead of 10-13.
  double initial_slack_bound_fraction = 1.0 / 3.0;
  /// Every λ starts at this × s0 × h̄, where s0 is the slack floor (cold start: the
  /// larger of the two above; warm start: initial_slack) and h̄ the mean Hessian diagonal
  /// of the variables the bounds and rows act on (a row's variables weighted by |entry|):
  /// at a solution λ is of the order of H v, and v of the order of the bounds. >= 0; 0 (or h̄ = 0): λ starts at
  /// initial_slack. Mean iterations over 16 ticks at N = 40, 0 → 2 (1 to 4 are within
  /// 0.2 of 2): A1 trot 7.06 → 5.00; with f_z boxed in [64, 69] N 12.6 → 10.0; with
  /// friction μ = 0.02 11.3 → 8.9; random OCPs (sparse_test_problems.h) 15.4 → 15.1.
  /// The A1 trot's forces have R = 2e-5 and bounds up to 150 N, so λ0 = 2e-3 there.
  /// (These figures are without adaptive_fraction_to_boundary.) With it, a shifted warm
  /// start on 15 consecutive trot ticks (seed 7, default tolerances) takes 3.0 iterations
  /// a tick; with f_z boxed 6.4, with μ = 0.02 7.5 (λ from this rule alone: 8.7 and 9.1).
  double initial_multiplier_scale = 2.0;
  /// |λ| beyond this × max(1, ‖gradients‖∞): primal infeasible; |x, u| beyond this ×
  /// max(1, ‖bounds‖∞, ‖b‖∞): unbounded. > 1.
  double divergence_threshold = 1e8;
  int max_stall_iterations = 5;  ///< Successive tiny steps before giving up, >= 1.
  double min_step = 1e-10;       ///< A step length below this is "tiny", in (0, 1).

  /// One message per invalid field; empty if valid.
  [[nodiscard]] std::vector<std::string> Validate() const;
};

class RiccatiIpmSolver {
 public:
  /// Sizes the workspace for the stage sizes of `qp` (which must pass CheckOcpQp) and
  /// stores the settings. Throws std::invalid_argument with the check's or Validate()'s
  /// message. Allocates.
  void Setup(const OcpQp& qp, const RiccatiIpmSettings& settings);

  /// Runtime-changeable settings (all of them). Throws std::invalid_argument if invalid.
  void UpdateSettings(const RiccatiIpmSettings& settings);

  /// Solves `qp`, which must have the stage sizes given to Setup() (else kInvalidInput;
  /// lower > upper bound also gives kInvalidInput, NaN/Inf data kNonFiniteInput).
  /// solution() is written for every status except those input errors (where it is
  /// zeroed); only solved/solved-inaccurate solutions may be applied. Allocation-free.
  [[nodiscard]] SolveStatus Solve(const OcpQp& qp);

  const OcpSolution& solution() const { return solution_; }
  const SolveInfo& info() const { return info_; }
  /// Mean complementarity μ at the returned point.
  double complementarity() const { return mu_; }

 private:
  struct KernelTable;  // per-stage kernel entry points (fixed-size or dynamic), in the .cc
  struct StepSums;     // step length and complementarity sums of a Newton step, in the .cc
  template <int NX, int NU>
  struct StageKernels;
  // Per-stage data and workspace. Stage variables v = [u; x] (nv = nu + nx); rows
  // r = [u bounds; x bounds; general rows] (nr = nv + ng). Matrices used by the
  // vectorised kernels have a leading dimension ldv >= nv (nv rounded up to 4, rows
  // beyond nv kept zero).
  struct Stage {
    int nx = 0, nu = 0, ng = 0, nx1 = 0, nv = 0, nr = 0, ldv = 0;
    // The rows the iteration visits: [0, r1) and [r2, nr). r1 = nu, r2 = nv when no state
    // bound of the stage is present (the usual MPC case: 12 of 26 rows skipped), else
    // r1 = r2 = nv. Skipped rows hold the neutral values of absent sides (σ = 0, t = 1,
    // λ = 0, all steps and residuals 0), set by Load().
    int r1 = 0, r2 = 0;
    bool state_rows_neutral = false;  // rows [nu, nv) hold the neutral values (see Load())
    Eigen::MatrixXd H;                // ldv×nv stage Hessian [R S; S' Q] (rows >= nv zero).
    Eigen::VectorXd hdiag;            // its diagonal
    bool h_diagonal = false;          // H has no nonzero off its diagonal (set by Load())
    Eigen::MatrixXd AB;               // nx1×nv [B A].
    Eigen::MatrixXd ABt;              // ldv×nx1 [B A]'.
    // ldv×nv: the stage matrix Z after its first nu pivots: columns [0, nu) hold the
    // factor [L_uu; L_xu] (lower), the block [nu, nv)² holds P_k (both triangles). On
    // stage 0 with a free x_0, all nv pivots (the block holds chol(P_0), lower).
    Eigen::MatrixXd L;
    // General rows [D C] by row, sparse: row r holds g_cnt[r] entries at r*nv.
    std::vector<int> g_cnt, g_col;
    std::vector<double> g_val;
    // With the fixed-size kernels, C = 0 (the MPC's rows act on the inputs only) and ng a
    // multiple of 4, the row products run on whole vectors of D instead (rows_dense):
    // D (ng×nu) and Dt = D' (ldu×ng, ldu = nu rounded up to 4, padding rows zero).
    bool rows_dense = false;
    Eigen::MatrixXd D, Dt;
    // [B A] by column, compressed: column j's nonzeros are entries ab_start[j] to
    // ab_start[j + 1] - 1 (used when ab_sparse: at most half of [B A] is nonzero).
    std::vector<int> ab_start, ab_row;
    std::vector<double> ab_val;
    std::vector<int> ab_pos;  // entry a's index in AB (column-major), for the pattern test
    int ab_nnz = -1;          // nonzeros of the last compressed AB (-1: none yet)
    bool ab_sparse = false;
    Eigen::VectorXd g, b, lo, up, ml, mu;
    Eigen::VectorXd v, dv, pi, dpi, rv, rb, lvec, tmp_nx1, tmp_nv;
    Eigen::VectorXd gval, tl, tu, ll, lu, rl, ru, dtl, dtu, dll, dlu, rcl, rcu, sigma, wr;
    Eigen::VectorXd itl, itu;  // ml/tl, mu/tu (0 on absent sides)
    Eigen::VectorXd dinv;      // 1 / L(j, j)
    const KernelTable* kernels = nullptr;
  };
  // What Factor() does with a stage's pivots: the inputs only (stage 0 with a fixed x_0),
  // the inputs with the Schur complement P_k (every other stage), or all (free x_0).
  enum class FactorMode { kInputsOnly, kInputsAndSchur, kAll };
  void ChooseKernels(Stage& s);
  static void CompressDynamics(Stage& s);
  bool SizesMatch(const OcpQp& qp) const;
  // What Load() found in the data; it checks while it copies, so Solve() reads the QP once.
  enum class LoadResult {
    kLoaded,         // all data finite (bounds: not NaN) and every lower <= upper
    kNonFinite,      // a matrix or vector held NaN/Inf, a bound NaN (as HasNonFiniteData)
    kCrossedBounds,  // finite data, but some lower bound > its upper bound (input values)
  };
  // Copies qp into the stages (H, g, AB, ABt, b, [D C] rows, masks and bounds) and sets
  // fixed_x0_, num_sides_ and the data norms. On kNonFinite/kCrossedBounds the workspace
  // holds partly transformed bad data; the next Solve() loads afresh, so nothing carries.
  [[nodiscard]] LoadResult Load(const OcpQp& qp);
  // Load()'s copy of one stage's matrices and vectors; nonzero if one held NaN/Inf.
  // NX, NU: the stage's sizes at compile time (as StageKernels) or Eigen::Dynamic.
  template <int NX, int NU>
  static int LoadStageData(const OcpStage& q, Stage& s);
  void Initialise(const OcpQp& qp);
  void Residuals(double* stat, double* eq, double* ineq);
  // Takes the step α and scales the linear residuals by f (their value after an exact
  // Newton step of that length); gathers μ, max tλ, max λ and max |v| at the new point.
  void Step(double alpha, double f);
  bool Factorise();
  StepSums SolveNewton(bool need_dpi, double sigma_mu);
  void WriteSolution(const OcpQp& qp);

  RiccatiIpmSettings settings_;
  std::vector<Stage> stages_;
  Eigen::VectorXd scratch_;  // Factor()'s product of P_{k+1} and [B A] (max nx1·ldv)
  OcpSolution solution_;
  SolveInfo info_;
  bool set_up_ = false;
  bool fixed_x0_ = true;
  bool have_previous_ = false;
  int num_sides_ = 0;
  double mu_ = 0.0;
  double comp_max_ = 0.0;
  double lam_max_ = 0.0;  // max λ at the last Residuals()
  double v_max_ = 0.0;    // max |v| at the last Residuals()
  double equality_margin_ = 0.0;
  // Data scales set by Load() (tolerances, initial slacks and multipliers, divergence):
  double grad_norm_ = 0.0;      // max |g| over the stages
  double b_norm_ = 0.0;         // max |b|
  double bound_norm_ = 0.0;     // max |bound| over present sides (after equality widening)
  double hessian_scale_ = 0.0;  // mean Hessian diagonal of what present sides act on (h̄)
};

}  // namespace quadmpc::qp
