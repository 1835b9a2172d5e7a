// The three QP formulations against the MPC cost, the dynamics and each other, solved by
// an independent dense interior-point reference (test_problems.h).
#include <cmath>
#include <random>

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <Eigen/QR>
#include <gtest/gtest.h>

#include "service/mpc/condensed_formulation.h"
#include "service/mpc/ocp_formulation.h"
#include "service/mpc/sparse_formulation.h"
#include "service/mpc/srb_dynamics.h"
#include "tests/support/alloc_counter.h"
#include "tests/service/mpc/test_problems.h"

namespace quadmpc::mpc {
namespace {

using testing::Gait;

const Gait kGaits[] = {Gait::kStand, Gait::kTrot, Gait::kPace, Gait::kBound, Gait::kPronk};

Eigen::VectorXd RandomVector(int n, std::mt19937* rng, double scale) {
  std::uniform_real_distribution<double> u(-scale, scale);
  Eigen::VectorXd v(n);
  for (int i = 0; i < n; ++i) v[i] = u(*rng);
  return v;
}

// Random all-leg forces, zero for swing legs.
TrajectoryMatrix RandomForces(const MpcProblem& p, std::mt19937* rng) {
  TrajectoryMatrix u(p.horizon_steps, kNumInputs);
  for (int i = 0; i < p.horizon_steps; ++i) {
    u.row(i) = RandomVector(kNumInputs, rng, 40.0).transpose();
    for (int leg = 0; leg < kNumLegs; ++leg) {
      if (!p.contact(i, leg))
        u.row(i).segment<3>(3 * leg).setZero();
      else
        u(i, 3 * leg + 2) += 50.0;
    }
  }
  return u;
}

// z of the condensed QP for the forces u (stance legs only, step by step).
Eigen::VectorXd CondensedVariables(const MpcProblem& p, const TrajectoryMatrix& u) {
  std::vector<double> z;
  for (int i = 0; i < p.horizon_steps; ++i)
    for (int leg = 0; leg < kNumLegs; ++leg)
      if (p.contact(i, leg))
        for (int c = 0; c < 3; ++c) z.push_back(u(i, 3 * leg + c));
  return Eigen::Map<Eigen::VectorXd>(z.data(), z.size());
}

// z of a sparse QP: [u_0, x_1, u_1, …] with the legs the layout has.
Eigen::VectorXd SparseVariables(const SparseFormulation& f, const MpcProblem& p,
                                const TrajectoryMatrix& u, const TrajectoryMatrix& x) {
  Eigen::VectorXd z(f.num_variables());
  for (int i = 0; i < p.horizon_steps; ++i) {
    const StepLegs& legs = f.layout()[i];
    for (int a = 0; a < legs.count; ++a)
      z.segment<3>(f.input_offset(i) + 3 * a) = u.row(i).segment<3>(3 * legs.leg[a]).transpose();
    z.segment<12>(f.state_offset(i)) = x.row(i).transpose();
  }
  return z;
}

TEST(StepDynamicsTest, MatchesHandDerivationAtZeroYaw) {
  MpcProblem p;
  p.Resize(1);
  p.dt = 0.05;
  p.mass = 10.0;
  p.inertia = Eigen::Vector3d(0.1, 0.2, 0.4).asDiagonal();
  p.x0 << 0, 0, 0, 1, 2, 0.3, 0.5, -0.2, 0.1, 1.0, 0.0, -0.5;
  // FR foot at r = (0.2, -0.1, -0.3) from the COM.
  p.foot_positions.row(0).segment<3>(0) = Eigen::RowVector3d(1.2, 1.9, 0.0);
  StepDynamics d;
  ComputeStepDynamics(p, 0, &d);
  Vector12d u = Vector12d::Zero();
  u.segment<3>(0) << 10, -5, 60;
  const Vector12d next = d.Step(p.x0, u);
  // By hand: Θ += dt ω; p += dt v; ω += dt I⁻¹ (r × f); v += dt f/m − g dt ẑ.
  // r × f = (−0.1·60 − (−0.3)(−5), −0.3·10 − 0.2·60, 0.2·(−5) − (−0.1)·10) = (−7.5, −15, 0).
  Vector12d expected;
  expected << 0.025, -0.01, 0.005, 1.05, 2.0, 0.275, 0.5 + 0.05 * (-7.5 / 0.1),
      -0.2 + 0.05 * (-15.0 / 0.2), 0.1, 1.0 + 0.05, -0.025, -0.5 + 0.3 - 9.81 * 0.05;
  EXPECT_LT((next - expected).cwiseAbs().maxCoeff(), 1e-12) << next.transpose();
  // Dense A and B agree with the structured product.
  Vector12d dense = d.DenseA() * p.x0 + d.DenseBLeg(0) * u.segment<3>(0) + d.AffineTerm();
  EXPECT_LT((dense - next).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(StepDynamicsTest, YawRotatesOrientationRatesAndInertia) {
  MpcProblem p;
  p.Resize(1);
  p.dt = 0.1;
  p.mass = 1.0;
  p.inertia = Eigen::Vector3d(0.1, 0.2, 0.4).asDiagonal();
  p.x0.setZero();
  p.x0[2] = M_PI / 2;          // yaw 90°: body x points along world y
  p.x0[kAngularVelocity] = 1;  // ω along world x = about the body's −y axis
  // Foot at r = (0, 0, −0.5) pushing along world y gives torque r × f = (0.5·f_y, 0, 0).
  p.foot_positions.row(0).segment<3>(0) = Eigen::RowVector3d(0, 0, -0.5);
  StepDynamics d;
  ComputeStepDynamics(p, 0, &d);
  Vector12d u = Vector12d::Zero();
  u[1] = 2.0;
  const Vector12d next = d.Step(p.x0, u);
  EXPECT_NEAR(next[0], 0.0, 1e-12);   // roll rate = (Rᵀω)_x = 0
  EXPECT_NEAR(next[1], -0.1, 1e-12);  // pitch rate = (Rᵀω)_y = −1
  // World-frame inertia about world x is the body's I_yy = 0.2: ω̇_x = 1.0 / 0.2.
  EXPECT_NEAR(next[kAngularVelocity], 1.0 + 0.1 * 1.0 / 0.2, 1e-12);
  EXPECT_NEAR(next[kAngularVelocity + 1], 0.0, 1e-12);
}

TEST(StepDynamicsTest, UsesReferenceYawAndComAtLaterSteps) {
  MpcProblem p = testing::MakeProblem(Gait::kTrot, 4, 3, 0.5, 0.1, 0.8);
  StepDynamics d;
  ComputeStepDynamics(p, 2, &d);
  EXPECT_LT((d.R_yaw - YawRotation(p.x_ref(1, 2))).norm(), 1e-14);
  const Eigen::Vector3d r = p.foot_position(2, 1) - p.x_ref.row(1).segment<3>(3).transpose();
  const Eigen::Matrix3d R = YawRotation(p.x_ref(1, 2));
  const Eigen::Matrix3d expected =
      p.dt * (R * p.inertia * R.transpose()).inverse() * CrossMatrix(r);
  EXPECT_LT((d.B_omega[1] - expected).norm(), 1e-12);
}

// Condenses p and checks ½zᵀHz + gᵀz + c against the MPC cost of the rolled-out
// trajectory for three random force plans, and the symmetry of H.
void ExpectObjectiveEqualsCostOfRollout(const MpcProblem& p, std::mt19937* rng,
                                        const std::string& label) {
  CondensedFormulation f;
  f.Setup(16);
  f.Build(p);
  for (int trial = 0; trial < 3; ++trial) {
    const TrajectoryMatrix u = RandomForces(p, rng);
    TrajectoryMatrix x;
    RollOut(p, u, &x);
    const Eigen::VectorXd z = CondensedVariables(p, u);
    ASSERT_EQ(z.size(), f.num_variables()) << label;
    const double J = MpcCost(p, x, u);
    EXPECT_NEAR(qp::DenseQpObjective(f.qp(), z) + f.constant(), J, 1e-9 * J) << label;
  }
  EXPECT_LT((f.qp().H - f.qp().H.transpose()).cwiseAbs().maxCoeff(), 1e-9) << label;
}

// ½zᵀHz + gᵀz + c equals the MPC cost of the rolled-out trajectory, for any z.
TEST(CondensedFormulationTest, ObjectiveEqualsCostOfRollout) {
  std::mt19937 rng(7);
  for (Gait gait : kGaits) {
    ExpectObjectiveEqualsCostOfRollout(testing::MakeProblem(gait, 12, 11), &rng,
                                       testing::GaitName(gait));
  }
}

// Every stance count per step (1, 2, 3, 4 legs and none: the condensing has a code path
// per count), against the cost of the rollout.
TEST(CondensedFormulationTest, ObjectiveEqualsCostOfRolloutForEveryStanceCount) {
  std::mt19937 rng(11);
  MpcProblem p = testing::MakeProblem(Gait::kStand, 10, 3);
  const int legs_in_step[10] = {1, 3, 2, 4, 0, 3, 1, 4, 2, 1};
  for (int i = 0; i < p.horizon_steps; ++i) {
    for (int leg = 0; leg < kNumLegs; ++leg)
      p.contact(i, leg) = ((leg + i) % kNumLegs) < legs_in_step[i];
  }
  ExpectObjectiveEqualsCostOfRollout(p, &rng, "1, 3, 2, 4, 0, 3, 1, 4, 2, 1 legs");
}

// H and g against the textbook construction from explicit prediction matrices Γ
// (built column by column from unit-force rollouts) — an independent derivation.
TEST(CondensedFormulationTest, MatchesExplicitPredictionMatrices) {
  MpcProblem p = testing::MakeProblem(Gait::kBound, 9, 5);
  CondensedFormulation f;
  f.Setup(9);
  f.Build(p);
  const int n = f.num_variables(), N = p.horizon_steps;
  // Free response and Γ by superposition (the dynamics are affine in u).
  TrajectoryMatrix zero_u = TrajectoryMatrix::Zero(N, 12), x_free;
  RollOut(p, zero_u, &x_free);
  Eigen::MatrixXd Gamma(12 * N, n);
  int col = 0;
  for (int i = 0; i < N; ++i)
    for (int leg = 0; leg < 4; ++leg)
      if (p.contact(i, leg))
        for (int c = 0; c < 3; ++c) {
          TrajectoryMatrix u = zero_u, x;
          u(i, 3 * leg + c) = 1.0;
          RollOut(p, u, &x);
          TrajectoryMatrix dx = x - x_free;  // row-major: step-major when flattened
          Gamma.col(col++) = Eigen::Map<Eigen::VectorXd>(dx.data(), 12 * N);
        }
  Eigen::VectorXd e(12 * N), qbar(12 * N);
  for (int k = 0; k < N; ++k) {
    e.segment<12>(12 * k) = (x_free.row(k) - p.x_ref.row(k)).transpose();
    qbar.segment<12>(12 * k) = p.state_weight;
  }
  Eigen::VectorXd wbar(n);
  for (int v = 0; v < n / 3; ++v) wbar.segment<3>(3 * v) = p.force_weight;
  const Eigen::MatrixXd H = 2.0 * (Gamma.transpose() * qbar.asDiagonal() * Gamma);
  Eigen::MatrixXd H_expected = H;
  H_expected.diagonal() += 2.0 * wbar;
  const Eigen::VectorXd g_expected = 2.0 * Gamma.transpose() * qbar.asDiagonal() * e;
  EXPECT_LT((f.qp().H - H_expected).cwiseAbs().maxCoeff(), 1e-9 * H_expected.cwiseAbs().maxCoeff());
  EXPECT_LT((f.qp().g - g_expected).cwiseAbs().maxCoeff(), 1e-9 * g_expected.cwiseAbs().maxCoeff());
  EXPECT_NEAR(f.constant(), e.dot(qbar.asDiagonal() * e), 1e-9 * f.constant());
}

TEST(CondensedFormulationTest, PredictionEqualsRollingTheDynamicsForward) {
  MpcProblem p = testing::MakeProblem(Gait::kPace, 10, 2);
  CondensedFormulation f;
  f.Setup(10);
  f.Build(p);
  std::mt19937 rng(1);
  const Eigen::VectorXd z = RandomVector(f.num_variables(), &rng, 30.0);
  TrajectoryMatrix u, x;
  f.ExtractSolution(p, z, &u, &x);
  // Independent forward simulation with the dense matrices.
  Vector12d state = p.x0;
  for (int i = 0; i < p.horizon_steps; ++i) {
    StepDynamics d;
    ComputeStepDynamics(p, i, &d);
    Vector12d next = d.DenseA() * state + d.AffineTerm();
    for (int leg = 0; leg < 4; ++leg) {
      next += d.DenseBLeg(leg) * u.row(i).segment<3>(3 * leg).transpose();
      if (!p.contact(i, leg)) { EXPECT_EQ(u.row(i).segment<3>(3 * leg).norm(), 0.0); }
    }
    state = next;
    EXPECT_LT((x.row(i).transpose() - state).cwiseAbs().maxCoeff(), 1e-10);
  }
  EXPECT_NEAR(qp::DenseQpObjective(f.qp(), z) + f.constant(), MpcCost(p, x, u),
              1e-9 * MpcCost(p, x, u));
}

TEST(SparseFormulationTest, ObjectiveAndDynamicsRowsAgreeWithRollout) {
  std::mt19937 rng(3);
  for (bool all_legs : {true, false}) {
    for (Gait gait : kGaits) {
      MpcProblem p = testing::MakeProblem(gait, 8, 4);
      SparseFormulation f;
      f.Setup(10, all_legs);
      f.Build(p);
      ASSERT_TRUE(qp::CheckSparseQp(f.qp()).empty()) << qp::CheckSparseQp(f.qp());
      const TrajectoryMatrix u = RandomForces(p, &rng);
      TrajectoryMatrix x;
      RollOut(p, u, &x);
      const Eigen::VectorXd z = SparseVariables(f, p, u, x);
      const double J = MpcCost(p, x, u);
      EXPECT_NEAR(qp::SparseObjective(f.qp(), z) + f.constant(), J, 1e-9 * J);
      // Dynamics rows hold exactly (equality rows), swing rows hold for zero swing forces.
      const Eigen::VectorXd Az = f.qp().A * z;
      for (int r = 0; r < f.num_constraints(); ++r) {
        if (f.qp().l[r] == f.qp().u[r]) { EXPECT_NEAR(Az[r], f.qp().l[r], 1e-9) << "row " << r; }
      }
      TrajectoryMatrix u2, x2;
      f.ExtractSolution(p, z, &u2, &x2);
      EXPECT_EQ((u2 - u).norm(), 0.0);
      EXPECT_EQ((x2 - x).norm(), 0.0);
    }
  }
}

TEST(OcpFormulationTest, ObjectiveAndDynamicsAgreeWithRollout) {
  std::mt19937 rng(5);
  for (Gait gait : kGaits) {
    MpcProblem p = testing::MakeProblem(gait, 8, 6);
    OcpFormulation f;
    f.Setup(10);
    f.Build(p);
    ASSERT_TRUE(qp::CheckOcpQp(f.qp()).empty()) << qp::CheckOcpQp(f.qp());
    const TrajectoryMatrix u = RandomForces(p, &rng);
    TrajectoryMatrix x;
    RollOut(p, u, &x);
    qp::OcpSolution sol;
    sol.Resize(f.qp());
    sol.x[0] = p.x0;
    for (int k = 0; k < p.horizon_steps; ++k) {
      const StepLegs& legs = f.layout()[k];
      for (int a = 0; a < legs.count; ++a)
        sol.u[k].segment<3>(3 * a) = u.row(k).segment<3>(3 * legs.leg[a]).transpose();
      sol.x[k + 1] = x.row(k).transpose();
      const qp::OcpStage& s = f.qp().stages[k];
      EXPECT_LT((s.A * sol.x[k] + s.B * sol.u[k] + s.b - sol.x[k + 1]).cwiseAbs().maxCoeff(),
                1e-10);
    }
    const double J = MpcCost(p, x, u);
    EXPECT_NEAR(qp::OcpObjective(f.qp(), sol) + f.constant(), J, 1e-9 * J);
  }
}

TEST(FormulationTest, VariableAndConstraintCountsMatchTheThesis) {
  for (Gait gait : kGaits) {
    const int N = 10;
    MpcProblem p = testing::MakeProblem(gait, N);
    int stance = 0;
    for (int i = 0; i < N; ++i) stance += p.num_stance(i);
    SparseFormulation all, st;
    all.Setup(N, true);
    st.Setup(N, false);
    OcpFormulation ocp;
    ocp.Setup(N);
    CondensedFormulation cond;
    cond.Setup(N);
    all.Build(p);
    st.Build(p);
    ocp.Build(p);
    cond.Build(p);
    EXPECT_EQ(all.num_variables(), N * (12 + 12));
    EXPECT_EQ(all.num_constraints(), N * 12 + N * 4 * 5);
    EXPECT_EQ(st.num_variables(), N * 12 + 3 * stance);
    EXPECT_EQ(st.num_constraints(), N * 12 + 5 * stance);
    EXPECT_EQ(ocp.num_variables(), N * 12 + 3 * stance);
    EXPECT_EQ(cond.num_variables(), 3 * stance);
    EXPECT_EQ(cond.num_constraints(), 4 * stance);
  }
}

struct Optimum {
  double cost = 0.0;
  Eigen::Matrix<double, 1, 12> first_forces;
};

// Each formulation solved by the reference interior point; cost = objective + constant.
Optimum SolveCondensed(const MpcProblem& p, bool equality_only) {
  CondensedFormulation f;
  f.Setup(p.horizon_steps);
  f.Build(p);
  const testing::ReferenceResult r =
      testing::SolveReference(testing::FromDense(f.qp()), equality_only);
  EXPECT_TRUE(r.converged);
  TrajectoryMatrix u, x;
  f.ExtractSolution(p, r.x, &u, &x);
  return {r.objective + f.constant(), u.row(0)};
}
Optimum SolveSparse(const MpcProblem& p, bool all_legs, bool equality_only) {
  SparseFormulation f;
  f.Setup(p.horizon_steps, all_legs);
  f.Build(p);
  const testing::ReferenceResult r =
      testing::SolveReference(testing::FromSparse(f.qp()), equality_only);
  EXPECT_TRUE(r.converged);
  TrajectoryMatrix u, x;
  f.ExtractSolution(p, r.x, &u, &x);
  return {r.objective + f.constant(), u.row(0)};
}
Optimum SolveOcp(const MpcProblem& p, bool equality_only) {
  OcpFormulation f;
  f.Setup(p.horizon_steps);
  f.Build(p);
  const testing::ReferenceResult r =
      testing::SolveReference(testing::FromOcp(f.qp()), equality_only);
  EXPECT_TRUE(r.converged);
  // z = [u_0, x_1, u_1, …]: the first forces are the first 3·n_0 entries.
  Eigen::Matrix<double, 1, 12> first = Eigen::Matrix<double, 1, 12>::Zero();
  const StepLegs& legs = f.layout()[0];
  for (int a = 0; a < legs.count; ++a)
    first.segment<3>(3 * legs.leg[a]) = r.x.segment<3>(3 * a).transpose();
  return {r.objective + f.constant(), first};
}

void ExpectSameOptimum(const Optimum& a, const Optimum& b, const std::string& what) {
  EXPECT_NEAR(a.cost, b.cost, 1e-6 * std::abs(a.cost)) << what;
  EXPECT_LT((a.first_forces - b.first_forces).cwiseAbs().maxCoeff(), 1e-5) << what << "\n"
                                                                           << a.first_forces << "\n"
                                                                           << b.first_forces;
}

TEST(FormulationTest, RelaxedProblemsHaveTheSameOptimum) {
  for (Gait gait : kGaits) {
    const MpcProblem p = testing::MakeProblem(gait, 10, 21);
    const Optimum c = SolveCondensed(p, true);
    ExpectSameOptimum(c, SolveSparse(p, true, true), "all legs " + testing::GaitName(gait));
    ExpectSameOptimum(c, SolveSparse(p, false, true), "stance " + testing::GaitName(gait));
    ExpectSameOptimum(c, SolveOcp(p, true), "ocp " + testing::GaitName(gait));
  }
}

TEST(FormulationTest, ConstrainedProblemsHaveTheSameOptimum) {
  for (Gait gait : kGaits) {
    for (unsigned seed : {31u, 32u}) {
      // A hard push (fast command, tilted start) so that friction and force limits bind.
      MpcProblem p = testing::MakeProblem(gait, 8, seed, 1.2, -0.4, 1.0);
      p.mu = 0.25;
      p.f_min = 5.0;
      p.f_max = 45.0;  // two legs cannot carry m·g = 127 N
      const Optimum c = SolveCondensed(p, false);
      const Optimum relaxed = SolveCondensed(p, true);
      EXPECT_GT(c.cost, relaxed.cost * (1 + 1e-6)) << "constraints should bind";
      const std::string name = testing::GaitName(gait) + " seed " + std::to_string(seed);
      ExpectSameOptimum(c, SolveSparse(p, true, false), "all legs " + name);
      ExpectSameOptimum(c, SolveSparse(p, false, false), "stance " + name);
      ExpectSameOptimum(c, SolveOcp(p, false), "ocp " + name);
    }
  }
}

// Unconstrained MPC against a time-varying affine LQR (dynamic programming), computed
// with the dense matrices and no condensing at all.
TEST(FormulationTest, UnconstrainedCondensedEqualsLqr) {
  for (Gait gait : {Gait::kStand, Gait::kTrot}) {
    const MpcProblem p = testing::MakeProblem(gait, 15, 8);
    const int N = p.horizon_steps;
    const Eigen::MatrixXd Q = p.state_weight.asDiagonal();
    // V_k(x) = xᵀP x + 2 sᵀx + const.
    Eigen::MatrixXd P = Q;
    Eigen::VectorXd s = -Q * p.x_ref.row(N - 1).transpose();
    Eigen::MatrixXd K0;
    Eigen::VectorXd k0;
    for (int k = N - 1; k >= 0; --k) {
      StepDynamics d;
      ComputeStepDynamics(p, k, &d);
      const Eigen::MatrixXd A = d.DenseA();
      std::vector<int> legs;
      for (int leg = 0; leg < 4; ++leg)
        if (p.contact(k, leg)) legs.push_back(leg);
      Eigen::MatrixXd B(12, 3 * legs.size());
      Eigen::VectorXd w(3 * legs.size());
      for (size_t a = 0; a < legs.size(); ++a) {
        B.middleCols<3>(3 * a) = d.DenseBLeg(legs[a]);
        w.segment<3>(3 * a) = p.force_weight;
      }
      const Eigen::VectorXd b = d.AffineTerm();
      const Eigen::MatrixXd M = Eigen::MatrixXd(w.asDiagonal()) + B.transpose() * P * B;
      const Eigen::MatrixXd K = M.ldlt().solve(B.transpose() * P * A);  // u = −K x − kff
      const Eigen::VectorXd kff = M.ldlt().solve(B.transpose() * (P * b + s));
      const Eigen::MatrixXd Acl = A - B * K;
      const Eigen::VectorXd bcl = b - B * kff;
      Eigen::MatrixXd P_new = Acl.transpose() * P * Acl + K.transpose() * w.asDiagonal() * K;
      Eigen::VectorXd s_new =
          Acl.transpose() * (P * bcl + s) + K.transpose() * w.asDiagonal() * kff;
      if (k > 0) {
        P_new += Q;
        s_new -= Q * p.x_ref.row(k - 1).transpose();
      }
      P = P_new;
      s = s_new;
      if (k == 0) {
        K0 = K;
        k0 = kff;
      }
    }
    const Eigen::VectorXd u0 = -K0 * p.x0 - k0;
    const Optimum c = SolveCondensed(p, true);
    int a = 0;
    for (int leg = 0; leg < 4; ++leg) {
      if (!p.contact(0, leg)) continue;
      EXPECT_LT((c.first_forces.segment<3>(3 * leg).transpose() - u0.segment<3>(3 * a))
                    .cwiseAbs()
                    .maxCoeff(),
                1e-6)
          << testing::GaitName(gait);
      ++a;
    }
  }
}

// Least squares: minimise ‖[√Q̄ Γ; √W̄] z + [√Q̄ e; 0]‖² by QR, with Γ from rollouts.
TEST(FormulationTest, UnconstrainedCondensedEqualsLeastSquares) {
  const MpcProblem p = testing::MakeProblem(Gait::kTrot, 10, 9);
  CondensedFormulation f;
  f.Setup(10);
  f.Build(p);
  const int n = f.num_variables(), N = p.horizon_steps;
  TrajectoryMatrix zero_u = TrajectoryMatrix::Zero(N, 12), x_free;
  RollOut(p, zero_u, &x_free);
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(12 * N + n, n);
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(12 * N + n);
  const Eigen::VectorXd sq = p.state_weight.cwiseSqrt();
  int col = 0;
  for (int i = 0; i < N; ++i)
    for (int leg = 0; leg < 4; ++leg)
      if (p.contact(i, leg))
        for (int c = 0; c < 3; ++c) {
          TrajectoryMatrix u = zero_u, x;
          u(i, 3 * leg + c) = 1.0;
          RollOut(p, u, &x);
          for (int k = 0; k < N; ++k)
            M.block<12, 1>(12 * k, col) = sq.cwiseProduct((x.row(k) - x_free.row(k)).transpose());
          M(12 * N + col, col) = std::sqrt(p.force_weight[c]);
          ++col;
        }
  for (int k = 0; k < N; ++k)
    rhs.segment<12>(12 * k) = -sq.cwiseProduct((x_free.row(k) - p.x_ref.row(k)).transpose());
  const Eigen::VectorXd z_ls = M.colPivHouseholderQr().solve(rhs);
  const Eigen::VectorXd z = -f.qp().H.llt().solve(f.qp().g);
  EXPECT_LT((z - z_ls).cwiseAbs().maxCoeff(), 1e-6 * (1 + z_ls.cwiseAbs().maxCoeff()));
}

TEST(FormulationTest, BuildDoesNotAllocateAfterTheFirstAtAGivenSize) {
  // A trot shifted by one step each solve keeps n; a new state and reference each time.
  std::vector<MpcProblem> problems;
  for (int phase = 0; phase < 4; ++phase)
    problems.push_back(testing::MakeProblem(Gait::kTrot, 20, 40 + phase, 0.4, 0.0, 0.3, phase));
  CondensedFormulation cond;
  cond.Setup(20);
  SparseFormulation all, st;
  all.Setup(20, true);
  st.Setup(20, false);
  OcpFormulation ocp;
  ocp.Setup(20);
  auto build_all = [&](const MpcProblem& p) {
    cond.Build(p);
    all.Build(p);
    st.Build(p);
    ocp.Build(p);
  };
  build_all(problems[0]);  // warm-up: first use of the trot sizes
  quadmpc::testing::AllocationCounter counter;
  for (int round = 0; round < 2; ++round)
    for (const MpcProblem& p : problems) build_all(p);
  EXPECT_EQ(counter.count(), 0);
}

}  // namespace
}  // namespace quadmpc::mpc
