#include "service/qp/dense_qp.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

namespace quadmpc::qp {
namespace {

TEST(DenseQpTest, ResizeGivesZeroDataAndInfiniteBounds) {
  DenseQp qp(3, 2);
  EXPECT_EQ(qp.num_variables(), 3);
  EXPECT_EQ(qp.num_constraints(), 2);
  EXPECT_TRUE(qp.H.isZero());
  EXPECT_EQ(qp.A.rows(), 2);
  EXPECT_EQ(qp.lb[1], -kInfinity);
  EXPECT_EQ(qp.ubA[0], kInfinity);
  EXPECT_FALSE(CheckDenseQp(qp).has_value());
}

TEST(DenseQpTest, CheckRejectsBadSizesBoundsAndNonFinite) {
  DenseQp qp(2, 1);
  qp.lb.resize(3);
  EXPECT_EQ(CheckDenseQp(qp), SolveStatus::kInvalidInput);
  qp.Resize(2, 1);
  qp.lbA[0] = 1.0;
  qp.ubA[0] = 0.0;
  EXPECT_EQ(CheckDenseQp(qp), SolveStatus::kInvalidInput);
  qp.Resize(2, 1);
  qp.lb[0] = kInfinity;
  EXPECT_EQ(CheckDenseQp(qp), SolveStatus::kInvalidInput);
  qp.Resize(2, 1);
  qp.H(1, 0) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(CheckDenseQp(qp), SolveStatus::kNonFiniteInput);
  qp.Resize(2, 1);
  qp.ub[1] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(CheckDenseQp(qp), SolveStatus::kNonFiniteInput);
  qp.Resize(2, 1);
  qp.ub[1] = std::numeric_limits<double>::infinity();  // ±inf bounds mean "none"
  EXPECT_FALSE(CheckDenseQp(qp).has_value());
}

TEST(DenseQpTest, ObjectiveAndKktOfHandSolvedProblem) {
  // min ½(x0² + x1²) − x0 − x1  s.t.  x0 + x1 ≤ 1  →  x = (½, ½), y = ½.
  DenseQp qp(2, 1);
  qp.H.setIdentity();
  qp.g << -1.0, -1.0;
  qp.A << 1.0, 1.0;
  qp.ubA[0] = 1.0;
  Eigen::Vector2d x(0.5, 0.5);
  Eigen::VectorXd y = Eigen::VectorXd::Constant(1, 0.5);
  Eigen::Vector2d z = Eigen::Vector2d::Zero();
  EXPECT_DOUBLE_EQ(DenseQpObjective(qp, x), 0.25 - 1.0);
  KktResiduals r = ComputeKktResiduals(qp, x, y, z);
  EXPECT_NEAR(r.dual, 0.0, 1e-15);
  EXPECT_NEAR(r.primal, 0.0, 1e-15);
  EXPECT_NEAR(r.complementarity, 0.0, 1e-15);
  // A wrong-signed multiplier at an infinite bound counts in full.
  y[0] = -0.5;
  r = ComputeKktResiduals(qp, x, y, z);
  EXPECT_DOUBLE_EQ(r.complementarity, 0.5);
  EXPECT_DOUBLE_EQ(r.dual, 1.0);
}

}  // namespace
}  // namespace quadmpc::qp
