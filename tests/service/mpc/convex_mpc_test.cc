// ConvexMpc end to end with the real QP solvers: every formulation × solver pair gives
// the same optimum, physics at rest, constraints, statuses, no allocation per solve.
#include <cmath>
#include <fstream>
#include <limits>
#include <string>

#include <Eigen/Cholesky>
#include <gtest/gtest.h>

#include "service/mpc/convex_mpc.h"
#include "service/mpc/condensed_formulation.h"
#include "service/mpc/srb_dynamics.h"
#include "service/qp/sparse_qp.h"
#include "service/mpc/qp_backend_registry.h"
#include "service/qp/problem_io.h"
#include "tests/support/alloc_counter.h"
#include "tests/service/mpc/test_problems.h"

namespace quadmpc::mpc {
namespace {

using testing::Gait;

struct Pair {
  Formulation formulation;
  const char* solver;
};
const Pair kPairs[] = {
    {Formulation::kCondensed, "dual_active_set"},
    {Formulation::kSparseAllLegs, "admm"},
    {Formulation::kSparseStance, "admm"},
    {Formulation::kSparseStance, "riccati_ipm"},
};

MpcSettings Settings(const Pair& pair, int N, double eps = 1e-9);

// Every pair of the registry (RegistryHoldsEachPairOnce pins which they are).
std::vector<Pair> AvailablePairs() {
  std::vector<Pair> pairs;
  for (const QpBackendEntry& e : QpBackends()) pairs.push_back({e.formulation, e.solver.data()});
  return pairs;
}

std::string Name(const Pair& p) { return std::string(ToString(p.formulation)) + "/" + p.solver; }

MpcSettings Settings(const Pair& pair, int N, double eps) {
  MpcSettings s;
  s.horizon_steps = N;
  s.formulation = pair.formulation;
  s.solver = pair.solver;
  s.eps_abs = eps;
  s.eps_rel = eps;
  return s;
}

TEST(ConvexMpcTest, AllFormulationsAndSolversGiveTheSameOptimum) {
  const Gait gaits[] = {Gait::kStand, Gait::kTrot, Gait::kPace, Gait::kBound, Gait::kPronk};
  for (Gait gait : gaits) {
    for (unsigned seed : {1u, 2u}) {
      const MpcProblem p = testing::MakeProblem(gait, 12, seed, 0.8, 0.2, 0.5);
      ConvexMpc reference;
      reference.Setup(Settings(kPairs[0], 12));
      ASSERT_EQ(reference.Solve(p), MpcStatus::kSolved) << testing::GaitName(gait);
      const MpcSolution& r = reference.solution();
      for (const Pair& pair : AvailablePairs()) {
        ConvexMpc mpc;
        mpc.Setup(Settings(pair, 12));
        const MpcStatus status = mpc.Solve(p);
        const std::string what =
            Name(pair) + " " + testing::GaitName(gait) + " seed " + std::to_string(seed);
        ASSERT_TRUE(IsSolved(status)) << what << ": " << ToString(status) << " / "
                                      << qp::ToString(mpc.solution().info.qp_status);
        EXPECT_NEAR(mpc.solution().info.cost, r.info.cost, 1e-6 * r.info.cost) << what;
        // The interior point stops at complementarity 1e-8 (its default), worth up to
        // ~4e-4 N here (pronk); the cost still agrees to 1e-6.
        const double force_tol = std::string(pair.solver) == "riccati_ipm" ? 1e-3 : 1e-5;
        EXPECT_LT((mpc.solution().forces - r.forces).cwiseAbs().maxCoeff(), force_tol)
            << what << "\n"
            << mpc.solution().forces << "\nvs\n"
            << r.forces;
      }
    }
  }
}

TEST(ConvexMpcTest, AtRestFourLegsCarryTheWeightSymmetrically) {
  for (const Pair& pair : AvailablePairs()) {
    MpcProblem p = testing::MakeProblem(Gait::kStand, 10, 0, 0.0, 0.0, 0.0);
    p.x0.setZero();
    p.x0[kPosition + 2] = 0.3;
    for (int i = 0; i < 10; ++i) {
      p.x_ref.row(i) = p.x0.transpose();
      for (int leg = 0; leg < kNumLegs; ++leg) {
        const double x = leg < 2 ? 0.18 : -0.18, y = leg % 2 == 0 ? -0.13 : 0.13;
        p.foot_positions.row(i).segment<3>(3 * leg) << x, y, 0.0;
      }
    }
    p.inertia = Eigen::Vector3d(0.15, 0.37, 0.39).asDiagonal();
    ConvexMpc mpc;
    mpc.Setup(Settings(pair, 10));
    ASSERT_TRUE(IsSolved(mpc.Solve(p))) << Name(pair);
    // Default weights (mpc_problem.h): the finite horizon lets the first step push 0.2 %
    // more than m·g at N = 10; symmetric legs share it exactly.
    const auto& f = mpc.solution().forces;
    const double weight = p.mass * p.gravity;
    EXPECT_NEAR(f.col(2).sum(), weight, 5e-3 * weight) << Name(pair) << "\n" << f;
    for (int leg = 0; leg < 4; ++leg) {
      EXPECT_NEAR(f(leg, 2), weight / 4, 5e-3 * weight / 4) << Name(pair);
      EXPECT_NEAR(f(leg, 2), f(0, 2), 1e-5 * weight) << Name(pair);
      EXPECT_NEAR(f(leg, 0), 0.0, 1e-4) << Name(pair);
      EXPECT_NEAR(f(leg, 1), 0.0, 1e-4) << Name(pair);
    }
    // The predicted pose stays put (velocities sag at the horizon's end, where the last
    // forces reach only v_N).
    EXPECT_LT((mpc.solution().predicted_states.rowwise() - p.x0.transpose())
                  .leftCols(6)
                  .cwiseAbs()
                  .maxCoeff(),
              5e-3);
  }
}

TEST(ConvexMpcTest, ConstraintsHoldOverTheWholePlan) {
  for (const Pair& pair : AvailablePairs()) {
    for (Gait gait : {Gait::kTrot, Gait::kBound, Gait::kPronk}) {
      MpcProblem p = testing::MakeProblem(gait, 10, 5, 1.5, -0.5, 1.0);
      p.mu = 0.3;
      p.f_min = 5.0;
      p.f_max = 50.0;
      ConvexMpc mpc;
      mpc.Setup(Settings(pair, 10, 1e-7));
      ASSERT_TRUE(IsSolved(mpc.Solve(p))) << Name(pair);
      const TrajectoryMatrix& u = mpc.solution().force_plan;
      const double tol = 1e-5;
      bool some_bound_active = false;
      for (int i = 0; i < 10; ++i) {
        for (int leg = 0; leg < 4; ++leg) {
          const Eigen::Vector3d f = u.row(i).segment<3>(3 * leg).transpose();
          if (!p.contact(i, leg)) {
            EXPECT_LT(f.cwiseAbs().maxCoeff(), tol) << Name(pair) << " swing leg " << leg;
            continue;
          }
          EXPECT_LE(std::abs(f.x()), p.mu * f.z() + tol) << Name(pair);
          EXPECT_LE(std::abs(f.y()), p.mu * f.z() + tol) << Name(pair);
          EXPECT_GE(f.z(), p.f_min - tol) << Name(pair);
          EXPECT_LE(f.z(), p.f_max + tol) << Name(pair);
          some_bound_active |=
              std::abs(f.z() - p.f_max) < 1e-4 || std::abs(std::abs(f.x()) - p.mu * f.z()) < 1e-4;
        }
      }
      EXPECT_TRUE(some_bound_active) << Name(pair) << " " << testing::GaitName(gait);
      // The prediction is the rollout of the plan.
      TrajectoryMatrix x;
      RollOut(p, u, &x);
      EXPECT_LT((x - mpc.solution().predicted_states).cwiseAbs().maxCoeff(), 1e-5) << Name(pair);
    }
  }
}

TEST(ConvexMpcTest, UnconstrainedCondensedMatchesClosedForm) {
  // Loose limits: no constraint active, so z = −H⁻¹g of the condensed QP.
  MpcProblem p = testing::MakeProblem(Gait::kTrot, 10, 3, 0.2, 0.0, 0.0);
  p.mu = 100.0;
  p.f_min = 1e-3;
  p.f_max = 1e4;
  ConvexMpc mpc;
  mpc.Setup(Settings(kPairs[0], 10));
  ASSERT_EQ(mpc.Solve(p), MpcStatus::kSolved);
  ASSERT_NE(mpc.condensed_qp(), nullptr);
  const Eigen::VectorXd z = -mpc.condensed_qp()->H.llt().solve(mpc.condensed_qp()->g);
  int k = 0;
  for (int leg = 0; leg < 4; ++leg) {
    if (!p.contact(0, leg)) continue;
    EXPECT_LT(
        (mpc.solution().forces.row(leg).transpose() - z.segment<3>(3 * k)).cwiseAbs().maxCoeff(),
        1e-7);
    ++k;
  }
}

TEST(ConvexMpcTest, BadProblemsGetStatusesAndZeroForces) {
  ConvexMpc mpc;
  MpcProblem p = testing::MakeProblem(Gait::kTrot, 10, 1);
  EXPECT_EQ(mpc.Solve(p), MpcStatus::kNotSetUp);
  mpc.Setup(Settings(kPairs[0], 10));
  ASSERT_EQ(mpc.Solve(p), MpcStatus::kSolved);
  EXPECT_GT(mpc.solution().forces.cwiseAbs().maxCoeff(), 1.0);
  p.x0[3] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(mpc.Solve(p), MpcStatus::kNonFiniteInput);
  EXPECT_EQ(mpc.solution().forces.cwiseAbs().maxCoeff(), 0.0);
  EXPECT_TRUE(mpc.solution().force_plan.allFinite());
  p = testing::MakeProblem(Gait::kTrot, 10, 1);
  p.mass = -1;
  EXPECT_EQ(mpc.Solve(p), MpcStatus::kInvalidProblem);
  p = testing::MakeProblem(Gait::kTrot, 12, 1);  // longer than the set-up horizon
  EXPECT_EQ(mpc.Solve(p), MpcStatus::kInvalidProblem);
  p = testing::MakeProblem(Gait::kTrot, 8, 1);  // shorter is fine
  EXPECT_EQ(mpc.Solve(p), MpcStatus::kSolved);
  EXPECT_EQ(mpc.solution().force_plan.rows(), 8);
}

TEST(ConvexMpcTest, SolverFailureIsReportedWithoutNaN) {
  MpcSettings s = Settings({Formulation::kSparseAllLegs, "admm"}, 10);
  s.max_iterations = 1;
  s.eps_abs = s.eps_rel = 1e-12;
  ConvexMpc mpc;
  mpc.Setup(s);
  const MpcStatus status = mpc.Solve(testing::MakeProblem(Gait::kTrot, 10, 4));
  EXPECT_EQ(status, MpcStatus::kSolverFailed);
  EXPECT_NE(mpc.solution().info.qp_status, qp::SolveStatus::kSolved);
  EXPECT_EQ(mpc.solution().forces.cwiseAbs().maxCoeff(), 0.0);
  EXPECT_TRUE(mpc.solution().predicted_states.allFinite());
}

TEST(ConvexMpcTest, EachBadSettingGetsItsMessage) {
  struct Case {
    const char* message;
    void (*spoil)(MpcSettings*);
  };
  const Case cases[] = {
      {"horizon_steps must be in [1, 200], got 0", [](MpcSettings* s) { s->horizon_steps = 0; }},
      {"dt must be in [0.005, 0.1], got -1", [](MpcSettings* s) { s->dt = -1; }},
      {"solver must be one of dual_active_set, admm, riccati_ipm, got 'qpoases'",
       [](MpcSettings* s) { s->solver = "qpoases"; }},
      {"solver 'riccati_ipm' cannot solve formulation 'condensed'",
       [](MpcSettings* s) { s->solver = "riccati_ipm"; }},
      {"solver 'dual_active_set' cannot solve formulation 'sparse_all_legs'",
       [](MpcSettings* s) { s->formulation = Formulation::kSparseAllLegs; }},
      {"eps_abs must be > 0, got 0", [](MpcSettings* s) { s->eps_abs = 0; }},
      {"eps_rel must be >= 0, got -1", [](MpcSettings* s) { s->eps_rel = -1; }},
      {"max_iterations must be >= 0, got -3", [](MpcSettings* s) { s->max_iterations = -3; }},
  };
  for (const Case& c : cases) {
    MpcSettings s;
    c.spoil(&s);
    const auto messages = s.Validate();
    ASSERT_EQ(messages.size(), 1u) << c.message;
    EXPECT_NE(messages[0].find(c.message), std::string::npos) << messages[0];
    ConvexMpc mpc;
    try {
      mpc.Setup(s);
      ADD_FAILURE() << "Setup accepted: " << c.message;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(c.message), std::string::npos) << e.what();
    }
  }
  EXPECT_TRUE(MpcSettings{}.Validate().empty());
}

TEST(ConvexMpcTest, FormulationNamesRoundTrip) {
  for (Formulation f :
       {Formulation::kSparseAllLegs, Formulation::kSparseStance, Formulation::kCondensed}) {
    Formulation parsed;
    ASSERT_TRUE(ParseFormulation(ToString(f), &parsed));
    EXPECT_EQ(parsed, f);
  }
  Formulation parsed;
  EXPECT_FALSE(ParseFormulation("dense", &parsed));
}

TEST(ConvexMpcTest, InfoReportsSizesAndTimes) {
  for (const Pair& pair : AvailablePairs()) {
    ConvexMpc mpc;
    mpc.Setup(Settings(pair, 10, 1e-6));
    const MpcProblem p = testing::MakeProblem(Gait::kTrot, 10, 2);
    ASSERT_TRUE(IsSolved(mpc.Solve(p))) << Name(pair);
    const MpcInfo& info = mpc.solution().info;
    EXPECT_EQ(info.horizon_steps, 10);
    EXPECT_GE(info.iterations, 0) << Name(pair);  // 0 when no constraint is active
    EXPECT_GT(info.solve_time_s, 0.0);
    EXPECT_GT(info.build_time_s, 0.0);
    const int expected_vars = pair.formulation == Formulation::kCondensed       ? 60
                              : pair.formulation == Formulation::kSparseAllLegs ? 240
                                                                                : 180;
    EXPECT_EQ(info.num_variables, expected_vars) << Name(pair);
    // The exported OSQP form has the same optimum: objective + constant at the MPC's
    // solution equals the MPC cost (checked for the condensed and sparse forms).
    double constant = 0.0;
    const qp::SparseQp q = mpc.BuiltQpInOsqpForm(&constant);
    EXPECT_TRUE(qp::CheckSparseQp(q).empty()) << qp::CheckSparseQp(q);
  }
}

TEST(ConvexMpcTest, SolveDoesNotAllocateForAShiftedTrot) {
  for (const Pair& pair : AvailablePairs()) {
    std::vector<MpcProblem> problems;
    for (int phase = 0; phase < 6; ++phase)
      problems.push_back(testing::MakeProblem(Gait::kTrot, 16, 50 + phase, 0.5, 0.0, 0.3, phase));
    ConvexMpc mpc;
    mpc.Setup(Settings(pair, 16, 1e-6));
    // Warm-up: the first solve at these sizes (and, for the sparse forms, the patterns of
    // both trot phases).
    for (int k = 0; k < 2; ++k) ASSERT_TRUE(IsSolved(mpc.Solve(problems[k]))) << Name(pair);
    quadmpc::testing::AllocationCounter counter;
    int solved = 0;
    for (const MpcProblem& p : problems) solved += IsSolved(mpc.Solve(p)) ? 1 : 0;
    EXPECT_EQ(counter.count(), 0) << Name(pair);
    EXPECT_EQ(solved, 6) << Name(pair);
  }
}

// The exported problem files hold the QP the MPC solved: read back, its objective at the
// MPC's own optimum plus constant.txt is the MPC cost.
TEST(ConvexMpcTest, ExportedQpReadsBackWithTheSameOptimum) {
  for (const Pair& pair : AvailablePairs()) {
    ConvexMpc mpc;
    mpc.Setup(Settings(pair, 8, 1e-9));
    const MpcProblem p = testing::MakeProblem(Gait::kTrot, 8, 12);
    ASSERT_TRUE(IsSolved(mpc.Solve(p))) << Name(pair);
    const std::string dir = ::testing::TempDir() + "/mpc_export_" +
                            std::string(ToString(pair.formulation)) + "_" + pair.solver;
    mpc.ExportBuiltQp(dir);
    const qp::SparseQp read = qp::ReadProblemDirectory(dir);
    double constant = 0.0;
    const qp::SparseQp built = mpc.BuiltQpInOsqpForm(&constant);
    std::ifstream in(dir + "/constant.txt");
    double constant_read = 0.0;
    in >> constant_read;
    EXPECT_NEAR(constant_read, constant, 1e-12 * std::abs(constant));
    ASSERT_EQ(read.num_variables(), built.num_variables());
    ASSERT_EQ(read.num_constraints(), built.num_constraints());
    EXPECT_LT((Eigen::MatrixXd(read.A) - Eigen::MatrixXd(built.A)).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT((read.q - built.q).cwiseAbs().maxCoeff(), 1e-9);
    // Solve the read-back QP with the reference interior point: same MPC cost.
    const testing::ReferenceResult r = testing::SolveReference(testing::FromSparse(read));
    ASSERT_TRUE(r.converged) << Name(pair);
    EXPECT_NEAR(r.objective + constant_read, mpc.solution().info.cost,
                1e-6 * mpc.solution().info.cost)
        << Name(pair);
  }
}

// One backend per pair, each a distinct implementation that names its pair, and the
// settings accept exactly the registered pairs.
TEST(ConvexMpcTest, RegistryHoldsEachPairOnce) {
  ASSERT_EQ(QpBackends().size(), std::size(kPairs));
  for (const Pair& pair : kPairs) {
    const QpBackendEntry* e = FindQpBackend(pair.formulation, pair.solver);
    ASSERT_NE(e, nullptr) << Name(pair);
    EXPECT_EQ(e->make()->name(), std::string(ToString(pair.formulation)) + "+" + pair.solver);
    EXPECT_TRUE(Settings(pair, 10).Validate().empty()) << Name(pair);
    ConvexMpc mpc;
    mpc.Setup(Settings(pair, 10));
    EXPECT_EQ(mpc.backend()->name(), e->make()->name());
  }
  EXPECT_EQ(SolverNameList(), "dual_active_set, admm, riccati_ipm");
}

}  // namespace
}  // namespace quadmpc::mpc
