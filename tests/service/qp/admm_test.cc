#include "service/qp/admm.h"

#include <cmath>
#include <limits>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "bench/qp/a1_trot_problem.h"
#include "service/qp/ocp_to_sparse.h"
#include "service/qp/riccati_ipm.h"
#include "tests/service/qp/sparse_test_problems.h"
#include "tests/support/alloc_counter.h"

namespace quadmpc::qp {
namespace {

using test_problems::RandomSparseQp;

AdmmSettings Tight() {
  AdmmSettings s;
  s.common.eps_abs = 1e-8;
  s.common.eps_rel = 0.0;
  s.common.max_iterations = 20000;
  return s;
}

void ExpectKkt(const SparseQp& qp, const AdmmSolver& solver, double tol, const std::string& what) {
  const KktResiduals r = ComputeKktResiduals(qp, solver.x(), solver.y());
  EXPECT_LE(r.primal, tol) << what;
  EXPECT_LE(r.dual, tol) << what;
  EXPECT_LE(r.complementarity, tol) << what;
}

TEST(AdmmTest, KktHoldsOnRandomFeasibleProblemsOfManySizes) {
  int count = 0;
  for (int n : {1, 2, 5, 10, 30, 80}) {
    for (int m_factor : {0, 1, 2}) {
      for (unsigned seed = 0; seed < 3; ++seed) {
        const int m = m_factor * n + (m_factor ? 1 : 0);
        const bool psd = seed == 2 && m > 0;  // semidefinite P needs constraints to be bounded
        const SparseQp qp = RandomSparseQp(n, m, 0.3, 100 * n + 10 * m_factor + seed, psd);
        AdmmSolver solver;
        solver.Setup(qp, Tight());
        const SolveStatus status = solver.Solve();
        const std::string what = "n=" + std::to_string(n) + " m=" + std::to_string(m) +
                                 " seed=" + std::to_string(seed) + " psd=" + std::to_string(psd);
        // A semidefinite random P can make the random problem unbounded; skip those.
        if (psd && status == SolveStatus::kDualInfeasible) continue;
        ASSERT_EQ(status, SolveStatus::kSolved) << what;
        ExpectKkt(qp, solver, 1e-6, what);
        EXPECT_NEAR(solver.info().objective, SparseObjective(qp, solver.x()), 1e-9) << what;
        ++count;
      }
    }
  }
  EXPECT_GE(count, 45);
}

TEST(AdmmTest, DegenerateRowsDuplicatesEqualitiesAndActiveBounds) {
  SparseQp qp = RandomSparseQp(12, 10, 0.4, 42, false, 0.3);
  // Duplicate every row (identical bounds), and add rows whose bound is active at the
  // unconstrained optimum's neighbourhood: x_0 <= -0.5 twice, x_1 == 0.25.
  const int n = 12, m = 10;
  Eigen::MatrixXd A = Eigen::MatrixXd(qp.A);
  Eigen::MatrixXd A2(2 * m + 3, n);
  A2 << A, A, Eigen::MatrixXd::Zero(3, n);
  A2(2 * m, 0) = 1.0;
  A2(2 * m + 1, 0) = 1.0;
  A2(2 * m + 2, 1) = 1.0;
  Eigen::VectorXd l2(2 * m + 3), u2(2 * m + 3);
  l2 << qp.l, qp.l, -kInfinity, -kInfinity, 0.25;
  u2 << qp.u, qp.u, -0.5, -0.5, 0.25;
  qp.A = A2.sparseView();
  qp.l = l2;
  qp.u = u2;
  AdmmSolver solver;
  solver.Setup(qp, Tight());
  ASSERT_EQ(solver.Solve(), SolveStatus::kSolved);
  ExpectKkt(qp, solver, 1e-6, "degenerate");
  EXPECT_LE(solver.x()[0], -0.5 + 1e-7);
  EXPECT_NEAR(solver.x()[1], 0.25, 1e-7);
}

TEST(AdmmTest, MatchesADenseKktSolveOnAnEqualityConstrainedQp) {
  // Independent reference: min ½x'Px + q'x s.t. Ax = b solved by one dense LU of
  // [P A'; A 0].
  const int n = 15, m = 6;
  SparseQp qp = RandomSparseQp(n, m, 0.5, 3, false, 1.0);  // all rows equalities
  for (int i = 0; i < m; ++i) ASSERT_EQ(qp.l[i], qp.u[i]);
  const Eigen::MatrixXd P = Eigen::MatrixXd(qp.P).selfadjointView<Eigen::Upper>();
  const Eigen::MatrixXd A = Eigen::MatrixXd(qp.A);
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(n + m, n + m);
  K.topLeftCorner(n, n) = P;
  K.topRightCorner(n, m) = A.transpose();
  K.bottomLeftCorner(m, n) = A;
  Eigen::VectorXd rhs(n + m);
  rhs << -qp.q, qp.l;
  const Eigen::VectorXd ref = K.fullPivLu().solve(rhs);
  AdmmSolver solver;
  solver.Setup(qp, Tight());
  ASSERT_EQ(solver.Solve(), SolveStatus::kSolved);
  EXPECT_LT((solver.x() - ref.head(n)).lpNorm<Eigen::Infinity>(), 1e-6);
  EXPECT_LT((solver.y() - ref.tail(m)).lpNorm<Eigen::Infinity>(), 1e-5);
}

TEST(AdmmTest, SolvesAHandComputedBoxQp) {
  // min ½(x1² + x2²) − x1 − x2 s.t. x1 + x2 <= 1: x = (½, ½), y = ½.
  SparseQp qp;
  qp.P.resize(2, 2);
  qp.P.insert(0, 0) = 1.0;
  qp.P.insert(1, 1) = 1.0;
  qp.P.makeCompressed();
  qp.q = Eigen::Vector2d(-1, -1);
  qp.A.resize(1, 2);
  qp.A.insert(0, 0) = 1.0;
  qp.A.insert(0, 1) = 1.0;
  qp.A.makeCompressed();
  qp.l = Eigen::VectorXd::Constant(1, -kInfinity);
  qp.u = Eigen::VectorXd::Constant(1, 1.0);
  AdmmSolver solver;
  solver.Setup(qp, Tight());
  ASSERT_EQ(solver.Solve(), SolveStatus::kSolved);
  EXPECT_NEAR(solver.x()[0], 0.5, 1e-8);
  EXPECT_NEAR(solver.x()[1], 0.5, 1e-8);
  EXPECT_NEAR(solver.y()[0], 0.5, 1e-8);
  EXPECT_NEAR(solver.info().objective, -0.75, 1e-8);
  EXPECT_TRUE(solver.polished());
}

SparseQp TwoVariableQp() {
  SparseQp qp;
  qp.P.resize(2, 2);
  qp.P.insert(0, 0) = 1.0;
  qp.P.insert(1, 1) = 1.0;
  qp.P.makeCompressed();
  qp.q = Eigen::Vector2d(1.0, -1.0);
  qp.A.resize(2, 2);
  qp.A.insert(0, 0) = 1.0;
  qp.A.insert(1, 0) = 1.0;
  qp.A.makeCompressed();
  qp.l = Eigen::Vector2d(1.0, -kInfinity);
  qp.u = Eigen::Vector2d(kInfinity, 0.0);  // x0 >= 1 and x0 <= 0
  return qp;
}

// A polish that is rejected must leave the ADMM solution as it was. (It used to restore
// x, y from work vectors that the residual evaluation of the polished point had
// overwritten: a "solved" x with primal residual ~1, e.g. at n=30, m=61, seed 7 at 1e-3.)
TEST(AdmmTest, ARejectedPolishKeepsTheAdmmSolution) {
  int rejected = 0, accepted = 0;
  for (int n : {5, 10, 30}) {
    for (int m_factor : {1, 2}) {
      for (unsigned seed = 0; seed < 20; ++seed) {
        for (double eps : {1e-3, 1e-4}) {
          const int m = m_factor * n + 1;
          const SparseQp qp = RandomSparseQp(n, m, 0.3, 100 * n + 10 * m_factor + seed, false);
          const std::string what = "n=" + std::to_string(n) + " m=" + std::to_string(m) +
                                   " seed=" + std::to_string(seed) + " eps=" + std::to_string(eps);
          AdmmSettings s;
          s.common.eps_abs = s.common.eps_rel = eps;
          s.polish = false;
          AdmmSolver plain, polished;
          plain.Setup(qp, s);
          s.polish = true;
          polished.Setup(qp, s);
          const SolveStatus a = plain.Solve(), b = polished.Solve();
          ASSERT_EQ(IsSolved(a), IsSolved(b)) << what;
          if (!IsSolved(a)) continue;
          const KktResiduals ra = ComputeKktResiduals(qp, plain.x(), plain.y());
          const KktResiduals rb = ComputeKktResiduals(qp, polished.x(), polished.y());
          if (polished.polished()) {
            ++accepted;
            EXPECT_LE(rb.primal, std::max(ra.primal, 1e-9)) << what;
          } else {
            ++rejected;
            EXPECT_EQ((polished.x() - plain.x()).lpNorm<Eigen::Infinity>(), 0.0) << what;
            EXPECT_EQ((polished.y() - plain.y()).lpNorm<Eigen::Infinity>(), 0.0) << what;
            EXPECT_EQ(rb.primal, ra.primal) << what;
          }
        }
      }
    }
  }
  EXPECT_GT(accepted, 100);
  EXPECT_GT(rejected, 0);
}

// The MPC-shaped all-legs QP has degenerate active sets: swing-leg forces pinned by
// l = u = 0 also sit on their friction-pyramid rows at 0 <= 0. The first reduced solve
// splits the multiplier between those dependent rows with wrong signs; polishing drops
// them and solves again, and lands on the optimum (the IPM's) to KKT accuracy.
TEST(AdmmTest, PolishSucceedsOnTheA1TrotQpWithItsDegenerateRows) {
  for (int N : {10, 20}) {
    for (int tick = 0; tick < 3; ++tick) {
      bench::A1TrotOptions o;
      o.horizon = N;
      o.start_time = 0.03 * tick;
      o.seed = static_cast<unsigned>(tick);
      o.all_legs = true;
      const OcpQp ocp = bench::MakeA1TrotOcp(o);
      const SparseQp qp = OcpToSparse(ocp);
      const std::string what = "N=" + std::to_string(N) + " tick=" + std::to_string(tick);
      AdmmSolver admm;
      admm.Setup(qp, AdmmSettings{});  // eps 1e-6, polish on
      ASSERT_EQ(admm.Solve(), SolveStatus::kSolved) << what;
      EXPECT_TRUE(admm.polished()) << what;
      const KktResiduals r = ComputeKktResiduals(qp, admm.x(), admm.y());
      // Stationarity to 1e-9 needs the 10 refinement steps (3 left ~4e-7 here).
      EXPECT_LE(r.primal, 1e-9) << what;
      EXPECT_LE(r.dual, 1e-9) << what;
      EXPECT_LE(r.complementarity, 1e-9) << what;
      RiccatiIpmSettings tight;
      tight.common.eps_abs = 1e-9;
      tight.common.eps_rel = 0.0;
      tight.eps_complementarity = 1e-11;
      RiccatiIpmSolver ipm;
      ipm.Setup(ocp, tight);
      ASSERT_EQ(ipm.Solve(ocp), SolveStatus::kSolved) << what;
      EXPECT_LE(std::abs(admm.info().objective - ipm.info().objective),
                1e-7 * std::abs(ipm.info().objective))
          << what;
    }
  }
}

TEST(AdmmTest, DetectsPrimalInfeasibility) {
  const SparseQp qp = TwoVariableQp();
  AdmmSolver solver;
  solver.Setup(qp, AdmmSettings{});
  EXPECT_EQ(solver.Solve(), SolveStatus::kPrimalInfeasible);
  EXPECT_LT(solver.info().iterations, AdmmSettings{}.common.max_iterations);
  // Certificate: A'δy ≈ 0 and u'δy⁺ + l'δy⁻ < 0.
  const Eigen::VectorXd& dy = solver.y();
  EXPECT_LT((Eigen::MatrixXd(qp.A).transpose() * dy).lpNorm<Eigen::Infinity>(), 1e-4);
  EXPECT_LT(1.0 * std::min(dy[0], 0.0) + 0.0 * std::max(dy[1], 0.0), 0.0);
  EXPECT_TRUE(solver.x().allFinite());
}

TEST(AdmmTest, DetectsDualInfeasibility) {
  // min −x1 + x2² s.t. x1 >= 0: unbounded along x1.
  SparseQp qp;
  qp.P.resize(2, 2);
  qp.P.insert(1, 1) = 1.0;
  qp.P.makeCompressed();
  qp.q = Eigen::Vector2d(-1.0, 0.0);
  qp.A.resize(1, 2);
  qp.A.insert(0, 0) = 1.0;
  qp.A.makeCompressed();
  qp.l = Eigen::VectorXd::Zero(1);
  qp.u = Eigen::VectorXd::Constant(1, kInfinity);
  AdmmSolver solver;
  solver.Setup(qp, AdmmSettings{});
  EXPECT_EQ(solver.Solve(), SolveStatus::kDualInfeasible);
  EXPECT_GT(solver.x()[0], 0.9);  // certificate direction ≈ (1, 0)
  EXPECT_NEAR(solver.x()[1], 0.0, 1e-3);
}

TEST(AdmmTest, RejectsNonFiniteInputWithoutNaNOutput) {
  const SparseQp good = RandomSparseQp(6, 4, 0.5, 5);
  for (int which = 0; which < 4; ++which) {
    SparseQp qp = good;
    const double nan = std::numeric_limits<double>::quiet_NaN();
    if (which == 0) qp.q[2] = nan;
    if (which == 1) qp.P.valuePtr()[0] = std::numeric_limits<double>::infinity();
    if (which == 2) qp.A.valuePtr()[1] = nan;
    if (which == 3) qp.l[0] = nan;
    AdmmSolver solver;
    if (which == 3) {
      EXPECT_THROW(solver.Setup(qp, AdmmSettings{}), std::invalid_argument);  // NaN bound
      solver.Setup(good, AdmmSettings{});
      EXPECT_EQ(solver.UpdateVectors(qp.q, qp.l, qp.u), SolveStatus::kSolved);
    } else {
      solver.Setup(qp, AdmmSettings{});
    }
    EXPECT_EQ(solver.Solve(), SolveStatus::kNonFiniteInput) << which;
    EXPECT_TRUE(solver.x().allFinite());
    EXPECT_TRUE(solver.y().allFinite());
  }
}

TEST(AdmmTest, EveryInvalidSettingHasItsOwnMessage) {
  struct Case {
    void (*mutate)(AdmmSettings&);
    const char* message;
  };
  const Case cases[] = {
      {[](AdmmSettings& s) { s.common.eps_abs = 0; }, "eps_abs must be > 0"},
      {[](AdmmSettings& s) { s.common.eps_rel = -1; }, "eps_rel must be >= 0"},
      {[](AdmmSettings& s) { s.common.max_iterations = 0; }, "max_iterations must be >= 1"},
      {[](AdmmSettings& s) { s.rho = 0; }, "rho must be > 0"},
      {[](AdmmSettings& s) { s.sigma = -1; }, "sigma must be > 0"},
      {[](AdmmSettings& s) { s.alpha = 2.0; }, "alpha must be in (0, 2)"},
      {[](AdmmSettings& s) { s.scaling_iterations = 101; },
       "scaling_iterations must be in [0, 100]"},
      {[](AdmmSettings& s) { s.adaptive_rho_interval = 0; }, "adaptive_rho_interval must be >= 1"},
      {[](AdmmSettings& s) { s.adaptive_rho_tolerance = 0.5; },
       "adaptive_rho_tolerance must be >= 1"},
      {[](AdmmSettings& s) { s.check_termination = 0; }, "check_termination must be >= 1"},
      {[](AdmmSettings& s) { s.eps_primal_infeasible = 0; }, "eps_primal_infeasible must be > 0"},
      {[](AdmmSettings& s) { s.eps_dual_infeasible = 0; }, "eps_dual_infeasible must be > 0"},
      {[](AdmmSettings& s) { s.polish_delta = 0; }, "polish_delta must be > 0"},
      {[](AdmmSettings& s) { s.polish_refine_iterations = -1; },
       "polish_refine_iterations must be in [0, 50]"},
  };
  EXPECT_TRUE(AdmmSettings{}.Validate().empty());
  const SparseQp qp = RandomSparseQp(3, 2, 0.5, 1);
  for (const Case& c : cases) {
    AdmmSettings s;
    c.mutate(s);
    const auto errors = s.Validate();
    ASSERT_EQ(errors.size(), 1u) << c.message;
    EXPECT_NE(errors[0].find(c.message), std::string::npos) << errors[0];
    AdmmSolver solver;
    try {
      solver.Setup(qp, s);
      ADD_FAILURE() << "no throw for " << c.message;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(c.message), std::string::npos);
    }
  }
}

TEST(AdmmTest, InconsistentProblemsAreRejectedAtSetup) {
  SparseQp qp = RandomSparseQp(4, 3, 0.5, 2);
  qp.u[1] = qp.l[1] - 1.0;
  AdmmSolver solver;
  try {
    solver.Setup(qp, AdmmSettings{});
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("l[1]"), std::string::npos) << e.what();
  }
  SparseQp wrong = RandomSparseQp(4, 3, 0.5, 2);
  wrong.q.resize(5);
  EXPECT_THROW(solver.Setup(wrong, AdmmSettings{}), std::invalid_argument);
}

TEST(AdmmTest, WarmStartTakesFewerIterationsOnAPerturbedProblem) {
  const SparseQp qp = RandomSparseQp(60, 90, 0.15, 11);
  AdmmSettings s = Tight();
  s.common.eps_abs = 1e-6;
  s.polish = false;
  AdmmSolver warm, cold;
  warm.Setup(qp, s);
  ASSERT_EQ(warm.Solve(), SolveStatus::kSolved);
  SparseQp perturbed = qp;
  perturbed.q += 1e-3 * Eigen::VectorXd::LinSpaced(qp.num_variables(), -1, 1);
  ASSERT_EQ(warm.Update(perturbed), SolveStatus::kSolved);
  ASSERT_EQ(warm.Solve(), SolveStatus::kSolved);
  s.common.warm_start = false;
  cold.Setup(perturbed, s);
  ASSERT_EQ(cold.Solve(), SolveStatus::kSolved);
  EXPECT_LT(warm.info().iterations, cold.info().iterations);
  EXPECT_LT((warm.x() - cold.x()).lpNorm<Eigen::Infinity>(), 1e-4);
}

TEST(AdmmTest, UpdateRequiresTheSamePattern) {
  const SparseQp qp = RandomSparseQp(8, 6, 0.4, 21);
  AdmmSolver solver;
  solver.Setup(qp, AdmmSettings{});
  SparseQp other = RandomSparseQp(8, 6, 0.4, 22);
  EXPECT_EQ(solver.Update(other), SolveStatus::kInvalidInput);
  SparseQp scaled = qp;
  scaled.P *= 2.0;
  scaled.A *= -1.0;
  std::swap(scaled.l, scaled.u);
  scaled.l = -scaled.l;
  scaled.u = -scaled.u;
  ASSERT_EQ(solver.Update(scaled), SolveStatus::kSolved);
  ASSERT_EQ(solver.Solve(), SolveStatus::kSolved);
  const KktResiduals r = ComputeKktResiduals(scaled, solver.x(), solver.y());
  EXPECT_LE(std::max({r.primal, r.dual, r.complementarity}), 1e-5);
  EXPECT_EQ(solver.UpdateVectors(qp.q.head(3), qp.l, qp.u), SolveStatus::kInvalidInput);
}

TEST(AdmmTest, SolveAndUpdatesDoNotAllocate) {
  const SparseQp qp = RandomSparseQp(40, 60, 0.2, 31);
  AdmmSolver solver;
  solver.Setup(qp, AdmmSettings{});
  ASSERT_EQ(solver.Solve(), SolveStatus::kSolved);  // warm-up
  SparseQp next = qp;
  next.q *= 1.1;
  next.P *= 1.3;  // forces rescaling and refactorisation
  Eigen::VectorXd x0 = Eigen::VectorXd::Zero(40), y0 = Eigen::VectorXd::Zero(60);
  quadmpc::testing::AllocationCounter counter;
  const SolveStatus s1 = solver.Update(next);
  const SolveStatus s2 = solver.Solve();
  const SolveStatus s3 = solver.UpdateVectors(qp.q, qp.l, qp.u);
  const SolveStatus s4 = solver.WarmStart(x0, y0);
  const SolveStatus s5 = solver.Solve();
  EXPECT_EQ(counter.count(), 0);
  EXPECT_EQ(s1, SolveStatus::kSolved);
  EXPECT_EQ(s2, SolveStatus::kSolved);
  EXPECT_EQ(s3, SolveStatus::kSolved);
  EXPECT_EQ(s4, SolveStatus::kSolved);
  EXPECT_EQ(s5, SolveStatus::kSolved);
  EXPECT_GE(solver.num_refactorisations(), 2);
}

TEST(AdmmTest, EmptyConstraintSetIsAnUnconstrainedSolve) {
  const SparseQp qp = RandomSparseQp(10, 0, 0.4, 8);
  AdmmSolver solver;
  solver.Setup(qp, Tight());
  ASSERT_EQ(solver.Solve(), SolveStatus::kSolved);
  const Eigen::MatrixXd P = Eigen::MatrixXd(qp.P).selfadjointView<Eigen::Upper>();
  const Eigen::VectorXd ref = P.ldlt().solve(-qp.q);
  EXPECT_LT((solver.x() - ref).lpNorm<Eigen::Infinity>(), 1e-6);
  EXPECT_EQ(solver.y().size(), 0);
}

TEST(AdmmTest, IterationCapEndsTheSolveWithAStatus) {
  const SparseQp qp = RandomSparseQp(30, 40, 0.3, 77);
  AdmmSettings s = Tight();
  s.common.max_iterations = 3;
  s.polish = false;
  AdmmSolver solver;
  solver.Setup(qp, s);
  const SolveStatus status = solver.Solve();
  EXPECT_TRUE(status == SolveStatus::kMaxIterations || status == SolveStatus::kSolvedInaccurate)
      << ToString(status);
  EXPECT_EQ(solver.info().iterations, 3);
  EXPECT_TRUE(solver.x().allFinite());
}

}  // namespace
}  // namespace quadmpc::qp
