#include "service/qp/ocp_qp.h"

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "service/qp/ocp_to_sparse.h"
#include "service/qp/sparse_qp.h"
#include "tests/service/qp/sparse_test_problems.h"

namespace quadmpc::qp {
namespace {

TEST(OcpQpTest, ResizeGivesAConsistentProblem) {
  OcpQp ocp;
  ocp.Resize({3, 3, 2}, {2, 0, 1}, {1, 2, 0});
  EXPECT_EQ(ocp.horizon(), 2);
  EXPECT_EQ(CheckOcpQp(ocp), "");
  EXPECT_EQ(ocp.stages[1].A.rows(), 2);
  EXPECT_EQ(ocp.stages[2].A.rows(), 0);
  EXPECT_THROW(ocp.Resize({3, 3}, {1}, {0, 0}), std::invalid_argument);
}

TEST(OcpQpTest, CheckNamesTheBadField) {
  OcpQp ocp;
  ocp.Resize({3, 3}, {2, 0}, {1, 0});
  OcpQp bad = ocp;
  bad.stages[0].B.resize(3, 1);
  EXPECT_NE(CheckOcpQp(bad).find("stages[0].B is 3x1, expected 3x2"), std::string::npos);
  bad = ocp;
  bad.stages[0].lbu[1] = 2.0;
  bad.stages[0].ubu[1] = 1.0;
  EXPECT_NE(CheckOcpQp(bad).find("lbu/ubu row 1"), std::string::npos);
  bad = ocp;
  bad.x0.resize(2);
  EXPECT_NE(CheckOcpQp(bad).find("x0 has 2 entries"), std::string::npos);
  bad = ocp;
  bad.stages[1].q.resize(4);
  EXPECT_NE(CheckOcpQp(bad).find("stages[1].q"), std::string::npos);
  EXPECT_EQ(CheckOcpQp(OcpQp{}), "stages is empty; need N+1 >= 1 stages");
}

TEST(OcpQpTest, SparseConversionPreservesObjectiveAndConstraints) {
  const OcpQp ocp = test_problems::RandomOcpQp(3, {2, 0, 1, 2}, {1, 2, 0, 1}, 5, true);
  OcpSparseLayout layout;
  const SparseQp sp = OcpToSparse(ocp, &layout);
  EXPECT_EQ(CheckSparseQp(sp), "");
  // A random point: objective equal, and row values equal the OCP expressions.
  OcpSolution sol;
  sol.Resize(ocp);
  Eigen::VectorXd v = Eigen::VectorXd::LinSpaced(sp.num_variables(), -1.0, 1.3);
  SparseToOcpSolution(ocp, layout, v, Eigen::VectorXd::Zero(sp.num_constraints()), &sol);
  EXPECT_NEAR(SparseObjective(sp, v), OcpObjective(ocp, sol), 1e-12);
  const Eigen::VectorXd Av = sp.A * v;
  for (int k = 0; k < 3; ++k) {
    const OcpStage& s = ocp.stages[k];
    const Eigen::VectorXd dyn = s.A * sol.x[k] + s.B * sol.u[k] - sol.x[k + 1];
    EXPECT_LT((Av.segment(layout.dynamics_row[k], 3) - dyn).norm(), 1e-12);
    EXPECT_NEAR(sp.l[layout.dynamics_row[k]], -s.b[0], 1e-15);
    const Eigen::VectorXd g = s.C * sol.x[k] + s.D * sol.u[k];
    EXPECT_LT((Av.segment(layout.g_row[k], s.num_constraints()) - g).norm(), 1e-12);
  }
  EXPECT_LT((Av.head(3) - sol.x[0]).norm(), 1e-15);
  EXPECT_LT((sp.l.head(3) - ocp.x0).norm(), 1e-15);
  // Round trip of multipliers.
  const Eigen::VectorXd y = Eigen::VectorXd::LinSpaced(sp.num_constraints(), 2.0, -1.0);
  SparseToOcpSolution(ocp, layout, v, y, &sol);
  EXPECT_EQ(sol.pi[1][2], y[layout.dynamics_row[1] + 2]);
  EXPECT_EQ(sol.y_bx[0][1], y[1]);
}

TEST(OcpQpTest, DropZerosShrinksThePatternOnly) {
  const OcpQp ocp = test_problems::RandomOcpQp(4, {2, 2, 0}, {0, 1, 0}, 2, false);
  OcpQp sparse_ocp = ocp;
  sparse_ocp.stages[0].A(1, 2) = 0.0;
  const SparseQp full = OcpToSparse(sparse_ocp);
  const SparseQp dropped = OcpToSparse(sparse_ocp, nullptr, {true});
  EXPECT_LT(dropped.A.nonZeros(), full.A.nonZeros());
  EXPECT_LT((Eigen::MatrixXd(full.A) - Eigen::MatrixXd(dropped.A)).norm(), 1e-15);
}

TEST(SparseQpTest, CheckNamesTheBadField) {
  SparseQp qp = test_problems::RandomSparseQp(4, 3, 0.5, 1);
  EXPECT_EQ(CheckSparseQp(qp), "");
  SparseQp bad = qp;
  bad.A.resize(3, 5);
  EXPECT_NE(CheckSparseQp(bad).find("A has 5 columns, expected n = 4"), std::string::npos);
  bad = qp;
  bad.P.coeffRef(2, 1) = 1.0;
  EXPECT_NE(CheckSparseQp(bad).find("below the diagonal"), std::string::npos);
  bad = qp;
  bad.u.resize(2);
  EXPECT_NE(CheckSparseQp(bad).find("u has 2 entries"), std::string::npos);
  EXPECT_FALSE(HasNonFiniteData(qp));
}

}  // namespace
}  // namespace quadmpc::qp
