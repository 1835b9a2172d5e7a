#include "service/qp/dual_active_set.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "bench/qp/condensed_trot_qp.h"
#include "tests/service/qp/random_qp.h"
#include "tests/support/alloc_counter.h"

namespace quadmpc::qp {
namespace {

using testing::RandomFeasibleQp;
using testing::RandomQpOptions;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

DualActiveSetSolver MakeSolver(const DenseQp& qp, DualActiveSetSettings settings = {}) {
  DualActiveSetSolver solver(settings);
  solver.Setup(qp.num_variables(), qp.num_constraints());
  return solver;
}

// KKT at the solver's answer (an independent check: these conditions are sufficient for
// optimality of a convex QP), plus "no worse than the known feasible point".
void ExpectKkt(const DenseQp& qp, const DualActiveSetSolver& solver, double tol,
               const Eigen::VectorXd* x_feasible = nullptr) {
  const KktResiduals r = ComputeKktResiduals(qp, solver.x(), solver.y(), solver.z());
  EXPECT_LE(r.primal, tol);
  EXPECT_LE(r.dual, tol);
  EXPECT_LE(r.complementarity, tol);
  EXPECT_NEAR(solver.info().objective, DenseQpObjective(qp, solver.x()), 1e-9);
  EXPECT_LE(solver.info().primal_residual, tol);
  EXPECT_LE(solver.info().dual_residual, tol);
  if (x_feasible) {
    EXPECT_LE(DenseQpObjective(qp, solver.x()), DenseQpObjective(qp, *x_feasible) + 1e-9);
  }
}

TEST(DualActiveSetTest, HandSolvedProblem) {
  // min ½(x0² + x1²) − x0 − x1  s.t. x0 + x1 ≤ 1, x0 ≤ 0.2 → x = (0.2, 0.8), y = 0.2, z0 = 0.6.
  DenseQp qp(2, 1);
  qp.H.setIdentity();
  qp.g << -1.0, -1.0;
  qp.A << 1.0, 1.0;
  qp.ubA[0] = 1.0;
  qp.ub[0] = 0.2;
  DualActiveSetSolver solver = MakeSolver(qp);
  ASSERT_EQ(solver.Solve(qp), SolveStatus::kSolved);
  EXPECT_NEAR(solver.x()[0], 0.2, 1e-12);
  EXPECT_NEAR(solver.x()[1], 0.8, 1e-12);
  EXPECT_NEAR(solver.y()[0], 0.2, 1e-12);
  EXPECT_NEAR(solver.z()[0], 0.6, 1e-12);
  EXPECT_NEAR(solver.z()[1], 0.0, 1e-15);
  EXPECT_EQ(solver.num_active(), 2);
  EXPECT_EQ(solver.working_set()[0], ConstraintState::kUpper);
  EXPECT_EQ(solver.working_set()[2], ConstraintState::kUpper);
  EXPECT_GT(solver.info().solve_time_s, 0.0);
}

TEST(DualActiveSetTest, LowerBoundsGiveNegativeMultipliers) {
  // min ½x² + x s.t. x ≥ 0 (bound) and the row 2x ≥ 1 → x = ½, y = −3/4, z = 0.
  DenseQp qp(1, 1);
  qp.H(0, 0) = 1.0;
  qp.g[0] = 1.0;
  qp.A(0, 0) = 2.0;
  qp.lbA[0] = 1.0;
  qp.lb[0] = 0.0;
  DualActiveSetSolver solver = MakeSolver(qp);
  ASSERT_EQ(solver.Solve(qp), SolveStatus::kSolved);
  EXPECT_NEAR(solver.x()[0], 0.5, 1e-14);
  EXPECT_NEAR(solver.y()[0], -0.75, 1e-14);
  EXPECT_EQ(solver.working_set()[1], ConstraintState::kLower);
}

TEST(DualActiveSetTest, UnconstrainedProblemIsNewtonStep) {
  RandomQpOptions o;
  o.n = 7;
  o.m = 0;
  o.bounded_fraction = 0.0;
  const DenseQp qp = RandomFeasibleQp(o);
  DualActiveSetSolver solver = MakeSolver(qp);
  ASSERT_EQ(solver.Solve(qp), SolveStatus::kSolved);
  const Eigen::VectorXd expected = qp.H.llt().solve(-qp.g);
  EXPECT_LT((solver.x() - expected).cwiseAbs().maxCoeff(), 1e-10);
  EXPECT_EQ(solver.info().iterations, 0);
}

struct KktCase {
  int n, m;
  double condition, density;
  double equality_fraction;
  int duplicates;
  double bounded_fraction;
};

class DualActiveSetKktTest : public ::testing::TestWithParam<KktCase> {};

TEST_P(DualActiveSetKktTest, RandomFeasibleProblemsSatisfyKkt) {
  const KktCase c = GetParam();
  for (unsigned seed = 1; seed <= 8; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    RandomQpOptions o;
    o.n = c.n;
    o.m = c.m;
    o.condition = c.condition;
    o.density = c.density;
    o.equality_fraction = c.equality_fraction;
    o.duplicate_rows = c.duplicates;
    o.bounded_fraction = c.bounded_fraction;
    o.seed = seed * 7919 + static_cast<unsigned>(c.n * 31 + c.m);
    Eigen::VectorXd x0;
    const DenseQp qp = RandomFeasibleQp(o, &x0);
    DualActiveSetSolver solver = MakeSolver(qp);
    ASSERT_EQ(solver.Solve(qp), SolveStatus::kSolved);
    ExpectKkt(qp, solver, 1e-6, &x0);
  }
}

INSTANTIATE_TEST_SUITE_P(
    SizesAndConditionings, DualActiveSetKktTest,
    ::testing::Values(KktCase{1, 1, 1.0, 1.0, 0.0, 0, 1.0},  // scalar
                      KktCase{2, 0, 1e1, 1.0, 0.0, 0, 1.0},  // bounds only
                      KktCase{5, 3, 1e2, 1.0, 0.0, 0, 0.5}, KktCase{10, 20, 1e3, 0.5, 0.1, 0, 0.5},
                      KktCase{20, 10, 1e6, 1.0, 0.3, 0, 0.0},     // many equalities
                      KktCase{30, 60, 1e4, 0.1, 0.1, 5, 0.5},     // sparse, duplicate rows
                      KktCase{40, 40, 1e8, 0.3, 0.0, 8, 1.0},     // ill-conditioned
                      KktCase{60, 100, 1e3, 0.05, 0.05, 0, 1.0},  // MPC-like shape
                      KktCase{120, 200, 1e5, 0.03, 0.05, 10, 0.5},
                      KktCase{25, 80, 1e2, 1.0, 0.0, 20, 1.0}),  // m ≫ n, many duplicates
    [](const ::testing::TestParamInfo<KktCase>& info) {          // n and m tell the cases apart
      return "n" + std::to_string(info.param.n) + "_m" + std::to_string(info.param.m);
    });

TEST(DualActiveSetTest, DuplicateEqualityRowsAndActiveBounds) {
  // x0 + x1 = 1 twice (dependent but consistent), x0 ≤ 0.1 active; min ½‖x − (1, 1)‖².
  DenseQp qp(2, 2);
  qp.H.setIdentity();
  qp.g << -1.0, -1.0;
  qp.A << 1.0, 1.0, 1.0, 1.0;
  qp.lbA << 1.0, 1.0;
  qp.ubA << 1.0, 1.0;
  qp.ub[0] = 0.1;
  DualActiveSetSolver solver = MakeSolver(qp);
  ASSERT_EQ(solver.Solve(qp), SolveStatus::kSolved);
  EXPECT_NEAR(solver.x()[0], 0.1, 1e-12);
  EXPECT_NEAR(solver.x()[1], 0.9, 1e-12);
  ExpectKkt(qp, solver, 1e-9);
}

TEST(DualActiveSetTest, ActiveSetOfFullRank) {
  // As many active constraints as variables: the vertex x = (1, 2, 3).
  DenseQp qp(3, 2);
  qp.H = Eigen::Matrix3d::Identity() * 2.0;
  qp.g << -10.0, -10.0, -10.0;
  qp.A << 1.0, 1.0, 0.0, 0.0, 1.0, 1.0;
  qp.ubA << 3.0, 5.0;
  qp.ub[0] = 1.0;
  DualActiveSetSolver solver = MakeSolver(qp);
  ASSERT_EQ(solver.Solve(qp), SolveStatus::kSolved);
  EXPECT_NEAR(solver.x()[0], 1.0, 1e-12);
  EXPECT_NEAR(solver.x()[1], 2.0, 1e-12);
  EXPECT_NEAR(solver.x()[2], 3.0, 1e-12);
  EXPECT_EQ(solver.num_active(), 3);
  ExpectKkt(qp, solver, 1e-9);
}

TEST(DualActiveSetTest, DetectsInfeasibleRows) {
  DenseQp qp(2, 2);
  qp.H.setIdentity();
  qp.A << 1.0, 1.0, 1.0, 1.0;
  qp.lbA[0] = 2.0;  // x0 + x1 ≥ 2
  qp.ubA[1] = 1.0;  // x0 + x1 ≤ 1
  DualActiveSetSolver solver = MakeSolver(qp);
  EXPECT_EQ(solver.Solve(qp), SolveStatus::kPrimalInfeasible);
  EXPECT_TRUE(solver.x().allFinite());
}

TEST(DualActiveSetTest, DetectsInfeasibleBoundsAgainstRows) {
  DenseQp qp(3, 1);
  qp.H.setIdentity();
  qp.g << 1.0, -2.0, 0.5;
  qp.A << 1.0, 1.0, 1.0;
  qp.lbA[0] = 3.5;  // sum ≥ 3.5 but each x ≤ 1
  qp.ub.setOnes();
  DualActiveSetSolver solver = MakeSolver(qp);
  EXPECT_EQ(solver.Solve(qp), SolveStatus::kPrimalInfeasible);
}

TEST(DualActiveSetTest, DetectsInconsistentEqualities) {
  DenseQp qp(3, 3);
  qp.H.setIdentity();
  qp.A << 1.0, 0.0, 1.0, 0.0, 1.0, 1.0, 1.0, 1.0, 2.0;  // row 3 = row 1 + row 2
  qp.lbA << 1.0, 1.0, 3.0;                              // but 1 + 1 ≠ 3
  qp.ubA = qp.lbA;
  DualActiveSetSolver solver = MakeSolver(qp);
  EXPECT_EQ(solver.Solve(qp), SolveStatus::kPrimalInfeasible);
}

TEST(DualActiveSetTest, DetectsZeroRowWithExcludedZero) {
  DenseQp qp(2, 1);
  qp.H.setIdentity();
  qp.lbA[0] = 1.0;  // 0·x ≥ 1
  DualActiveSetSolver solver = MakeSolver(qp);
  EXPECT_EQ(solver.Solve(qp), SolveStatus::kPrimalInfeasible);
}

TEST(DualActiveSetTest, RejectsNonFiniteInput) {
  RandomQpOptions o;
  o.n = 4;
  o.m = 3;
  const DenseQp good = RandomFeasibleQp(o);
  DualActiveSetSolver solver = MakeSolver(good);
  ASSERT_EQ(solver.Solve(good), SolveStatus::kSolved);
  auto expect_rejected = [&](DenseQp qp) {
    EXPECT_EQ(solver.Solve(qp), SolveStatus::kNonFiniteInput);
    EXPECT_TRUE(solver.x().isZero());
    EXPECT_EQ(solver.x().size(), 4);
  };
  DenseQp qp = good;
  qp.H(1, 2) = kNaN;
  expect_rejected(qp);
  qp = good;
  qp.g[3] = std::numeric_limits<double>::infinity();
  expect_rejected(qp);
  qp = good;
  qp.A(2, 0) = kNaN;
  expect_rejected(qp);
  qp = good;
  qp.lbA[1] = kNaN;
  expect_rejected(qp);
  qp = good;
  qp.ub[0] = kNaN;
  expect_rejected(qp);
}

TEST(DualActiveSetTest, RejectsNonFiniteEntriesOfASparseA) {
  // The compression of a sparse A skips blocks of rows whose entries are all zero with a
  // SIMD test: a lone NaN or ±inf in such a block (every row and column tried) must still
  // be seen, and entries −0.0 must count as zeros.
  bench::TrotQpOptions o;
  o.horizon = 4;  // n = 24, m = 40
  const DenseQp good = bench::CondensedTrotQp(o);
  DualActiveSetSettings cold;
  cold.common.warm_start = false;
  DualActiveSetSolver solver = MakeSolver(good, cold);
  ASSERT_EQ(solver.Solve(good), SolveStatus::kSolved);
  const Eigen::VectorXd x_good = solver.x();
  for (const double bad :
       {kNaN, std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()}) {
    for (int i = 0; i < good.num_constraints(); ++i) {
      for (int j = 0; j < good.num_variables(); j += 5) {
        DenseQp qp = good;
        qp.A(i, j) = bad;
        ASSERT_EQ(solver.Solve(qp), SolveStatus::kNonFiniteInput)
            << "A(" << i << ", " << j << ") = " << bad;
      }
    }
  }
  DenseQp signed_zeros = good;
  for (int k = 0; k < signed_zeros.A.size(); ++k) {
    if (signed_zeros.A.data()[k] == 0.0 && k % 3 == 0) signed_zeros.A.data()[k] = -0.0;
  }
  ASSERT_EQ(solver.Solve(signed_zeros), SolveStatus::kSolved);
  EXPECT_LE((solver.x() - x_good).cwiseAbs().maxCoeff(), 1e-12);
  ExpectKkt(signed_zeros, solver, 1e-6);
}

TEST(DualActiveSetTest, APatternThatChangesBetweenSolvesIsReadAfresh) {
  // The solver keeps the sparsity pattern of A from the previous solve while it holds; a
  // nonzero moved (same count), one added, and the original again must give what a new
  // solver gives, bit for bit.
  bench::TrotQpOptions o;
  o.horizon = 4;
  const DenseQp base = bench::CondensedTrotQp(o);
  DenseQp moved = base, added = base;
  int zr = -1, zc = -1, nr = -1, nc = -1;  // a zero and a nonzero entry of A
  for (int j = 0; j < base.num_variables(); ++j)
    for (int i = 0; i < base.num_constraints(); ++i) {
      if (base.A(i, j) == 0.0 && zr < 0) zr = i, zc = j;
      if (base.A(i, j) != 0.0 && nr < 0) nr = i, nc = j;
    }
  ASSERT_GE(zr, 0);
  ASSERT_GE(nr, 0);
  // A large entry: its row binds at the solution, so a stale pattern would show in x.
  moved.A(zr, zc) = 50.0;
  moved.A(nr, nc) = 0.0;
  added.A(zr, zc) = 50.0;
  DualActiveSetSettings cold;
  cold.common.warm_start = false;
  DualActiveSetSolver reused = MakeSolver(base, cold);
  for (const DenseQp* qp : std::vector<const DenseQp*>{&base, &moved, &added, &base}) {
    DualActiveSetSolver fresh = MakeSolver(*qp, cold);
    ASSERT_EQ(reused.Solve(*qp), SolveStatus::kSolved);
    ASSERT_EQ(fresh.Solve(*qp), SolveStatus::kSolved);
    EXPECT_EQ(reused.info().iterations, fresh.info().iterations);
    EXPECT_EQ(reused.info().objective, fresh.info().objective);
    EXPECT_EQ((reused.x() - fresh.x()).cwiseAbs().maxCoeff(), 0.0);
    ExpectKkt(*qp, reused, 1e-6);
  }
}

TEST(DualActiveSetTest, RejectsInvalidInput) {
  DenseQp qp(3, 2);
  qp.H.setIdentity();
  DualActiveSetSolver unset;
  EXPECT_EQ(unset.Solve(qp), SolveStatus::kInvalidInput);  // not set up
  DualActiveSetSolver solver;
  solver.Setup(2, 2);
  EXPECT_EQ(solver.Solve(qp), SolveStatus::kInvalidInput);  // n above max
  solver.Setup(3, 1);
  EXPECT_EQ(solver.Solve(qp), SolveStatus::kInvalidInput);  // m above max
  solver.Setup(3, 2);
  DenseQp bad = qp;
  bad.lb[0] = 1.0;
  bad.ub[0] = 0.0;
  EXPECT_EQ(solver.Solve(bad), SolveStatus::kInvalidInput);  // lb > ub
  bad = qp;
  bad.g.resize(2);
  EXPECT_EQ(solver.Solve(bad), SolveStatus::kInvalidInput);  // sizes
  bad = qp;
  bad.H(2, 2) = -1.0;
  EXPECT_EQ(solver.Solve(bad), SolveStatus::kInvalidInput);  // indefinite
  bad.H(2, 2) = 0.0;
  EXPECT_EQ(solver.Solve(bad), SolveStatus::kInvalidInput);  // semidefinite
  EXPECT_EQ(solver.Solve(qp), SolveStatus::kSolved);
}

TEST(DualActiveSetTest, RegularisationMakesSemidefiniteUsable) {
  // H = diag(1, 0) with x1 boxed: regularised, the solution is the box corner.
  DenseQp qp(2, 0);
  qp.H(0, 0) = 1.0;
  qp.g << -1.0, -1.0;
  qp.lb << -5.0, -2.0;
  qp.ub << 5.0, 2.0;
  DualActiveSetSettings settings;
  settings.hessian_regularization = 1e-8;
  DualActiveSetSolver solver = MakeSolver(qp, settings);
  ASSERT_EQ(solver.Solve(qp), SolveStatus::kSolved);
  EXPECT_NEAR(solver.x()[0], 1.0, 1e-6);
  EXPECT_NEAR(solver.x()[1], 2.0, 1e-12);
}

TEST(DualActiveSetTest, EveryInvalidSettingHasItsOwnMessage) {
  auto messages_of = [](auto mutate) {
    DualActiveSetSettings s;
    mutate(s);
    return s.Validate();
  };
  EXPECT_TRUE(DualActiveSetSettings{}.Validate().empty());
  struct Case {
    const char* field;
    void (*mutate)(DualActiveSetSettings&);
  };
  const Case cases[] = {
      {"common.eps_abs", [](DualActiveSetSettings& s) { s.common.eps_abs = 0.0; }},
      {"common.eps_abs", [](DualActiveSetSettings& s) { s.common.eps_abs = kNaN; }},
      {"common.eps_rel", [](DualActiveSetSettings& s) { s.common.eps_rel = -1.0; }},
      {"common.max_iterations", [](DualActiveSetSettings& s) { s.common.max_iterations = 0; }},
      {"dependency_tolerance", [](DualActiveSetSettings& s) { s.dependency_tolerance = 0.0; }},
      {"dependency_tolerance", [](DualActiveSetSettings& s) { s.dependency_tolerance = 0.5; }},
      {"hessian_regularization",
       [](DualActiveSetSettings& s) { s.hessian_regularization = -1e-9; }},
      {"hessian_regularization",
       [](DualActiveSetSettings& s) {
         s.hessian_regularization = std::numeric_limits<double>::infinity();
       }},
      {"min_pivot", [](DualActiveSetSettings& s) { s.min_pivot = -1.0; }},
  };
  for (const Case& c : cases) {
    const auto messages = messages_of(c.mutate);
    ASSERT_EQ(messages.size(), 1u) << c.field;
    EXPECT_NE(messages[0].find(c.field), std::string::npos) << messages[0];
  }
  DualActiveSetSettings all;
  all.common.eps_abs = -1.0;
  all.common.max_iterations = -3;
  all.min_pivot = 1.0;
  EXPECT_EQ(all.Validate().size(), 3u);
  try {
    DualActiveSetSolver solver(all);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("common.max_iterations must be >= 1, got -3"),
              std::string::npos)
        << e.what();
  }
  DualActiveSetSolver solver;
  EXPECT_THROW(solver.set_settings(all), std::invalid_argument);
  EXPECT_THROW(solver.Setup(0, 3), std::invalid_argument);
  EXPECT_THROW(solver.Setup(3, -1), std::invalid_argument);
}

TEST(DualActiveSetTest, MaxIterationsIsReported) {
  RandomQpOptions o;
  o.n = 20;
  o.m = 40;
  const DenseQp qp = RandomFeasibleQp(o);
  DualActiveSetSettings settings;
  settings.common.max_iterations = 1;
  DualActiveSetSolver solver = MakeSolver(qp, settings);
  EXPECT_EQ(solver.Solve(qp), SolveStatus::kMaxIterations);
  EXPECT_EQ(solver.info().iterations, 1);
  EXPECT_TRUE(solver.x().allFinite());
}

TEST(DualActiveSetTest, WarmStartGivesSameSolutionInFewerIterations) {
  for (unsigned seed = 1; seed <= 5; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    RandomQpOptions o;
    o.n = 40;
    o.m = 80;
    o.density = 0.2;
    o.seed = seed;
    const DenseQp qp = RandomFeasibleQp(o);
    DenseQp perturbed = qp;
    std::mt19937 rng(seed);
    std::normal_distribution<double> normal(0.0, 1e-3);
    for (int i = 0; i < o.n; ++i) perturbed.g[i] += normal(rng);

    DualActiveSetSolver cold = MakeSolver(qp);
    DualActiveSetSettings cold_settings;
    cold_settings.common.warm_start = false;
    cold.set_settings(cold_settings);
    ASSERT_EQ(cold.Solve(perturbed), SolveStatus::kSolved);

    DualActiveSetSolver warm = MakeSolver(qp);
    ASSERT_EQ(warm.Solve(qp), SolveStatus::kSolved);
    ASSERT_GT(warm.num_active(), 0);
    ASSERT_EQ(warm.Solve(perturbed), SolveStatus::kSolved);
    EXPECT_LT((warm.x() - cold.x()).cwiseAbs().maxCoeff(), 1e-8);
    EXPECT_LT(warm.info().iterations, cold.info().iterations);
    ExpectKkt(perturbed, warm, 1e-6);
  }
}

TEST(DualActiveSetTest, WarmStartFromWrongWorkingSetStillOptimal) {
  RandomQpOptions o;
  o.n = 15;
  o.m = 30;
  o.seed = 42;
  const DenseQp qp = RandomFeasibleQp(o);
  DualActiveSetSolver reference = MakeSolver(qp);
  ASSERT_EQ(reference.Solve(qp), SolveStatus::kSolved);
  DualActiveSetSolver solver = MakeSolver(qp);
  // Every row held at its upper bound, every bound at its lower: mostly wrong.
  std::vector<ConstraintState> guess(o.n + o.m, ConstraintState::kUpper);
  for (int j = 0; j < o.n; ++j) guess[j] = ConstraintState::kLower;
  solver.SetWorkingSet(guess);
  ASSERT_EQ(solver.Solve(qp), SolveStatus::kSolved);
  EXPECT_LT((solver.x() - reference.x()).cwiseAbs().maxCoeff(), 1e-8);
  ExpectKkt(qp, solver, 1e-6);
  EXPECT_THROW(solver.SetWorkingSet(std::vector<ConstraintState>(o.n + o.m + 1)),
               std::invalid_argument);
}

TEST(DualActiveSetTest, SmallerProblemsThanSetUpAndSizeChanges) {
  DualActiveSetSolver solver;
  solver.Setup(50, 80);
  for (int n : {50, 12, 33}) {
    RandomQpOptions o;
    o.n = n;
    o.m = n + n / 2;
    o.seed = static_cast<unsigned>(n);
    Eigen::VectorXd x0;
    const DenseQp qp = RandomFeasibleQp(o, &x0);
    ASSERT_EQ(solver.Solve(qp), SolveStatus::kSolved);  // warm start ignored: size differs
    EXPECT_EQ(solver.x().size(), n);
    EXPECT_EQ(solver.y().size(), o.m);
    ExpectKkt(qp, solver, 1e-6, &x0);
  }
}

TEST(DualActiveSetTest, SolveDoesNotAllocate) {
  RandomQpOptions o;
  o.n = 60;
  o.m = 100;
  o.density = 0.05;
  const DenseQp qp = RandomFeasibleQp(o);
  DenseQp perturbed = qp;
  perturbed.g *= 1.01;
  DualActiveSetSolver solver = MakeSolver(qp);
  ASSERT_EQ(solver.Solve(qp), SolveStatus::kSolved);  // warm-up
  {
    quadmpc::testing::AllocationCounter counter;
    const SolveStatus status = solver.Solve(perturbed);  // warm
    EXPECT_EQ(counter.count(), 0);
    EXPECT_EQ(status, SolveStatus::kSolved);
  }
  const std::vector<ConstraintState> shifted = solver.working_set();  // e.g. an MPC's shift
  {
    quadmpc::testing::AllocationCounter counter;
    solver.SetWorkingSet(shifted);
    const SolveStatus status = solver.Solve(qp);  // warm from a given working set
    EXPECT_EQ(counter.count(), 0);
    EXPECT_EQ(status, SolveStatus::kSolved);
  }
  DualActiveSetSettings cold;
  cold.common.warm_start = false;
  solver.set_settings(cold);
  {
    quadmpc::testing::AllocationCounter counter;
    const SolveStatus status = solver.Solve(qp);  // cold
    EXPECT_EQ(counter.count(), 0);
    EXPECT_EQ(status, SolveStatus::kSolved);
  }
  // A large problem takes the Cholesky's wide-panel path: still no allocation.
  o.n = 300;
  o.m = 400;
  const DenseQp big = RandomFeasibleQp(o);
  solver.Setup(300, 400);
  ASSERT_EQ(solver.Solve(big), SolveStatus::kSolved);
  {
    quadmpc::testing::AllocationCounter counter;
    const SolveStatus status = solver.Solve(big);
    EXPECT_EQ(counter.count(), 0);
    EXPECT_EQ(status, SolveStatus::kSolved);
  }
}

TEST(DualActiveSetTest, CondensedTrotQpsSatisfyKktAndWarmStartHelps) {
  // MPC-shaped problems (12-state SRB, 2 stance legs, friction pyramid, f_z limits) from
  // gentle to hard (f_z limits binding over much of the horizon), N = 10 and 40.
  for (int horizon : {10, 40}) {
    for (double disturbance : {1.0, 6.0, 10.0}) {
      SCOPED_TRACE("N " + std::to_string(horizon) + " disturbance " + std::to_string(disturbance));
      bench::TrotQpOptions o;
      o.horizon = horizon;
      o.disturbance = disturbance;
      o.yaw_rate = 0.3 * disturbance;
      const DenseQp qp = bench::CondensedTrotQp(o);
      EXPECT_EQ(qp.num_variables(), 6 * horizon);
      EXPECT_EQ(qp.num_constraints(), 10 * horizon);
      DualActiveSetSettings cold_settings;
      cold_settings.common.warm_start = false;
      DualActiveSetSolver cold = MakeSolver(qp, cold_settings);
      ASSERT_EQ(cold.Solve(qp), SolveStatus::kSolved);
      // Residuals relative to the problem's scale (forces ~100 N, H entries ~1e-2..1e2).
      const KktResiduals r = ComputeKktResiduals(qp, cold.x(), cold.y(), cold.z());
      EXPECT_LE(r.primal, 1e-6);
      EXPECT_LE(r.dual, 1e-6 * (1.0 + qp.g.cwiseAbs().maxCoeff()));
      EXPECT_LE(r.complementarity, 1e-6);
      // The next tick: slightly different state error; warm start from this tick.
      o.disturbance *= 1.02;
      o.yaw0 += 0.01;
      const DenseQp next = bench::CondensedTrotQp(o);
      DualActiveSetSolver warm = MakeSolver(qp);
      ASSERT_EQ(warm.Solve(qp), SolveStatus::kSolved);
      ASSERT_EQ(warm.Solve(next), SolveStatus::kSolved);
      ASSERT_EQ(cold.Solve(next), SolveStatus::kSolved);
      EXPECT_LT((warm.x() - cold.x()).cwiseAbs().maxCoeff(),
                1e-7 * (1.0 + cold.x().cwiseAbs().maxCoeff()));
      EXPECT_LE(warm.info().iterations, cold.info().iterations);
      if (cold.info().iterations > 3) { EXPECT_LT(warm.info().iterations, cold.info().iterations); }
    }
  }
}

}  // namespace
}  // namespace quadmpc::qp
