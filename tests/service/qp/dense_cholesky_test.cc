#include "service/qp/dense_cholesky.h"

#include <cmath>
#include <limits>
#include <random>

#include <Eigen/Cholesky>
#include <Eigen/Dense>
#include <gtest/gtest.h>

namespace quadmpc::qp {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// Random symmetric positive definite matrix with condition number about `condition`.
Eigen::MatrixXd RandomSpd(int n, double condition, unsigned seed) {
  std::mt19937 gen(seed);
  std::normal_distribution<double> normal;
  Eigen::MatrixXd G(n, n);
  for (int i = 0; i < n * n; ++i) G.data()[i] = normal(gen);
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(G);
  const Eigen::MatrixXd Q = qr.householderQ();
  Eigen::VectorXd eigenvalues(n);
  for (int i = 0; i < n; ++i)
    eigenvalues[i] = std::pow(condition, n > 1 ? -double(i) / (n - 1) : 0.0);
  return Q * eigenvalues.asDiagonal() * Q.transpose();
}

// The lower triangle of H in storage of leading dimension ld, everything else NaN (so a
// read of the upper triangle or past the matrix poisons the factor).
Eigen::MatrixXd Storage(const Eigen::MatrixXd& H, int ld) {
  const int n = static_cast<int>(H.rows());
  Eigen::MatrixXd S = Eigen::MatrixXd::Constant(ld, n, kNaN);
  for (int j = 0; j < n; ++j) S.col(j).segment(j, n - j) = H.col(j).tail(n - j);
  return S;
}

TEST(DenseCholeskyTest, MatchesEigenLltOnAllPanelAndTailSizes) {
  // Every remainder of the panel widths (4, 8) and of the row blocks (1–2 packets + rows).
  for (int n = 1; n <= 300; n += (n < 40 ? 1 : 23)) {
    for (const int extra : {0, 3}) {
      const int ld = n + extra;
      const Eigen::MatrixXd H = RandomSpd(n, 1e6, static_cast<unsigned>(n));
      Eigen::MatrixXd S = Storage(H, ld);
      ASSERT_TRUE(CholeskyInPlace(S.data(), n, ld)) << "n = " << n;
      const Eigen::MatrixXd L = S.topRows(n).triangularView<Eigen::Lower>();
      const Eigen::MatrixXd L_eigen = H.llt().matrixL();
      EXPECT_LE((L - L_eigen).cwiseAbs().maxCoeff(), 1e-9 * L_eigen.cwiseAbs().maxCoeff())
          << "n = " << n;
      EXPECT_LE((L * L.transpose() - H).cwiseAbs().maxCoeff(), 1e-13 * n) << "n = " << n;
      // The strict upper triangle and the rows past n are untouched.
      for (int j = 0; j < n; ++j) {
        for (int i = 0; i < ld; ++i) {
          if (i < j || i >= n) {
            ASSERT_TRUE(std::isnan(S(i, j))) << "n = " << n << " (" << i << ", " << j << ")";
          }
        }
      }
    }
  }
}

TEST(DenseCholeskyTest, RejectsMatricesThatAreNotPositiveDefinite) {
  for (const int n : {1, 5, 60, 130}) {
    for (const int bad : {0, n / 2, n - 1}) {
      // Indefinite: one negative eigenvalue, large or small (a zero one may leave a tiny
      // positive pivot after rounding: that is the caller's min_pivot test).
      for (const double eigenvalue : {-1.0, -1e-3}) {
        Eigen::MatrixXd H = RandomSpd(n, 10.0, 7u + static_cast<unsigned>(n));
        const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(H);
        Eigen::VectorXd values = eig.eigenvalues();
        values[bad] = eigenvalue;
        H = eig.eigenvectors() * values.asDiagonal() * eig.eigenvectors().transpose();
        Eigen::MatrixXd S = Storage(H, n);
        EXPECT_FALSE(CholeskyInPlace(S.data(), n, n))
            << "n = " << n << " eigenvalue " << eigenvalue;
      }
      // A NaN on the diagonal.
      Eigen::MatrixXd H = RandomSpd(n, 10.0, 11u);
      H(bad, bad) = kNaN;
      Eigen::MatrixXd S = Storage(H, n);
      EXPECT_FALSE(CholeskyInPlace(S.data(), n, n)) << "n = " << n << " NaN at " << bad;
    }
  }
  // n = 0: nothing to do.
  EXPECT_TRUE(CholeskyInPlace(nullptr, 0, 1));
}

}  // namespace
}  // namespace quadmpc::qp
