#include "service/qp/riccati_ipm.h"

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "bench/qp/a1_trot_problem.h"
#include "service/qp/admm.h"
#include "service/qp/ocp_to_sparse.h"
#include "tests/service/qp/sparse_test_problems.h"
#include "tests/support/alloc_counter.h"

namespace quadmpc::qp {
namespace {

using test_problems::RandomOcpQp;

RiccatiIpmSettings TightIpm() {
  RiccatiIpmSettings s;
  s.common.eps_abs = 1e-8;
  s.common.eps_rel = 0.0;
  s.eps_complementarity = 1e-11;
  return s;
}

// TightIpm() for the A1 trot QP, whose forces have R = 2e-5: a stationarity residual r
// leaves the inputs up to about r / R from the optimum, so inputs to 1e-5 need r ≲ 2e-10.
RiccatiIpmSettings TightTrotIpm() {
  RiccatiIpmSettings s = TightIpm();
  s.common.eps_abs = 1e-10;
  return s;
}

// Solves qp with `first` and with `other` (both must succeed) and expects the same
// inputs to 1e-5; iterations[0], iterations[1] get the two iteration counts.
void SolveBothWays(const OcpQp& qp, const RiccatiIpmSettings& first,
                   const RiccatiIpmSettings& other, const std::string& what, int iterations[2]) {
  RiccatiIpmSolver tight, second;
  tight.Setup(qp, first);
  second.Setup(qp, other);
  ASSERT_EQ(tight.Solve(qp), SolveStatus::kSolved) << what;
  ASSERT_EQ(second.Solve(qp), SolveStatus::kSolved) << what;
  iterations[0] = tight.info().iterations;
  iterations[1] = second.info().iterations;
  for (size_t k = 0; k < qp.stages.size(); ++k) {
    EXPECT_LT((tight.solution().u[k] - second.solution().u[k]).lpNorm<Eigen::Infinity>(), 1e-5)
        << what << " stage " << k;
  }
}

AdmmSettings TightAdmm() {
  AdmmSettings s;
  s.common.eps_abs = 1e-9;
  s.common.eps_rel = 0.0;
  s.common.max_iterations = 50000;
  return s;
}

// The IPM's OcpSolution as a SparseQp (x, y) pair through the converter's layout.
void ToSparse(const OcpQp& ocp, const OcpSparseLayout& layout, const OcpSolution& s,
              Eigen::VectorXd* x, Eigen::VectorXd* y) {
  x->setZero(layout.num_variables);
  y->setZero(layout.num_constraints);
  for (size_t k = 0; k < ocp.stages.size(); ++k) {
    x->segment(layout.x_offset[k], s.x[k].size()) = s.x[k];
    x->segment(layout.u_offset[k], s.u[k].size()) = s.u[k];
    y->segment(layout.g_row[k], s.y_g[k].size()) = s.y_g[k];
    for (int i = 0; i < s.x[k].size(); ++i)
      if (layout.bx_row[k][i] >= 0) (*y)[layout.bx_row[k][i]] = s.y_bx[k][i];
    for (int i = 0; i < s.u[k].size(); ++i)
      if (layout.bu_row[k][i] >= 0) (*y)[layout.bu_row[k][i]] = s.y_bu[k][i];
    if (k + 1 < ocp.stages.size()) y->segment(layout.dynamics_row[k], s.pi[k].size()) = s.pi[k];
  }
  if (ocp.fix_initial_state) y->segment(layout.x0_row, s.y_bx[0].size()) = s.y_bx[0];
}

struct Shape {
  int N, nx;
  int nu_pattern;  // nu_k = (k + nu_pattern) % 4, so some stages have no input
  int ng_pattern;  // ng_k = (3k + ng_pattern) % 4
  bool fix_x0;
};

OcpQp MakeRandom(const Shape& sh, unsigned seed, double bound_fraction = 0.5) {
  std::vector<int> nu(sh.N + 1), ng(sh.N + 1);
  for (int k = 0; k <= sh.N; ++k) {
    nu[k] = (k + sh.nu_pattern) % 4;
    ng[k] = (3 * k + sh.ng_pattern) % 4;
  }
  return RandomOcpQp(sh.nx, nu, ng, seed, sh.fix_x0, bound_fraction);
}

// Solves `ocp` tightly and checks the KKT conditions on its OSQP form and agreement with
// ADMM (objective to 1e-6 relative, x to 1e-5). False if either solver failed.
bool KktHoldsAndAdmmAgrees(const OcpQp& ocp, const std::string& what) {
  RiccatiIpmSolver ipm;
  ipm.Setup(ocp, TightIpm());
  const SolveStatus status = ipm.Solve(ocp);
  EXPECT_EQ(status, SolveStatus::kSolved) << what;
  if (status != SolveStatus::kSolved) return false;
  OcpSparseLayout layout;
  const SparseQp sparse = OcpToSparse(ocp, &layout);
  Eigen::VectorXd x, y;
  ToSparse(ocp, layout, ipm.solution(), &x, &y);
  const KktResiduals r = ComputeKktResiduals(sparse, x, y);
  EXPECT_LE(r.primal, 1e-6) << what;
  EXPECT_LE(r.dual, 1e-6) << what;
  EXPECT_LE(r.complementarity, 1e-6) << what;
  EXPECT_NEAR(ipm.info().objective, OcpObjective(ocp, ipm.solution()), 1e-9) << what;

  AdmmSolver admm;
  admm.Setup(sparse, TightAdmm());
  const SolveStatus admm_status = admm.Solve();
  EXPECT_EQ(admm_status, SolveStatus::kSolved) << what;
  if (admm_status != SolveStatus::kSolved) return false;
  const double f_ipm = ipm.info().objective, f_admm = admm.info().objective;
  EXPECT_LE(std::abs(f_ipm - f_admm), 1e-6 * std::max(1.0, std::abs(f_admm))) << what;
  EXPECT_LE((x - admm.x()).lpNorm<Eigen::Infinity>(), 1e-5) << what;
  return true;
}

TEST(RiccatiIpmTest, KktHoldsAndAdmmAgreesOnRandomOcpProblems) {
  const Shape shapes[] = {{0, 3, 1, 1, true},   {0, 2, 2, 0, false}, {1, 2, 0, 1, true},
                          {3, 4, 1, 2, false},  {5, 5, 2, 3, true},  {8, 3, 3, 0, true},
                          {12, 6, 1, 1, false}, {20, 4, 2, 2, true}, {30, 2, 0, 3, false},
                          {40, 8, 3, 1, true}};
  int solved = 0;
  for (const Shape& sh : shapes) {
    for (unsigned seed = 0; seed < 2; ++seed) {
      const OcpQp ocp = MakeRandom(sh, 1000 * sh.N + 10 * sh.nx + seed);
      const std::string what = "N=" + std::to_string(sh.N) + " nx=" + std::to_string(sh.nx) +
                               " fix=" + std::to_string(sh.fix_x0) +
                               " seed=" + std::to_string(seed);
      solved += KktHoldsAndAdmmAgrees(ocp, what);
    }
  }
  EXPECT_EQ(solved, 20);
}

TEST(RiccatiIpmTest, TwelveStateKernelsOnDenseAndSparseDynamics) {
  // 12 states with 0, 3, ..., 12 inputs a stage run the compile-time-size kernels. Dense
  // dynamics take the dense products of P_{k+1} and [B A]; forward-Euler-like sparse
  // dynamics (A = I + a few entries, B zero in its first six rows, as the MPC's) take
  // the ones over the nonzeros. Every other stage has the MPC's row count (4 per 3
  // inputs), which takes dense row products: over [D C] in the dense problems, over D
  // only in the sparse ones (C = 0, as the MPC's friction rows).
  constexpr int kN = 9, kNx = 12;
  std::vector<int> nu(kN + 1), ng(kN + 1);
  for (int k = 0; k <= kN; ++k) {
    nu[k] = 3 * (k % 5);
    ng[k] = k % 2 == 0 ? 4 * nu[k] / 3 : k % 3;
  }
  int solved = 0;
  for (const bool fix_x0 : {true, false}) {
    for (unsigned seed = 0; seed < 2; ++seed) {
      const std::string what = "fix=" + std::to_string(fix_x0) + " seed=" + std::to_string(seed);
      solved +=
          KktHoldsAndAdmmAgrees(RandomOcpQp(kNx, nu, ng, 60 + seed, fix_x0, 0.5), "dense " + what);
      // Sparse: no state or input bounds (set around the dense trajectory), rows on the
      // inputs only, |D u| <= 0.3 (feasible at u = 0).
      OcpQp sparse = RandomOcpQp(kNx, nu, ng, 70 + seed, fix_x0, 0.5);
      for (int k = 0; k <= kN; ++k) {
        OcpStage& s = sparse.stages[k];
        s.lbx.setConstant(-kInfinity);
        s.ubx.setConstant(kInfinity);
        s.lbu.setConstant(-kInfinity);
        s.ubu.setConstant(kInfinity);
        s.C.setZero();
        s.lg.setConstant(-0.3);
        s.ug.setConstant(0.3);
        if (k == kN) continue;
        const Eigen::MatrixXd A = s.A;
        s.A.setIdentity();
        for (int i = 0; i < 6; ++i) s.A(i, i + 6) = A(i, i + 6);
        s.B.topRows(6).setZero();
      }
      solved += KktHoldsAndAdmmAgrees(sparse, "sparse " + what);
    }
  }
  EXPECT_EQ(solved, 8);
}

TEST(RiccatiIpmTest, UnconstrainedProblemMatchesADenseKktSolve) {
  // Equality-only OCP (dynamics + fixed x0): the KKT system is linear; solve it densely.
  const Shape sh{10, 4, 1, 0, true};
  std::vector<int> nu(sh.N + 1), ng(sh.N + 1, 0);
  for (int k = 0; k <= sh.N; ++k) nu[k] = (k + 1) % 3;
  const OcpQp ocp = RandomOcpQp(sh.nx, nu, ng, 5, true, 0.0);
  OcpSparseLayout layout;
  const SparseQp sp = OcpToSparse(ocp, &layout);
  const int n = sp.num_variables(), m = sp.num_constraints();
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(n + m, n + m);
  K.topLeftCorner(n, n) = Eigen::MatrixXd(sp.P).selfadjointView<Eigen::Upper>();
  K.topRightCorner(n, m) = Eigen::MatrixXd(sp.A).transpose();
  K.bottomLeftCorner(m, n) = Eigen::MatrixXd(sp.A);
  Eigen::VectorXd rhs(n + m);
  rhs << -sp.q, sp.l;
  const Eigen::VectorXd ref = K.fullPivLu().solve(rhs);
  RiccatiIpmSolver ipm;
  ipm.Setup(ocp, TightIpm());
  ASSERT_EQ(ipm.Solve(ocp), SolveStatus::kSolved);
  EXPECT_LE(ipm.info().iterations, 2);  // no inequalities: one Newton step
  Eigen::VectorXd x, y;
  ToSparse(ocp, layout, ipm.solution(), &x, &y);
  EXPECT_LT((x - ref.head(n)).lpNorm<Eigen::Infinity>(), 1e-8);
  EXPECT_LT((y - ref.tail(m)).lpNorm<Eigen::Infinity>(), 1e-7);
}

TEST(RiccatiIpmTest, EqualityStageRowsAndActiveBounds) {
  // Pin rows and bounds to their values at the optimum (equalities, lower == upper): the
  // problem stays feasible and its optimum must not move.
  const OcpQp base = MakeRandom({6, 3, 2, 2, true}, 77);
  RiccatiIpmSolver ipm;
  ipm.Setup(base, TightIpm());
  ASSERT_EQ(ipm.Solve(base), SolveStatus::kSolved);
  const OcpSolution ref = ipm.solution();
  OcpQp ocp = base;
  int pinned = 0;
  for (size_t k = 0; k < ocp.stages.size(); ++k) {
    OcpStage& s = ocp.stages[k];
    if (s.num_constraints() > 0) {
      const double g0 = (s.C * ref.x[k] + s.D * ref.u[k])[0];
      s.lg[0] = s.ug[0] = g0;
      ++pinned;
    }
    if (s.num_inputs() > 0) {
      s.lbu[0] = s.ubu[0] = ref.u[k][0];
      ++pinned;
    }
  }
  ASSERT_GT(pinned, 6);
  const SolveStatus status = ipm.Solve(ocp);
  ASSERT_TRUE(IsSolved(status)) << ToString(status);
  OcpSparseLayout layout;
  const SparseQp sp = OcpToSparse(ocp, &layout);
  Eigen::VectorXd x, y;
  ToSparse(ocp, layout, ipm.solution(), &x, &y);
  const KktResiduals r = ComputeKktResiduals(sp, x, y);
  EXPECT_LE(std::max({r.primal, r.dual, r.complementarity}), 1e-6);
  for (size_t k = 0; k < ocp.stages.size(); ++k) {
    EXPECT_LT((ipm.solution().u[k] - ref.u[k]).lpNorm<Eigen::Infinity>(), 1e-6) << k;
  }
}

TEST(RiccatiIpmTest, A1TrotProblemAgreesWithAdmmOnTheAllLegsForm) {
  for (int N : {10, 25}) {
    bench::A1TrotOptions o;
    o.horizon = N;
    o.start_time = 0.07;
    o.seed = 3;
    const OcpQp trot = bench::MakeA1TrotOcp(o);
    RiccatiIpmSolver ipm;
    ipm.Setup(trot, TightIpm());
    ASSERT_EQ(ipm.Solve(trot), SolveStatus::kSolved);
    o.all_legs = true;
    const OcpQp all = bench::MakeA1TrotOcp(o);
    const SparseQp sp = OcpToSparse(all, nullptr, {true});
    AdmmSolver admm;
    admm.Setup(sp, TightAdmm());
    ASSERT_EQ(admm.Solve(), SolveStatus::kSolved);
    // Swing legs are pinned at zero in the all-legs form: the optima coincide.
    const double f = ipm.info().objective, g = admm.info().objective;
    EXPECT_LE(std::abs(f - g), 1e-6 * std::abs(g)) << N;
    // The stance forces hold up the robot: Σ f_z ≈ m g on average.
    double fz = 0;
    for (int k = 0; k < N; ++k)
      for (int leg = 0; leg < trot.stages[k].num_inputs() / 3; ++leg)
        fz += ipm.solution().u[k][3 * leg + 2];
    EXPECT_NEAR(fz / N, 13.7 * 9.81, 0.25 * 13.7 * 9.81);
  }
}

TEST(RiccatiIpmTest, DefaultSettingsMeetTheKktTolerancesOnTheA1TrotProblem) {
  // The default termination (complementarity products <= eps_complementarity,
  // stationarity and feasibility to 1e-6 absolute + 1e-6 relative) returns a point
  // whose KKT residuals, checked independently on the OSQP form, are within 1e-6, and
  // whose objective agrees with a tight solve to 1e-6 relative.
  for (int N : {10, 40}) {
    for (int tick = 0; tick < 4; ++tick) {
      bench::A1TrotOptions o;
      o.horizon = N;
      o.start_time = 0.03 * tick;
      o.seed = static_cast<unsigned>(tick);
      const OcpQp trot = bench::MakeA1TrotOcp(o);
      RiccatiIpmSolver ipm, tight;
      ipm.Setup(trot, RiccatiIpmSettings{});
      tight.Setup(trot, TightIpm());
      ASSERT_EQ(ipm.Solve(trot), SolveStatus::kSolved) << N << " " << tick;
      ASSERT_EQ(tight.Solve(trot), SolveStatus::kSolved) << N << " " << tick;
      OcpSparseLayout layout;
      const SparseQp sp = OcpToSparse(trot, &layout);
      Eigen::VectorXd x, y;
      ToSparse(trot, layout, ipm.solution(), &x, &y);
      const KktResiduals r = ComputeKktResiduals(sp, x, y);
      EXPECT_LE(r.primal, 1e-6) << N << " " << tick;
      EXPECT_LE(r.dual, 1e-6) << N << " " << tick;
      EXPECT_LE(r.complementarity, 1e-6) << N << " " << tick;
      const double f = ipm.info().objective, g = tight.info().objective;
      EXPECT_LE(std::abs(f - g), 1e-6 * std::abs(g)) << N << " " << tick;
    }
  }
}

TEST(RiccatiIpmTest, DetectsPrimalInfeasibilityWithinTheIterationCap) {
  // x1 = x0 + u with x0 = 0, u in [0, 1] and x1 >= 5.
  OcpQp ocp;
  ocp.Resize({1, 1}, {1, 0}, {0, 0});
  ocp.stages[0].A(0, 0) = 1.0;
  ocp.stages[0].B(0, 0) = 1.0;
  ocp.stages[0].R(0, 0) = 1.0;
  ocp.stages[0].lbu[0] = 0.0;
  ocp.stages[0].ubu[0] = 1.0;
  ocp.stages[1].Q(0, 0) = 1.0;
  ocp.stages[1].lbx[0] = 5.0;
  RiccatiIpmSolver ipm;
  ipm.Setup(ocp, RiccatiIpmSettings{});
  EXPECT_EQ(ipm.Solve(ocp), SolveStatus::kPrimalInfeasible);
  EXPECT_LT(ipm.info().iterations, RiccatiIpmSettings{}.common.max_iterations);
  EXPECT_TRUE(ipm.solution().u[0].allFinite());
}

TEST(RiccatiIpmTest, DetectsAnUnboundedProblem) {
  // An input that affects nothing, with zero Hessian and a linear cost: unbounded below.
  OcpQp ocp;
  ocp.Resize({1, 1}, {1, 0}, {0, 0});
  ocp.stages[0].A(0, 0) = 1.0;
  ocp.stages[0].r[0] = 1.0;
  ocp.stages[1].Q(0, 0) = 1.0;
  RiccatiIpmSolver ipm;
  ipm.Setup(ocp, RiccatiIpmSettings{});
  EXPECT_EQ(ipm.Solve(ocp), SolveStatus::kDualInfeasible);
  EXPECT_LT(ipm.info().iterations, RiccatiIpmSettings{}.common.max_iterations);
}

TEST(RiccatiIpmTest, NonFiniteAndInconsistentInputsGiveStatusesNotNaN) {
  const OcpQp good = MakeRandom({4, 3, 1, 1, true}, 9);
  RiccatiIpmSolver ipm;
  ipm.Setup(good, RiccatiIpmSettings{});
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (int which = 0; which < 4; ++which) {
    OcpQp qp = good;
    if (which == 0) qp.stages[1].A(0, 0) = nan;
    if (which == 1) qp.stages[2].q[0] = std::numeric_limits<double>::infinity();
    if (which == 2) qp.x0[0] = nan;
    if (which == 3) qp.stages[0].lbu[0] = nan;
    EXPECT_EQ(ipm.Solve(qp), SolveStatus::kNonFiniteInput) << which;
    for (const auto& u : ipm.solution().u) EXPECT_TRUE(u.allFinite());
  }
  OcpQp crossed = good;
  crossed.stages[1].lbx[0] = 1.0;
  crossed.stages[1].ubx[0] = 0.0;
  EXPECT_EQ(ipm.Solve(crossed), SolveStatus::kInvalidInput);
  const OcpQp other_size = MakeRandom({5, 3, 1, 1, true}, 9);
  EXPECT_EQ(ipm.Solve(other_size), SolveStatus::kInvalidInput);
  EXPECT_EQ(ipm.Solve(good), SolveStatus::kSolved);
}

// Solve() checks the data while loading it: every matrix and vector, every bound side,
// each stage kind (first, middle, last), with the documented precedence and zeroed output.
TEST(RiccatiIpmTest, EveryFieldIsCheckedAndABadSolveLeavesNothingBehind) {
  const OcpQp good = MakeRandom({4, 3, 1, 1, true}, 9);
  RiccatiIpmSolver reference;
  reference.Setup(good, RiccatiIpmSettings{});
  ASSERT_EQ(reference.Solve(good), SolveStatus::kSolved);
  RiccatiIpmSolver ipm;
  ipm.Setup(good, RiccatiIpmSettings{});
  auto expect_zeroed = [&](const std::string& what) {
    const OcpSolution& s = ipm.solution();
    for (const auto* vs : {&s.x, &s.u, &s.pi, &s.y_g, &s.y_bx, &s.y_bu})
      for (const Eigen::VectorXd& v : *vs) EXPECT_TRUE((v.array() == 0.0).all()) << what;
  };
  // `qp` (good with one bad entry) is refused as non-finite, and nothing is left behind.
  auto expect_non_finite = [&](const OcpQp& qp, const std::string& what) {
    EXPECT_EQ(ipm.Solve(qp), SolveStatus::kNonFiniteInput) << what;
    expect_zeroed(what);
  };
  auto expect_recovers = [&](const std::string& what) {
    ASSERT_EQ(ipm.Solve(good), SolveStatus::kSolved) << what;
    EXPECT_EQ(ipm.info().iterations, reference.info().iterations) << what;
    for (size_t k = 0; k < good.stages.size(); ++k) {
      EXPECT_EQ(ipm.solution().x[k], reference.solution().x[k]) << what;
      EXPECT_EQ(ipm.solution().u[k], reference.solution().u[k]) << what;
    }
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  using Field = Eigen::MatrixXd OcpStage::*;
  using VectorField = Eigen::VectorXd OcpStage::*;
  const std::pair<const char*, Field> matrices[] = {
      {"A", &OcpStage::A}, {"B", &OcpStage::B}, {"Q", &OcpStage::Q}, {"S", &OcpStage::S},
      {"R", &OcpStage::R}, {"C", &OcpStage::C}, {"D", &OcpStage::D}};
  const std::pair<const char*, VectorField> vectors[] = {
      {"b", &OcpStage::b}, {"q", &OcpStage::q}, {"r", &OcpStage::r}};
  const std::pair<const char*, VectorField> bounds[] = {
      {"lg", &OcpStage::lg},   {"ug", &OcpStage::ug},   {"lbx", &OcpStage::lbx},
      {"ubx", &OcpStage::ubx}, {"lbu", &OcpStage::lbu}, {"ubu", &OcpStage::ubu}};
  for (int k : {0, 2, 4}) {
    for (double bad : {nan, inf, -inf}) {
      for (const auto& [name, field] : matrices) {
        OcpQp qp = good;
        Eigen::MatrixXd& m = qp.stages[k].*field;
        if (m.size() == 0) continue;
        m(m.rows() - 1, m.cols() - 1) = bad;
        expect_non_finite(qp, std::string(name) + " at stage " + std::to_string(k));
      }
      for (const auto& [name, field] : vectors) {
        OcpQp qp = good;
        Eigen::VectorXd& v = qp.stages[k].*field;
        if (v.size() == 0) continue;
        v[v.size() - 1] = bad;
        expect_non_finite(qp, std::string(name) + " at stage " + std::to_string(k));
      }
    }
    for (const auto& [name, field] : bounds) {
      OcpQp qp = good;
      Eigen::VectorXd& v = qp.stages[k].*field;
      if (v.size() == 0) continue;
      v[v.size() - 1] = nan;
      expect_non_finite(qp, std::string(name) + " NaN at stage " + std::to_string(k));
      // ±Inf on the side it belongs to is an absent side, not an error.
      v[v.size() - 1] = name[0] == 'l' ? -inf : inf;
      EXPECT_TRUE(IsSolved(ipm.Solve(qp))) << name << " infinite at stage " << k;
    }
    // Crossed bounds, including stage 0's x bounds (ignored with a fixed x_0, still checked).
    for (int pair = 0; pair < 3; ++pair) {
      OcpQp qp = good;
      OcpStage& st = qp.stages[k];
      Eigen::VectorXd& lo = pair == 0 ? st.lg : pair == 1 ? st.lbx : st.lbu;
      Eigen::VectorXd& hi = pair == 0 ? st.ug : pair == 1 ? st.ubx : st.ubu;
      if (lo.size() == 0) continue;
      lo[lo.size() - 1] = 1.0;
      hi[hi.size() - 1] = 0.5;
      const std::string what =
          "crossed pair " + std::to_string(pair) + " at stage " + std::to_string(k);
      EXPECT_EQ(ipm.Solve(qp), SolveStatus::kInvalidInput) << what;
      expect_zeroed(what);
      // Non-finite data anywhere takes precedence over crossed bounds.
      qp.stages[(k + 3) % 5].q[0] = nan;
      EXPECT_EQ(ipm.Solve(qp), SolveStatus::kNonFiniteInput) << what << " with a NaN";
    }
  }
  expect_recovers("after the bad inputs");
}

TEST(RiccatiIpmTest, EveryInvalidSettingHasItsOwnMessage) {
  struct Case {
    void (*mutate)(RiccatiIpmSettings&);
    const char* message;
  };
  const Case cases[] = {
      {[](RiccatiIpmSettings& s) { s.common.eps_abs = -1; }, "eps_abs must be > 0"},
      {[](RiccatiIpmSettings& s) { s.common.eps_rel = -1; }, "eps_rel must be >= 0"},
      {[](RiccatiIpmSettings& s) { s.common.max_iterations = 0; }, "max_iterations must be >= 1"},
      {[](RiccatiIpmSettings& s) { s.eps_complementarity = 0; }, "eps_complementarity must be > 0"},
      {[](RiccatiIpmSettings& s) { s.fraction_to_boundary = 1.0; },
       "fraction_to_boundary must be in (0, 1)"},
      {[](RiccatiIpmSettings& s) { s.regularization = -1; }, "regularization must be >= 0"},
      {[](RiccatiIpmSettings& s) { s.initial_slack = 0; }, "initial_slack must be > 0"},
      {[](RiccatiIpmSettings& s) { s.initial_slack_bound_fraction = -1; },
       "initial_slack_bound_fraction must be >= 0"},
      {[](RiccatiIpmSettings& s) { s.initial_multiplier_scale = -1; },
       "initial_multiplier_scale must be >= 0"},
      {[](RiccatiIpmSettings& s) { s.divergence_threshold = 1; },
       "divergence_threshold must be > 1"},
      {[](RiccatiIpmSettings& s) { s.max_stall_iterations = 0; },
       "max_stall_iterations must be >= 1"},
      {[](RiccatiIpmSettings& s) { s.min_step = 0; }, "min_step must be in (0, 1)"},
  };
  EXPECT_TRUE(RiccatiIpmSettings{}.Validate().empty());
  const OcpQp qp = MakeRandom({2, 2, 1, 1, true}, 1);
  for (const Case& c : cases) {
    RiccatiIpmSettings s;
    c.mutate(s);
    const auto errors = s.Validate();
    ASSERT_EQ(errors.size(), 1u) << c.message;
    EXPECT_NE(errors[0].find(c.message), std::string::npos) << errors[0];
    RiccatiIpmSolver ipm;
    try {
      ipm.Setup(qp, s);
      ADD_FAILURE() << "no throw for " << c.message;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(c.message), std::string::npos);
    }
  }
}

TEST(RiccatiIpmTest, SolveDoesNotAllocate) {
  bench::A1TrotOptions o;
  o.horizon = 15;
  OcpQp trot = bench::MakeA1TrotOcp(o);
  const OcpQp random_free = MakeRandom({7, 4, 2, 1, false}, 4);
  RiccatiIpmSolver a, b;
  a.Setup(trot, RiccatiIpmSettings{});
  b.Setup(random_free, RiccatiIpmSettings{});
  ASSERT_EQ(a.Solve(trot), SolveStatus::kSolved);  // warm-up
  trot.x0[5] += 0.01;                              // new data, same sizes
  trot.stages[3].B(6, 0) *= 1.1;
  quadmpc::testing::AllocationCounter counter;
  const SolveStatus s1 = a.Solve(trot);
  const SolveStatus s2 = b.Solve(random_free);
  EXPECT_EQ(counter.count(), 0);
  EXPECT_EQ(s1, SolveStatus::kSolved);
  EXPECT_EQ(s2, SolveStatus::kSolved);
}

TEST(RiccatiIpmTest, BoundScaledInitialSlacksGiveTheSameSolutionInFewerIterations) {
  // The A1 trot QP has bounds up to 150 N; slacks started at 1 (fraction 0) need
  // 10-13 Mehrotra iterations, slacks scaled to the bounds about 7, flat in N.
  for (int N : {10, 40, 80}) {
    bench::A1TrotOptions o;
    o.horizon = N;
    const OcpQp trot = bench::MakeA1TrotOcp(o);
    RiccatiIpmSettings unit = TightTrotIpm();
    unit.initial_slack_bound_fraction = 0.0;
    int iterations[2] = {0, 0};  // scaled, unit
    SolveBothWays(trot, TightTrotIpm(), unit, "N=" + std::to_string(N), iterations);
    EXPECT_LT(iterations[0], iterations[1]) << N;
    EXPECT_LE(iterations[0], 9) << N;
  }
}

// The A1 trot QP at horizon N: variant 0 as built (no constraint active at the
// solution), 1 with f_z boxed in [64, 69] N (active boxes), 2 with friction μ = 0.02
// (active friction rows).
OcpQp TrotVariant(const bench::A1TrotOptions& o, int variant) {
  OcpQp trot = bench::MakeA1TrotOcp(o);
  for (OcpStage& s : trot.stages) {
    for (int c = 2; c < s.lbu.size() && variant == 1; c += 3) {
      s.lbu[c] = 64.0;
      s.ubu[c] = 69.0;
    }
    for (int r = 0; r < s.D.rows() && variant == 2; ++r)
      for (int c = 2; c < s.D.cols(); c += 3)
        if (s.D(r, c) != 0.0) s.D(r, c) = -0.02;
  }
  return trot;
}
OcpQp TrotVariant(int N, int variant) {
  bench::A1TrotOptions o;
  o.horizon = N;
  return TrotVariant(o, variant);
}

// SolveBothWays on every trot variant at N = 10, 40, 80: each case's iteration counts.
struct VariantIterations {
  std::string what;
  int variant, first, other;
};
std::vector<VariantIterations> TrotVariantsBothWays(const RiccatiIpmSettings& first,
                                                    const RiccatiIpmSettings& other) {
  std::vector<VariantIterations> cases;
  for (int N : {10, 40, 80}) {
    for (int variant = 0; variant < 3; ++variant) {
      const std::string what = "N=" + std::to_string(N) + " variant=" + std::to_string(variant);
      int iterations[2] = {0, 0};
      SolveBothWays(TrotVariant(N, variant), first, other, what, iterations);
      cases.push_back({what, variant, iterations[0], iterations[1]});
    }
  }
  return cases;
}

// SolveBothWays on four random OCPs (12 states, 6 inputs, 8 rows, N = 40), seeds from seed0.
void RandomOcpsBothWays(const RiccatiIpmSettings& first, const RiccatiIpmSettings& other,
                        unsigned seed0) {
  std::vector<int> nu(41, 6), ng(41, 8);
  nu[40] = ng[40] = 0;
  for (unsigned seed = seed0; seed < seed0 + 4; ++seed) {
    int iterations[2] = {0, 0};
    SolveBothWays(RandomOcpQp(12, nu, ng, seed, true, 0.5), first, other,
                  "random " + std::to_string(seed), iterations);
  }
}

TEST(RiccatiIpmTest, HessianScaledInitialMultipliersGiveTheSameSolutionInFewerIterations) {
  // λ started at 2·s0·h̄ (R = 2e-5 on the forces: λ0 = 2e-3) instead of 1: fewer
  // iterations on the A1 trot QP (7 → 6 at this tolerance), also with active force boxes
  // (f_z in [64, 69] N) and active friction rows (μ = 0.02), in total (86 vs 98) and in
  // all but one case (f_z boxed at N = 80: 13 → 15; over 16 ticks of that family the
  // means are 12.3 and 12.4), with the same solutions; random OCPs (λ of order 1) are
  // solved to the same points.
  RiccatiIpmSettings unit = TightTrotIpm();
  unit.initial_multiplier_scale = 0.0;
  int scaled_iterations = 0, unit_iterations = 0;
  for (const VariantIterations& c : TrotVariantsBothWays(TightTrotIpm(), unit)) {  // scaled, unit
    scaled_iterations += c.first;
    unit_iterations += c.other;
    EXPECT_LE(c.first, c.other + 2) << c.what;
    if (c.variant == 0) { EXPECT_LT(c.first, c.other) << c.what; }
  }
  EXPECT_LT(scaled_iterations, unit_iterations);
  RiccatiIpmSettings random_unit = TightIpm();
  random_unit.initial_multiplier_scale = 0.0;
  RandomOcpsBothWays(TightIpm(), random_unit, 100);
}

TEST(RiccatiIpmTest, AdaptiveFractionToBoundaryGivesTheSameSolutionInFewerIterations) {
  // τ = max(0.995, 1 − μ/μ0) instead of 0.995: the last steps are nearly full, so the
  // trot QPs take no more iterations in any case and fewer in total (86 vs 91 at this
  // tolerance; 4.2 vs 5.0 a tick at the default ones), with the same solutions; random
  // OCPs are solved to the same points.
  RiccatiIpmSettings fixed = TightTrotIpm();
  fixed.adaptive_fraction_to_boundary = false;
  int adaptive_iterations = 0, fixed_iterations = 0;
  for (const VariantIterations& c :
       TrotVariantsBothWays(TightTrotIpm(), fixed)) {  // adaptive, fixed
    adaptive_iterations += c.first;
    fixed_iterations += c.other;
    EXPECT_LE(c.first, c.other) << c.what;
  }
  EXPECT_LT(adaptive_iterations, fixed_iterations);
  RiccatiIpmSettings random_fixed = TightIpm();
  random_fixed.adaptive_fraction_to_boundary = false;
  RandomOcpsBothWays(TightIpm(), random_fixed, 200);
}

TEST(RiccatiIpmTest, DynamicsWhosePatternChangesBetweenSolvesAreReadAfresh) {
  // The solver keeps the sparsity pattern of [B A] from the previous solve while it holds;
  // a nonzero moved within a stage's B (same count), one added, and the original again
  // must give what a new solver gives, bit for bit.
  bench::A1TrotOptions o;
  o.horizon = 10;
  const OcpQp trot = bench::MakeA1TrotOcp(o);
  OcpQp moved = trot, added = trot;
  Eigen::MatrixXd& B = moved.stages[3].B;
  int zr = -1, zc = -1, nr = -1, nc = -1;  // a zero and a nonzero entry of B
  for (int c = 0; c < B.cols(); ++c)
    for (int r = 0; r < B.rows(); ++r) {
      if (B(r, c) == 0.0 && zr < 0) zr = r, zc = c;
      if (B(r, c) != 0.0 && nr < 0) nr = r, nc = c;
    }
  ASSERT_GE(zr, 0);
  ASSERT_GE(nr, 0);
  B(zr, zc) = 0.01;
  B(nr, nc) = 0.0;
  added.stages[5].A(0, 11) = 0.02;
  RiccatiIpmSolver reused;
  reused.Setup(trot, TightTrotIpm());
  for (const OcpQp* qp : std::vector<const OcpQp*>{&trot, &moved, &added, &trot}) {
    RiccatiIpmSolver fresh;
    fresh.Setup(*qp, TightTrotIpm());
    ASSERT_EQ(reused.Solve(*qp), SolveStatus::kSolved);
    ASSERT_EQ(fresh.Solve(*qp), SolveStatus::kSolved);
    EXPECT_EQ(reused.info().iterations, fresh.info().iterations);
    EXPECT_EQ(reused.info().objective, fresh.info().objective);
    for (size_t k = 0; k < qp->stages.size(); ++k)
      EXPECT_EQ((reused.solution().u[k] - fresh.solution().u[k]).lpNorm<Eigen::Infinity>(), 0.0)
          << k;
  }
}

TEST(RiccatiIpmTest, WarmStartGivesTheSameSolution) {
  bench::A1TrotOptions o;
  o.horizon = 20;
  OcpQp trot = bench::MakeA1TrotOcp(o);
  RiccatiIpmSettings s = TightTrotIpm();
  s.common.warm_start = true;
  RiccatiIpmSolver warm, cold;
  warm.Setup(trot, s);
  ASSERT_EQ(warm.Solve(trot), SolveStatus::kSolved);
  trot.x0[9] += 0.02;
  ASSERT_EQ(warm.Solve(trot), SolveStatus::kSolved);
  cold.Setup(trot, TightTrotIpm());
  ASSERT_EQ(cold.Solve(trot), SolveStatus::kSolved);
  for (int k = 0; k < 20; ++k)
    EXPECT_LT((warm.solution().u[k] - cold.solution().u[k]).lpNorm<Eigen::Infinity>(), 1e-5);
}

TEST(RiccatiIpmTest, ShiftedWarmStartGivesTheSameSolutionsInFewerIterations) {
  // Consecutive MPC ticks (one stage, 0.03 s, apart; the gait phase moves with them):
  // the shifted warm start returns each tick's cold solution and, summed over the
  // ticks, needs fewer iterations than cold starts, also with active force boxes and
  // friction rows (TrotVariant 1, 2), whose multipliers start from the previous
  // solution's; on the plain trot also no more than the unshifted warm start (with active
  // constraints the two are within one iteration of each other, either way).
  for (int variant = 0; variant < 3; ++variant) {
    for (int N : {10, 40}) {
      // Active rows with small λ: t·λ <= eps_complementarity leaves t up to eps / λ, so
      // the inputs' 1e-5 agreement needs a tighter complementarity than TightTrotIpm's.
      RiccatiIpmSettings tight = TightTrotIpm();
      tight.eps_complementarity = 1e-13;
      RiccatiIpmSettings shifted_settings = tight, unshifted_settings = tight;
      shifted_settings.common.warm_start = unshifted_settings.common.warm_start = true;
      shifted_settings.warm_start_shift = true;
      RiccatiIpmSolver shifted, unshifted, cold;
      int shifted_iterations = 0, unshifted_iterations = 0, cold_iterations = 0;
      for (int tick = 0; tick < 8; ++tick) {
        bench::A1TrotOptions o;
        o.horizon = N;
        o.start_time = 0.03 * tick;
        o.seed = 7;  // the same state noise every tick: the plan moves on smoothly
        const OcpQp trot = TrotVariant(o, variant);
        if (tick == 0) {
          shifted.Setup(trot, shifted_settings);
          unshifted.Setup(trot, unshifted_settings);
          cold.Setup(trot, tight);
        }
        ASSERT_EQ(shifted.Solve(trot), SolveStatus::kSolved) << N << " " << tick;
        ASSERT_EQ(unshifted.Solve(trot), SolveStatus::kSolved) << N << " " << tick;
        ASSERT_EQ(cold.Solve(trot), SolveStatus::kSolved) << N << " " << tick;
        if (tick == 0) continue;  // the first solve is cold for all three
        shifted_iterations += shifted.info().iterations;
        unshifted_iterations += unshifted.info().iterations;
        cold_iterations += cold.info().iterations;
        EXPECT_LE(std::abs(shifted.info().objective - cold.info().objective),
                  1e-6 * std::abs(cold.info().objective))
            << N << " " << tick;
        for (int k = 0; k < N; ++k) {
          EXPECT_LT((shifted.solution().u[k] - cold.solution().u[k]).lpNorm<Eigen::Infinity>(),
                    1e-5)
              << N << " " << tick << " " << k;
        }
      }
      EXPECT_LT(shifted_iterations, cold_iterations) << N << " " << variant;
      if (variant == 0) { EXPECT_LE(shifted_iterations, unshifted_iterations) << N; }
    }
  }
}

}  // namespace
}  // namespace quadmpc::qp
