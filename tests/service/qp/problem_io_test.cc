#include "service/qp/problem_io.h"

#include <unistd.h>

#include <filesystem>
#include <limits>
#include <fstream>
#include <string>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "service/qp/dual_active_set.h"
#include "service/qp/solver_registry.h"
#include "tests/service/qp/random_qp.h"

namespace quadmpc::qp {
namespace {

namespace fs = std::filesystem;

const fs::path kData = fs::path(QUADMPC_SOURCE_DIR) / "tests" / "data" / "qp";

// A fresh directory per test, removed afterwards.
class ProblemIoTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("quadmpc_qp_io_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  void Write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name) << text;
  }
  // A valid 2-variable, 1-row problem; tests overwrite single files.
  void WriteValid() {
    Write("P.mtx", "%%MatrixMarket matrix coordinate real general\n2 2 3\n1 1 2\n1 2 0.5\n2 2 1\n");
    Write("q.mtx", "%%MatrixMarket matrix array real general\n2 1\n1\n-1\n");
    Write("A.mtx", "%%MatrixMarket matrix coordinate real general\n1 2 2\n1 1 1\n1 2 1\n");
    Write("l.mtx", "%%MatrixMarket matrix array real general\n1 1\n-1\n");
    Write("u.mtx", "%%MatrixMarket matrix array real general\n1 1\n1\n");
  }
  // Expects ReadProblemDirectory to throw with `where` ("FILE:LINE") and `what` in the message.
  void ExpectError(const std::string& file, int line, const std::string& what) {
    try {
      (void)ReadProblemDirectory(dir_);
      FAIL() << "expected ProblemFileError";
    } catch (const ProblemFileError& e) {
      const std::string message = e.what();
      EXPECT_EQ(fs::path(e.file()).filename().string(), file) << message;
      EXPECT_EQ(e.line(), line) << message;
      const std::string where =
          (dir_ / file).string() + (line > 0 ? ":" + std::to_string(line) : "");
      EXPECT_EQ(message.rfind(where + ": ", 0), 0u) << message;
      EXPECT_NE(message.find(what), std::string::npos) << message;
    }
  }
  fs::path dir_;
};

Eigen::MatrixXd Dense(const Eigen::SparseMatrix<double>& s) { return Eigen::MatrixXd(s); }

TEST_F(ProblemIoTest, ReadsCommittedSmallProblem) {
  const SparseQp qp = ReadProblemDirectory(kData / "small");
  ASSERT_EQ(qp.num_variables(), 3);
  ASSERT_EQ(qp.num_constraints(), 4);
  Eigen::Matrix3d P_upper;
  P_upper << 4, 1, 0, 0, 2, 0, 0, 0, 1;
  EXPECT_EQ(Dense(qp.P), P_upper);
  EXPECT_EQ(qp.q, Eigen::Vector3d(1, 1, -1));
  EXPECT_EQ(qp.A.nonZeros(), 6);
  EXPECT_EQ(qp.A.coeff(1, 2), 1.0);
  EXPECT_EQ(qp.l[0], 1.0);
  EXPECT_LE(qp.l[1], -kInfinity);
  EXPECT_LE(qp.l[3], -kInfinity);  // -1e30
  EXPECT_EQ(qp.u, Eigen::Vector4d(1, 2, 0.7, 0.5));
  EXPECT_TRUE(CheckSparseQp(qp).empty());
}

TEST_F(ProblemIoTest, UpperFullAndSymmetricHessiansAgree) {
  WriteValid();
  const Eigen::MatrixXd upper = Dense(ReadProblemDirectory(dir_).P);
  Eigen::Matrix2d expected;
  expected << 2, 0.5, 0, 1;
  EXPECT_EQ(upper, expected);
  // The whole matrix (an entry below the diagonal).
  Write("P.mtx",
        "%%MatrixMarket matrix coordinate real general\n2 2 4\n1 1 2\n2 1 0.5\n1 2 0.5\n2 2 1\n");
  EXPECT_EQ(Dense(ReadProblemDirectory(dir_).P), expected);
  // Symmetric header, lower triangle (Matrix Market's convention) ...
  Write("P.mtx", "%%MatrixMarket matrix coordinate real symmetric\n2 2 3\n1 1 2\n2 1 0.5\n2 2 1\n");
  EXPECT_EQ(Dense(ReadProblemDirectory(dir_).P), expected);
  // ... or upper triangle.
  Write("P.mtx", "%%MatrixMarket matrix coordinate real symmetric\n2 2 3\n1 1 2\n1 2 0.5\n2 2 1\n");
  EXPECT_EQ(Dense(ReadProblemDirectory(dir_).P), expected);
  // Array format, whole matrix, and symmetric array (lower triangle by columns).
  Write("P.mtx", "%%MatrixMarket matrix array real general\n2 2\n2\n0.5\n0.5\n1\n");
  EXPECT_EQ(Dense(ReadProblemDirectory(dir_).P), expected);
  Write("P.mtx", "%%MatrixMarket matrix array real symmetric\n2 2\n2\n0.5\n1\n");
  EXPECT_EQ(Dense(ReadProblemDirectory(dir_).P), expected);
  // Array format with zeros below the diagonal only: the upper triangle.
  Write("P.mtx", "%%MatrixMarket matrix array real general\n2 2\n2\n0\n0.5\n1\n");
  EXPECT_EQ(Dense(ReadProblemDirectory(dir_).P), expected);
}

TEST_F(ProblemIoTest, VectorsInAnyFormatAndInfinities) {
  WriteValid();
  Write("q.mtx", "%%MatrixMarket matrix coordinate real general\n% comment\n\n2 1 1\n2 1 -3\n");
  Write("l.mtx", "%%MatrixMarket matrix array real general\n1 1\n-inf\n");
  Write("u.mtx", "%%MatrixMarket matrix array integer general\n1 1\n100000000000000000000\n");
  SparseQp qp = ReadProblemDirectory(dir_);
  EXPECT_EQ(qp.q, Eigen::Vector2d(0, -3));
  EXPECT_LE(qp.l[0], -kInfinity);
  EXPECT_GE(qp.u[0], kInfinity);
  Write("q.mtx", "%%MatrixMarket matrix array real general\n1 2\n5 6\n");  // 1 x n, two per line
  qp = ReadProblemDirectory(dir_);
  EXPECT_EQ(qp.q, Eigen::Vector2d(5, 6));
}

TEST_F(ProblemIoTest, NoConstraints) {
  const SparseQp files = ReadProblemDirectory(kData / "unconstrained");
  EXPECT_EQ(files.num_constraints(), 0);
  EXPECT_EQ(files.A.rows(), 0);
  EXPECT_EQ(files.A.cols(), 2);
  EXPECT_TRUE(CheckSparseQp(files).empty());
  WriteValid();
  fs::remove(dir_ / "A.mtx");
  fs::remove(dir_ / "l.mtx");
  fs::remove(dir_ / "u.mtx");
  const SparseQp absent = ReadProblemDirectory(dir_);
  EXPECT_EQ(absent.num_constraints(), 0);
  EXPECT_EQ(absent.A.cols(), 2);
  EXPECT_TRUE(CheckSparseQp(absent).empty());
}

TEST_F(ProblemIoTest, MalformedFilesNameFileAndLine) {
  WriteValid();
  Write("P.mtx", "%%MatrixMarket matrix coordinate real general\n2 2 3\n1 1 2\n1 2 0.5\n2 2 x\n");
  ExpectError("P.mtx", 5, "bad value 'x'");
  Write("P.mtx", "%%MatrixMarket matrix coordinate real general\n2 2 3\n1 1 2\n3 2 0.5\n2 2 1\n");
  ExpectError("P.mtx", 4, "index (3, 2) outside the 2x2 matrix");
  Write("P.mtx", "%%MatrixMarket matrix coordinate real general\n2 2 3\n1 1 2\n1 2\n2 2 1\n");
  ExpectError("P.mtx", 4, "expected 'ROW COL VALUE'");
  Write("P.mtx", "%%MatrixMarket matrix coordinate real general\n2 2 3\n1 1 2\n2 2 1\n");
  ExpectError("P.mtx", 4, "expected 3 entries, found 2 (end of file)");
  Write("P.mtx", "%%MatrixMarket matrix coordinate real general\n2 2 1\n1 1 2\n2 2 1\n");
  ExpectError("P.mtx", 4, "more entries than the 1 declared");
  Write("P.mtx", "%%MatrixMarket matrix coordinate real general\n2 2\n1 1 2\n");
  ExpectError("P.mtx", 2, "expected the size line 'ROWS COLS ENTRIES'");
  Write("P.mtx", "%%MatrixMarket matrix coordinate real general\n% only a comment\n");
  ExpectError("P.mtx", 2, "missing size line");
  Write("P.mtx", "MatrixMarket matrix coordinate real general\n2 2 0\n");
  ExpectError("P.mtx", 1, "expected '%%MatrixMarket");
  Write("P.mtx", "%%MatrixMarket matrix coordinate pattern general\n2 2 0\n");
  ExpectError("P.mtx", 1, "unsupported field 'pattern'");
  Write("P.mtx", "%%MatrixMarket matrix coordinate complex general\n2 2 0\n");
  ExpectError("P.mtx", 1, "unsupported field 'complex'");
  Write("P.mtx", "%%MatrixMarket matrix coordinate real skew-symmetric\n2 2 0\n");
  ExpectError("P.mtx", 1, "unsupported symmetry 'skew-symmetric'");
  Write("P.mtx", "%%MatrixMarket matrix coordinate real general\n2 3 0\n");
  ExpectError("P.mtx", 2, "P must be square, got 2x3");
  Write("P.mtx", "%%MatrixMarket matrix coordinate real general\n2 2 3\n1 1 2\n2 1 0.5\n2 2 1\n");
  ExpectError("P.mtx", 4, "must be the whole symmetric matrix, but P(2, 1) = 0.5 != P(1, 2) = 0");
  Write("P.mtx", "%%MatrixMarket matrix array real general\n2 2\n2\n0.5\n0.5\n");
  ExpectError("P.mtx", 5, "expected 4 values, found 3 (end of file)");
  fs::remove(dir_ / "P.mtx");
  ExpectError("P.mtx", 0, "cannot open file");
}

TEST_F(ProblemIoTest, InconsistentSizesNameTheFile) {
  WriteValid();
  Write("q.mtx", "%%MatrixMarket matrix array real general\n3 1\n1\n2\n3\n");
  ExpectError("q.mtx", 2, "q (n = 2 from");
  Write("q.mtx", "%%MatrixMarket matrix array real general\n2 2\n1\n2\n3\n4\n");
  ExpectError("q.mtx", 2, "must be a vector (k x 1 or 1 x k), got 2x2");
  WriteValid();
  Write("A.mtx", "%%MatrixMarket matrix coordinate real general\n1 3 1\n1 1 1\n");
  ExpectError("A.mtx", 2, "A has 3 columns, expected n = 2");
  WriteValid();
  Write("u.mtx", "%%MatrixMarket matrix array real general\n2 1\n1\n1\n");
  ExpectError("u.mtx", 2, "u (m = 1 from");
  WriteValid();
  Write("l.mtx", "%%MatrixMarket matrix array real general\n% lower\n1 1\n3\n");
  ExpectError("l.mtx", 4, "l[1] = 3 is above u[1] = 1");
  WriteValid();
  fs::remove(dir_ / "u.mtx");
  ExpectError("u.mtx", 0, "cannot open file");
}

TEST_F(ProblemIoTest, NonFiniteValuesNameFileLineAndEntry) {
  WriteValid();
  Write("P.mtx", "%%MatrixMarket matrix coordinate real general\n2 2 3\n1 1 2\n1 2 nan\n2 2 1\n");
  ExpectError("P.mtx", 4, "value 'nan' at (1, 2) is not finite (P, q and A must be finite)");
  WriteValid();
  Write("q.mtx", "%%MatrixMarket matrix array real general\n2 1\n1\n-inf\n");
  ExpectError("q.mtx", 4, "value '-inf' at (2, 1) is not finite");
  WriteValid();
  // strtod overflows 1e400 to inf: not a number P, q or A may hold.
  Write("A.mtx", "%%MatrixMarket matrix coordinate real general\n1 2 2\n1 1 1\n1 2 1e400\n");
  ExpectError("A.mtx", 4, "value '1e400' at (1, 2) is not finite");
  WriteValid();
  Write("l.mtx", "%%MatrixMarket matrix array real general\n1 1\nNaN\n");
  ExpectError("l.mtx", 3, "value 'NaN' at (1, 1) is not finite (l and u may be +-inf, never NaN)");
  // Infinite bounds stay allowed.
  WriteValid();
  Write("l.mtx", "%%MatrixMarket matrix array real general\n1 1\n-inf\n");
  EXPECT_EQ(ReadProblemDirectory(dir_).l[0], -std::numeric_limits<double>::infinity());
}

TEST_F(ProblemIoTest, DeclaredSizesBeyondTheMemoryBudgetAreRefusedBeforeAllocating) {
  // 1e8 variables in a 90-byte file: every entry absent, so only the budget can refuse it
  // (before: 3.9-4.7 GB allocated, then std::bad_alloc).
  Write("P.mtx", "%%MatrixMarket matrix coordinate real general\n100000000 100000000 0\n");
  Write("q.mtx", "%%MatrixMarket matrix coordinate real general\n100000000 1 0\n");
  ExpectError("P.mtx", 2,
              "n = 100000000 needs about 20000 MB to read and solve, above the memory "
              "budget of 2000 MB");
  WriteValid();
  Write("A.mtx", "%%MatrixMarket matrix coordinate real general\n50000000 2 0\n");
  ExpectError("A.mtx", 2, "m = 50000000 needs about");
  // The budget is a parameter: the valid 2-variable problem fits 10 kB, not 1 kB.
  WriteValid();
  EXPECT_EQ(ReadProblemDirectory(dir_, 1e4).num_variables(), 2);
  try {
    (void)ReadProblemDirectory(dir_, 1e3);
    FAIL() << "expected ProblemFileError";
  } catch (const ProblemFileError& e) {
    EXPECT_NE(std::string(e.what()).find("above the memory budget of 0 MB"), std::string::npos)
        << e.what();
  }
}

TEST_F(ProblemIoTest, EntryCountsBeyondTheFileEndAtTheEndOfTheFile) {
  WriteValid();
  Write("P.mtx", "%%MatrixMarket matrix coordinate real general\n2 2 50000000\n1 1 2\n2 2 1\n");
  ExpectError("P.mtx", 4, "expected 50000000 entries, found 2 (end of file)");
  WriteValid();
  Write("q.mtx", "%%MatrixMarket matrix array real general\n100000000 1\n1\n-1\n");
  ExpectError("q.mtx", 4, "expected 100000000 values, found 2 (end of file)");
}

TEST_F(ProblemIoTest, DirectoryAndFileMixUpsAreNamed) {
  auto message = [](const fs::path& dir) -> std::string {
    try {
      (void)ReadProblemDirectory(dir);
    } catch (const ProblemFileError& e) { return e.what(); }
    return "no error";
  };
  EXPECT_EQ(message(dir_ / "absent"), (dir_ / "absent").string() + ": no such directory");
  WriteValid();
  EXPECT_NE(message(dir_ / "q.mtx").find("q.mtx: is not a directory"), std::string::npos);
  fs::remove(dir_ / "P.mtx");
  fs::create_directory(dir_ / "P.mtx");
  EXPECT_EQ(message(dir_), (dir_ / "P.mtx").string() + ": is a directory, not a file");
}

TEST(IndefiniteHessianTest, SylvesterPivotsFindTheNegativeEigenvalue) {
  SparseQp qp;
  qp.P.resize(3, 3);
  auto set = [&](std::initializer_list<Eigen::Triplet<double>> entries) {
    qp.P.setFromTriplets(entries.begin(), entries.end());
  };
  set({{0, 0, 4.0}, {0, 1, 1.0}, {1, 1, 2.0}, {2, 2, 1.0}});  // positive definite
  EXPECT_EQ(FindIndefiniteHessian(qp), "");
  set({{0, 0, 1.0}, {0, 1, 1.0}, {1, 1, 1.0}});  // [1 1; 1 1] ⊕ 0: semidefinite
  EXPECT_EQ(FindIndefiniteHessian(qp), "");
  set({{0, 0, 1.0}, {0, 1, 2.0}, {1, 1, 1.0}, {2, 2, 1.0}});  // eigenvalues 3, -1, 1
  EXPECT_NE(FindIndefiniteHessian(qp).find("has 1 negative eigenvalue"), std::string::npos)
      << FindIndefiniteHessian(qp);
  set({{0, 0, 1.0}, {1, 1, -0.01}, {2, 2, -1.0}});
  EXPECT_NE(FindIndefiniteHessian(qp).find("P is not positive semidefinite"), std::string::npos);
  EXPECT_NE(FindIndefiniteHessian(qp).find("has 2 negative eigenvalues"), std::string::npos);
  set({});  // an LP
  EXPECT_EQ(FindIndefiniteHessian(qp), "");
}

// The registry's ADMM refuses a nonconvex QP (before: diag(1, -0.01) in a box "solved").
TEST_F(ProblemIoTest, AdmmRefusesAnIndefiniteHessian) {
  const SparseQp qp = ReadProblemDirectory(fs::path(QUADMPC_SOURCE_DIR) / "tests" / "data" /
                                           "bad_files" / "qp" / "indefinite_P");
  const SparseSolveResult r = FindSolver("admm")->solve(qp, {});
  EXPECT_EQ(r.info.status, SolveStatus::kInvalidInput);
  EXPECT_NE(r.message.find("P is not positive semidefinite"), std::string::npos) << r.message;
}

// The dense solver refuses a dense form beyond the budget instead of allocating it.
TEST_F(ProblemIoTest, DenseSolverAnswersUnsupportedBeyondTheMemoryBudget) {
  const SparseQp qp = ReadProblemDirectory(kData / "small");
  SolveOptions options;
  options.memory_budget_bytes = 100.0;  // the 3 x 3 dense form needs 8 (27 + 24) bytes
  const SparseSolveResult r = FindSolver("dual_active_set")->solve(qp, options);
  EXPECT_EQ(r.info.status, SolveStatus::kUnsupported);
  EXPECT_NE(r.message.find("the dense form of this problem (n = 3, m = 4) needs about"),
            std::string::npos)
      << r.message;
  options.memory_budget_bytes = 1000.0;
  EXPECT_EQ(FindSolver("dual_active_set")->solve(qp, options).info.status, SolveStatus::kSolved);
}

TEST_F(ProblemIoTest, DenseExportRoundTripsAndSolvesTheSame) {
  testing::RandomQpOptions o;
  o.n = 12;
  o.m = 9;
  o.equality_fraction = 0.2;
  o.bounded_fraction = 0.5;
  o.density = 0.4;
  const DenseQp dense = testing::RandomFeasibleQp(o);
  WriteProblemDirectory(dir_, dense);
  const SparseQp read = ReadProblemDirectory(dir_);
  const SparseQp direct = ToSparseQp(dense);
  // 17 significant digits: exact round trip.
  EXPECT_EQ(Dense(read.P), Dense(direct.P));
  EXPECT_EQ(read.q, direct.q);
  EXPECT_EQ(Dense(read.A), Dense(direct.A));
  EXPECT_EQ(read.l, direct.l);
  EXPECT_EQ(read.u, direct.u);
  int bounded = 0;
  for (int j = 0; j < o.n; ++j) bounded += (dense.lb[j] > -kInfinity || dense.ub[j] < kInfinity);
  EXPECT_EQ(read.num_constraints(), o.m + bounded);
  EXPECT_EQ(Dense(read.P), Eigen::MatrixXd(dense.H.triangularView<Eigen::Upper>()));

  // Same optimum from the original and from the files; multipliers map to [y; z_E].
  DualActiveSetSolver original;
  original.Setup(o.n, o.m);
  ASSERT_EQ(original.Solve(dense), SolveStatus::kSolved);
  const DenseQp converted = ToDenseQp(read);
  DualActiveSetSolver from_files;
  from_files.Setup(converted.num_variables(), converted.num_constraints());
  ASSERT_EQ(from_files.Solve(converted), SolveStatus::kSolved);
  EXPECT_LT((original.x() - from_files.x()).cwiseAbs().maxCoeff(), 1e-8);
  EXPECT_LT((original.y() - from_files.y().head(o.m)).cwiseAbs().maxCoeff(), 1e-7);
  int row = o.m;
  for (int j = 0; j < o.n; ++j) {
    if (dense.lb[j] > -kInfinity || dense.ub[j] < kInfinity) {
      EXPECT_NEAR(original.z()[j], from_files.y()[row], 1e-7);
      ++row;
    }
  }
  const KktResiduals r = ComputeKktResiduals(read, from_files.x(), from_files.y());
  EXPECT_LE(r.primal, 1e-6);
  EXPECT_LE(r.dual, 1e-6);
  EXPECT_LE(r.complementarity, 1e-6);
}

TEST_F(ProblemIoTest, SparseWriteReadRoundTrip) {
  const SparseQp qp = ReadProblemDirectory(kData / "small");
  WriteProblemDirectory(dir_, qp);
  const SparseQp again = ReadProblemDirectory(dir_);
  EXPECT_EQ(Dense(again.P), Dense(qp.P));
  EXPECT_EQ(again.q, qp.q);
  EXPECT_EQ(Dense(again.A), Dense(qp.A));
  EXPECT_EQ(again.u, qp.u);
  EXPECT_EQ(again.l[0], qp.l[0]);
  EXPECT_EQ(again.l[3], -kInfinity);  // -1e30 is written as -1e20
}

}  // namespace
}  // namespace quadmpc::qp
