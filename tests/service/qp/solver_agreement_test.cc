// Every registered solver (solver_registry.h) on the same OSQP-form problems: each one
// that takes a problem must reach the KKT conditions and agree with the others
// (objective to 1e-6 relative, x to 1e-5). Solvers answering kUnsupported are skipped.
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "bench/qp/condensed_trot_qp.h"
#include "service/qp/problem_io.h"
#include "service/qp/solver_registry.h"
#include "tests/service/qp/random_qp.h"

namespace quadmpc::qp {
namespace {

struct NamedProblem {
  std::string name;
  SparseQp qp;
};

std::vector<NamedProblem> Problems() {
  std::vector<NamedProblem> problems;
  struct Shape {
    int n, m;
    double condition, density, equalities;
    int duplicates;
  };
  const Shape shapes[] = {{5, 0, 1e1, 1.0, 0.0, 0},
                          {8, 6, 1e2, 1.0, 0.2, 0},
                          {20, 30, 1e3, 0.3, 0.1, 3},
                          {40, 60, 1e2, 0.1, 0.05, 0},
                          {30, 10, 1e4, 1.0, 0.3, 0}};
  unsigned seed = 11;
  for (const Shape& s : shapes) {
    testing::RandomQpOptions o;
    o.n = s.n;
    o.m = s.m;
    o.condition = s.condition;
    o.density = s.density;
    o.equality_fraction = s.equalities;
    o.duplicate_rows = s.duplicates;
    o.seed = seed++;
    problems.push_back({"random n=" + std::to_string(s.n) + " m=" + std::to_string(s.m),
                        ToSparseQp(testing::RandomFeasibleQp(o))});
  }
  bench::TrotQpOptions trot;
  trot.horizon = 10;
  trot.disturbance = 6.0;
  trot.yaw_rate = 1.8;
  problems.push_back({"condensed trot N=10", ToSparseQp(bench::CondensedTrotQp(trot))});
  return problems;
}

TEST(SolverAgreementTest, AllSolversAgreeOnFeasibleProblems) {
  ASSERT_FALSE(RegisteredSolvers().empty());
  SolveOptions options;
  options.eps = 1e-8;
  options.max_iterations = 100000;
  for (const NamedProblem& problem : Problems()) {
    SCOPED_TRACE(problem.name);
    const SparseQp& qp = problem.qp;
    bool have_reference = false;
    std::string reference_name;
    SparseSolveResult reference;
    int solved = 0;
    for (const RegisteredSolver& solver : RegisteredSolvers()) {
      SCOPED_TRACE(solver.name);
      const SparseSolveResult r = solver.solve(qp, options);
      if (r.info.status == SolveStatus::kUnsupported) continue;
      ASSERT_EQ(r.info.status, SolveStatus::kSolved) << ToString(r.info.status);
      ASSERT_EQ(r.x.size(), qp.num_variables());
      ASSERT_EQ(r.y.size(), qp.num_constraints());
      ++solved;
      const KktResiduals kkt = ComputeKktResiduals(qp, r.x, r.y);
      const double scale = 1.0 + qp.q.cwiseAbs().maxCoeff();
      EXPECT_LE(kkt.primal, 1e-6);
      EXPECT_LE(kkt.dual, 1e-6 * scale);
      EXPECT_LE(kkt.complementarity, 1e-6 * scale);
      const double objective = SparseObjective(qp, r.x);
      if (!have_reference) {
        have_reference = true;
        reference = r;
        reference_name = solver.name;
        continue;
      }
      const double reference_objective = SparseObjective(qp, reference.x);
      EXPECT_NEAR(objective, reference_objective, 1e-6 * (1.0 + std::abs(reference_objective)))
          << "vs " << reference_name;
      EXPECT_LT((r.x - reference.x).cwiseAbs().maxCoeff(),
                1e-5 * (1.0 + reference.x.cwiseAbs().maxCoeff()))
          << "vs " << reference_name;
    }
    EXPECT_GE(solved, 1);
  }
}

TEST(SolverAgreementTest, AllSolversDetectInfeasibility) {
  // x0 + x1 >= 2 and x0 + x1 <= 1.
  SparseQp qp;
  qp.P.resize(2, 2);
  qp.P.insert(0, 0) = 1.0;
  qp.P.insert(1, 1) = 1.0;
  qp.P.makeCompressed();
  qp.q.resize(2);
  qp.q << 1.0, -1.0;
  qp.A.resize(2, 2);
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j) qp.A.insert(i, j) = 1.0;
  qp.A.makeCompressed();
  qp.l.resize(2);
  qp.l << 2.0, -kInfinity;
  qp.u.resize(2);
  qp.u << kInfinity, 1.0;
  for (const RegisteredSolver& solver : RegisteredSolvers()) {
    const SparseSolveResult r = solver.solve(qp, SolveOptions{});
    if (r.info.status == SolveStatus::kUnsupported) continue;
    EXPECT_EQ(r.info.status, SolveStatus::kPrimalInfeasible) << solver.name;
  }
}

TEST(SolverAgreementTest, FindSolverByName) {
  for (const RegisteredSolver& solver : RegisteredSolvers()) {
    EXPECT_EQ(FindSolver(solver.name), &solver);
    EXPECT_FALSE(solver.description.empty());
  }
  EXPECT_EQ(FindSolver("no-such-solver"), nullptr);
  EXPECT_NE(FindSolver("dual_active_set"), nullptr);
}

}  // namespace
}  // namespace quadmpc::qp
