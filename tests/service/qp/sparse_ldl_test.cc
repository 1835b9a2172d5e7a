#include "service/qp/sparse_ldl.h"

#include <random>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "tests/support/alloc_counter.h"

namespace quadmpc::qp {
namespace {

// Random quasi-definite matrix [P + δI  A'; A  −D] (upper triangle stored).
Eigen::MatrixXd RandomQuasiDefinite(int n, int m, unsigned seed) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  Eigen::MatrixXd M = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      if (u01(gen) < 0.2) M(i, j) = uni(gen);
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(n + m, n + m);
  K.topLeftCorner(n, n) = M.transpose() * M + 0.1 * Eigen::MatrixXd::Identity(n, n);
  for (int i = 0; i < m; ++i)
    for (int j = 0; j < n; ++j)
      if (u01(gen) < 0.3) K(n + i, j) = K(j, n + i) = uni(gen);
  for (int i = 0; i < m; ++i) K(n + i, n + i) = -(0.1 + u01(gen));
  return K;
}

Eigen::SparseMatrix<double> UpperSparse(const Eigen::MatrixXd& K) {
  const Eigen::MatrixXd U = K.triangularView<Eigen::Upper>();
  Eigen::SparseMatrix<double> S = U.sparseView();
  S.makeCompressed();
  return S;
}

TEST(SparseLdlTest, SolvesQuasiDefiniteSystemsLikeADenseLu) {
  for (unsigned seed = 0; seed < 12; ++seed) {
    const int n = 3 + 5 * static_cast<int>(seed), m = 2 + 4 * static_cast<int>(seed);
    const Eigen::MatrixXd K = RandomQuasiDefinite(n, m, seed);
    SparseLdl ldl;
    ldl.Setup(UpperSparse(K));
    ASSERT_TRUE(ldl.Factor());
    EXPECT_EQ(ldl.num_positive_pivots(), n);
    const Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(n + m, -1.0, 2.0);
    Eigen::VectorXd x = b;
    ldl.Solve(x);
    const Eigen::VectorXd ref = K.fullPivLu().solve(b);
    EXPECT_LT((x - ref).lpNorm<Eigen::Infinity>(), 1e-9 * (1 + ref.lpNorm<Eigen::Infinity>()))
        << "seed " << seed;
  }
}

TEST(SparseLdlTest, RefactorsNewValuesInPlaceWithoutAllocating) {
  const Eigen::MatrixXd K = RandomQuasiDefinite(20, 15, 7);
  const Eigen::SparseMatrix<double> S = UpperSparse(K);
  SparseLdl ldl;
  ldl.Setup(S);
  ASSERT_TRUE(ldl.Factor());
  // Scale the negative block (as an ADMM ρ change does) through values().
  Eigen::MatrixXd K2 = K;
  K2.bottomRightCorner(15, 15) *= 3.0;
  const Eigen::SparseMatrix<double> S2 = UpperSparse(K2);
  ASSERT_EQ(S2.nonZeros(), ldl.num_values());
  Eigen::VectorXd x = Eigen::VectorXd::Ones(35);
  quadmpc::testing::AllocationCounter counter;
  std::copy(S2.valuePtr(), S2.valuePtr() + S2.nonZeros(), ldl.values());
  const bool ok = ldl.Factor();
  ldl.Solve(x);
  EXPECT_EQ(counter.count(), 0);
  ASSERT_TRUE(ok);
  const Eigen::VectorXd ref = K2.fullPivLu().solve(Eigen::VectorXd::Ones(35));
  EXPECT_LT((x - ref).lpNorm<Eigen::Infinity>(), 1e-9);
}

TEST(SparseLdlTest, RejectsBadPatterns) {
  Eigen::SparseMatrix<double> lower(2, 2);
  lower.insert(0, 0) = 1.0;
  lower.insert(1, 0) = 1.0;
  lower.insert(1, 1) = 1.0;
  lower.makeCompressed();
  SparseLdl ldl;
  try {
    ldl.Setup(lower);
    FAIL() << "expected a throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("below the diagonal"), std::string::npos);
  }
  Eigen::SparseMatrix<double> no_diag(2, 2);
  no_diag.insert(0, 0) = 1.0;
  no_diag.insert(0, 1) = 1.0;
  no_diag.makeCompressed();
  try {
    ldl.Setup(no_diag);
    FAIL() << "expected a throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("diagonal entry 1 missing"), std::string::npos);
  }
}

TEST(SparseLdlTest, ReportsAZeroPivot) {
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(2, 2);
  K(0, 0) = 1.0;
  K(0, 1) = K(1, 0) = 1.0;
  K(1, 1) = 1.0;  // singular: [1 1; 1 1]
  SparseLdl ldl;
  ldl.Setup(UpperSparse(K));
  EXPECT_FALSE(ldl.Factor());
}

}  // namespace
}  // namespace quadmpc::qp
