#include "service/qp/problem_io.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <vector>

#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

namespace quadmpc::qp {
namespace {

namespace fs = std::filesystem;

std::string Where(const std::string& file, int line) {
  return line > 0 ? file + ":" + std::to_string(line) : file;
}

std::string Megabytes(double bytes) {
  char buffer[40];
  std::snprintf(buffer, sizeof(buffer), "%.0f MB", bytes / 1e6);
  return buffer;
}

// What reading a problem directory (and a sparse solve of it) may allocate, charged
// before each allocation whose size a file declares.
class MemoryBudget {
 public:
  explicit MemoryBudget(double bytes) : budget_(bytes) {}
  void Charge(double bytes, const std::string& file, int line, const std::string& what) {
    used_ += bytes;
    if (used_ <= budget_) return;
    throw ProblemFileError(file, line,
                           what + " needs about " + Megabytes(used_) +
                               " to read and solve, above the memory budget of " +
                               Megabytes(budget_) +
                               " (declared sizes are checked before allocating)");
  }

 private:
  double budget_;
  double used_ = 0.0;
};

// Per variable and per row of A: the reader's vectors and index arrays and a sparse
// solver's work vectors (ADMM keeps about twenty of length n + m).
constexpr double kBytesPerVariableOrRow = 200.0;

// Which values a file may hold: P, q, A finite; l, u also +-inf (never NaN).
enum class Values { kFinite, kBounds };

struct Entry {
  int row;  // 0-based
  int col;  // 0-based
  double value;
  int line;
};

struct MatrixFile {
  std::string name;
  int rows = 0;
  int cols = 0;
  bool symmetric = false;
  int size_line = 0;
  int last_line = 0;
  std::vector<Entry> entries;
};

std::string Lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return std::tolower(c); });
  return s;
}

std::vector<std::string> Tokens(const std::string& line) {
  std::vector<std::string> tokens;
  std::istringstream in(line);
  std::string t;
  while (in >> t) tokens.push_back(t);
  return tokens;
}

bool IsBlankOrComment(const std::string& line) {
  for (char c : line) {
    if (c == '%') return true;
    if (!std::isspace(static_cast<unsigned char>(c))) return false;
  }
  return true;
}

bool ParseDouble(const std::string& token, double* value) {
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(token.c_str(), &end);
  if (end == token.c_str() || *end != '\0') return false;
  // Overflow gives ±HUGE_VAL (= ±inf), which is what a huge bound means anyway.
  *value = v;
  return true;
}

bool ParseIndex(const std::string& token, long* value) {
  errno = 0;
  char* end = nullptr;
  const long v = std::strtol(token.c_str(), &end, 10);
  if (end == token.c_str() || *end != '\0' || errno == ERANGE) return false;
  *value = v;
  return true;
}

// Reads one Matrix Market file into entries (0-based), checking the header, the size
// line (against the bytes that follow it and the memory budget, before allocating),
// indices, values (`values`) and counts.
MatrixFile ReadMatrixMarket(const fs::path& path, Values values, MemoryBudget* budget) {
  MatrixFile m;
  m.name = path.string();
  std::error_code ec;
  if (fs::is_directory(path, ec)) throw ProblemFileError(m.name, 0, "is a directory, not a file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ProblemFileError(m.name, 0, "cannot open file");
  const std::uintmax_t file_size = fs::file_size(path, ec);
  if (ec) throw ProblemFileError(m.name, 0, "cannot read its size: " + ec.message());
  auto fail = [&](int line, const std::string& message) {
    throw ProblemFileError(m.name, line, message);
  };
  std::string text;
  int line = 0;
  if (!std::getline(in, text)) fail(1, "empty file, expected a %%MatrixMarket header");
  line = 1;
  const std::vector<std::string> header = Tokens(text);
  const std::string expected =
      "expected '%%MatrixMarket matrix coordinate|array real|integer general|symmetric'";
  if (header.size() != 5 || Lower(header[0]) != "%%matrixmarket" || Lower(header[1]) != "matrix") {
    fail(line, expected + ", got '" + text + "'");
  }
  const std::string format = Lower(header[2]);
  const std::string field = Lower(header[3]);
  const std::string symmetry = Lower(header[4]);
  if (format != "coordinate" && format != "array") {
    fail(line, "unknown format '" + header[2] + "' (" + expected.substr(9) + ")");
  }
  if (field != "real" && field != "integer" && field != "double") {
    fail(line, "unsupported field '" + header[3] + "': only real or integer matrices");
  }
  if (symmetry != "general" && symmetry != "symmetric") {
    fail(line, "unsupported symmetry '" + header[4] + "': only general or symmetric");
  }
  m.symmetric = symmetry == "symmetric";
  const bool coordinate = format == "coordinate";

  // Size line.
  std::vector<std::string> tokens;
  for (;;) {
    if (!std::getline(in, text)) fail(line, "missing size line");
    ++line;
    if (!IsBlankOrComment(text)) break;
  }
  tokens = Tokens(text);
  const std::size_t size_tokens = coordinate ? 3 : 2;
  long rows = 0, cols = 0, count = 0;
  if (tokens.size() != size_tokens || !ParseIndex(tokens[0], &rows) ||
      !ParseIndex(tokens[1], &cols) || (coordinate && !ParseIndex(tokens[2], &count)) || rows < 0 ||
      cols < 0 || count < 0) {
    fail(line, std::string("expected the size line '") +
                   (coordinate ? "ROWS COLS ENTRIES" : "ROWS COLS") +
                   "' (non-negative integers), got '" + text + "'");
  }
  if (m.symmetric && rows != cols)
    fail(line, "a symmetric matrix must be square, got " + std::to_string(rows) + "x" +
                   std::to_string(cols));
  if (rows > 100000000 || cols > 100000000) {
    fail(line, "matrix too large: " + std::to_string(rows) + "x" + std::to_string(cols) +
                   " (at most 100000000 rows and columns)");
  }
  m.rows = static_cast<int>(rows);
  m.cols = static_cast<int>(cols);
  m.size_line = line;
  if (!coordinate) { count = m.symmetric ? rows * (rows + 1) / 2 : rows * cols; }
  // Each entry needs at least "I J V" (5 characters) or "V" (1) and a separator: nothing
  // is sized by more entries than the rest of the file can hold (a count beyond it ends
  // in "expected N entries, found K" at the end of the file).
  const std::streamoff here = in.tellg();
  const double rest = here < 0 ? 0.0 : static_cast<double>(file_size) - static_cast<double>(here);
  const double per_entry = coordinate ? 6.0 : 2.0;
  const long can_hold =
      static_cast<long>(std::min<double>(static_cast<double>(count), rest / per_entry + 1.0));
  budget->Charge(100.0 * static_cast<double>(can_hold), m.name, line,
                 "reading " + std::to_string(can_hold) + (coordinate ? " entries" : " values"));
  m.entries.reserve(static_cast<std::size_t>(can_hold));
  auto check_value = [&](double v, long i, long j, const std::string& token) {
    if (std::isnan(v) || (values == Values::kFinite && std::isinf(v))) {
      fail(line, "value '" + token + "' at (" + std::to_string(i) + ", " + std::to_string(j) +
                     ") is not finite (" +
                     (values == Values::kFinite ? "P, q and A must be finite"
                                                : "l and u may be +-inf, never NaN") +
                     ")");
    }
  };

  // Entries.
  long found = 0;
  long array_index = 0;                       // column-major position for array files
  long symmetric_row = 0, symmetric_col = 0;  // position in a symmetric array file
  while (std::getline(in, text)) {
    ++line;
    if (IsBlankOrComment(text)) continue;
    tokens = Tokens(text);
    if (coordinate) {
      if (found == count)
        fail(line, "more entries than the " + std::to_string(count) + " declared");
      long i = 0, j = 0;
      double v = 0.0;
      if (tokens.size() != 3 || !ParseIndex(tokens[0], &i) || !ParseIndex(tokens[1], &j)) {
        fail(line, "expected 'ROW COL VALUE', got '" + text + "'");
      }
      if (!ParseDouble(tokens[2], &v)) fail(line, "bad value '" + tokens[2] + "'");
      if (i < 1 || i > rows || j < 1 || j > cols) {
        fail(line, "index (" + std::to_string(i) + ", " + std::to_string(j) + ") outside the " +
                       std::to_string(rows) + "x" + std::to_string(cols) + " matrix");
      }
      check_value(v, i, j, tokens[2]);
      m.entries.push_back({static_cast<int>(i - 1), static_cast<int>(j - 1), v, line});
      ++found;
    } else {
      for (const std::string& t : tokens) {
        if (found == count)
          fail(line, "more values than the " + std::to_string(count) + " declared");
        double v = 0.0;
        if (!ParseDouble(t, &v)) fail(line, "bad value '" + t + "'");
        int i = 0, j = 0;
        if (m.symmetric) {  // lower triangle by columns
          i = static_cast<int>(symmetric_row);
          j = static_cast<int>(symmetric_col);
          if (++symmetric_row == rows) symmetric_row = ++symmetric_col;
        } else {
          i = static_cast<int>(array_index % std::max<long>(rows, 1));
          j = static_cast<int>(array_index / std::max<long>(rows, 1));
        }
        check_value(v, i + 1, j + 1, t);
        if (v != 0.0) m.entries.push_back({i, j, v, line});
        ++array_index;
        ++found;
      }
    }
  }
  m.last_line = line;
  if (found != count) {
    fail(line, "expected " + std::to_string(count) + (coordinate ? " entries" : " values") +
                   ", found " + std::to_string(found) + " (end of file)");
  }
  return m;
}

Eigen::SparseMatrix<double> ToSparse(int rows, int cols, const std::vector<Entry>& entries) {
  std::vector<Eigen::Triplet<double>> triplets;
  triplets.reserve(entries.size());
  for (const Entry& e : entries) triplets.emplace_back(e.row, e.col, e.value);
  Eigen::SparseMatrix<double> s(rows, cols);
  s.setFromTriplets(triplets.begin(), triplets.end());
  s.makeCompressed();
  return s;
}

Eigen::SparseMatrix<double> ReadHessian(const MatrixFile& f) {
  if (f.rows != f.cols) {
    throw ProblemFileError(
        f.name, f.size_line,
        "P must be square, got " + std::to_string(f.rows) + "x" + std::to_string(f.cols));
  }
  std::vector<Entry> upper;
  upper.reserve(f.entries.size());
  const bool has_lower =
      std::any_of(f.entries.begin(), f.entries.end(), [](const Entry& e) { return e.row > e.col; });
  if (f.symmetric) {  // either triangle: mirror into the upper one
    for (Entry e : f.entries) {
      if (e.row > e.col) std::swap(e.row, e.col);
      upper.push_back(e);
    }
  } else if (!has_lower) {  // OSQP's convention: upper triangle
    upper = f.entries;
  } else {  // the whole matrix: check symmetry, keep the upper triangle
    const Eigen::SparseMatrix<double> full = ToSparse(f.rows, f.cols, f.entries);
    const Eigen::SparseMatrix<double> transposed = full.transpose();
    const Eigen::SparseMatrix<double> difference = full - transposed;
    for (int k = 0; k < difference.outerSize(); ++k) {
      for (Eigen::SparseMatrix<double>::InnerIterator it(difference, k); it; ++it) {
        const double a = full.coeff(it.row(), it.col());
        const double b = full.coeff(it.col(), it.row());
        if (std::abs(a - b) > 1e-12 * std::max({1.0, std::abs(a), std::abs(b)})) {
          int line = f.size_line;
          for (const Entry& e : f.entries) {
            if ((e.row == it.row() && e.col == it.col()) ||
                (e.row == it.col() && e.col == it.row())) {
              line = e.line;
              break;
            }
          }
          std::ostringstream msg;
          msg.precision(17);
          msg << "P holds entries below the diagonal, so it must be the whole symmetric matrix, "
                 "but P("
              << it.row() + 1 << ", " << it.col() + 1 << ") = " << a << " != P(" << it.col() + 1
              << ", " << it.row() + 1 << ") = " << b;
          throw ProblemFileError(f.name, line, msg.str());
        }
      }
    }
    for (const Entry& e : f.entries) {
      if (e.row <= e.col) upper.push_back(e);
    }
  }
  return ToSparse(f.rows, f.cols, upper);
}

Eigen::VectorXd ReadVector(const MatrixFile& f, int expected, const std::string& what) {
  if (expected == 0 && static_cast<long>(f.rows) * f.cols == 0) return Eigen::VectorXd(0);
  if (f.cols != 1 && f.rows != 1) {
    throw ProblemFileError(f.name, f.size_line,
                           what + " must be a vector (k x 1 or 1 x k), got " +
                               std::to_string(f.rows) + "x" + std::to_string(f.cols));
  }
  const bool column = f.cols == 1;
  const int length = column ? f.rows : f.cols;
  if (length != expected) {
    throw ProblemFileError(
        f.name, f.size_line,
        what + " has " + std::to_string(length) + " entries, expected " + std::to_string(expected));
  }
  Eigen::VectorXd v = Eigen::VectorXd::Zero(expected);
  for (const Entry& e : f.entries) v[column ? e.row : e.col] += e.value;
  return v;
}

// The line holding vector entry i (array or coordinate), for error messages.
int LineOf(const MatrixFile& f, int i) {
  for (const Entry& e : f.entries) {
    if ((f.cols == 1 ? e.row : e.col) == i) return e.line;
  }
  return f.size_line;
}

std::string Number(double v) {
  char buffer[40];
  std::snprintf(buffer, sizeof(buffer), "%.17g", v);
  return buffer;
}

double Finite(double v) {
  if (v >= kInfinity) return kInfinity;
  if (v <= -kInfinity) return -kInfinity;
  return v;
}

void WriteCoordinate(const fs::path& path, const Eigen::SparseMatrix<double>& M,
                     const std::string& comment) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error(path.string() + ": cannot open for writing");
  out << "%%MatrixMarket matrix coordinate real general\n% " << comment << "\n"
      << M.rows() << " " << M.cols() << " " << M.nonZeros() << "\n";
  for (int k = 0; k < M.outerSize(); ++k) {
    for (Eigen::SparseMatrix<double>::InnerIterator it(M, k); it; ++it) {
      out << it.row() + 1 << " " << it.col() + 1 << " " << Number(it.value()) << "\n";
    }
  }
  if (!out) throw std::runtime_error(path.string() + ": write failed");
}

void WriteArray(const fs::path& path, const Eigen::VectorXd& v, const std::string& comment) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error(path.string() + ": cannot open for writing");
  out << "%%MatrixMarket matrix array real general\n% " << comment << "\n" << v.size() << " 1\n";
  for (Eigen::Index i = 0; i < v.size(); ++i) out << Number(Finite(v[i])) << "\n";
  if (!out) throw std::runtime_error(path.string() + ": write failed");
}

}  // namespace

ProblemFileError::ProblemFileError(std::string file, int line, const std::string& message)
    : std::runtime_error(Where(file, line) + ": " + message), file_(std::move(file)), line_(line) {}

SparseQp ReadProblemDirectory(const std::filesystem::path& directory, double memory_budget_bytes) {
  std::error_code ec;
  if (!fs::is_directory(directory, ec)) {
    throw ProblemFileError(
        directory.string(), 0,
        fs::exists(directory, ec)
            ? "is not a directory (a problem is a directory of P.mtx, q.mtx, ...)"
            : "no such directory");
  }
  MemoryBudget budget(memory_budget_bytes);
  const fs::path p_path = directory / "P.mtx";
  const MatrixFile p_file = ReadMatrixMarket(p_path, Values::kFinite, &budget);
  const int n = p_file.rows;
  budget.Charge(kBytesPerVariableOrRow * n, p_file.name, p_file.size_line,
                "n = " + std::to_string(n));
  SparseQp qp;
  qp.P = ReadHessian(p_file);
  const MatrixFile q_file = ReadMatrixMarket(directory / "q.mtx", Values::kFinite, &budget);
  qp.q = ReadVector(q_file, n, "q (n = " + std::to_string(n) + " from " + p_file.name + ")");

  const fs::path a_path = directory / "A.mtx";
  const fs::path l_path = directory / "l.mtx";
  const fs::path u_path = directory / "u.mtx";
  if (!fs::exists(a_path) && !fs::exists(l_path) && !fs::exists(u_path)) {
    qp.A.resize(0, n);
    qp.l.resize(0);
    qp.u.resize(0);
    return qp;
  }
  const MatrixFile a_file = ReadMatrixMarket(a_path, Values::kFinite, &budget);
  if (a_file.cols != n && !(a_file.rows == 0 && a_file.cols == 0)) {
    throw ProblemFileError(a_file.name, a_file.size_line,
                           "A has " + std::to_string(a_file.cols) + " columns, expected n = " +
                               std::to_string(n) + " (from " + p_file.name + ")");
  }
  const int m = a_file.rows;
  budget.Charge(kBytesPerVariableOrRow * m, a_file.name, a_file.size_line,
                "m = " + std::to_string(m));
  if (a_file.symmetric) {  // mirror a symmetric A (unusual but well defined)
    std::vector<Entry> all = a_file.entries;
    for (const Entry& e : a_file.entries) {
      if (e.row != e.col) all.push_back({e.col, e.row, e.value, e.line});
    }
    qp.A = ToSparse(a_file.rows, n, all);
  } else {
    qp.A = ToSparse(a_file.rows, n, a_file.entries);
  }
  const std::string from_a = " (m = " + std::to_string(m) + " from " + a_file.name + ")";
  const MatrixFile l_file = ReadMatrixMarket(l_path, Values::kBounds, &budget);
  qp.l = ReadVector(l_file, m, "l" + from_a);
  const MatrixFile u_file = ReadMatrixMarket(u_path, Values::kBounds, &budget);
  qp.u = ReadVector(u_file, m, "u" + from_a);
  for (int i = 0; i < m; ++i) {
    if (qp.l[i] > qp.u[i]) {
      std::ostringstream msg;
      msg.precision(17);
      msg << "l[" << i + 1 << "] = " << qp.l[i] << " is above u[" << i + 1 << "] = " << qp.u[i]
          << " (" << u_file.name << ":" << LineOf(u_file, i) << ")";
      throw ProblemFileError(l_file.name, LineOf(l_file, i), msg.str());
    }
  }
  return qp;
}

std::string FindIndefiniteHessian(const SparseQp& qp) {
  const Eigen::Index n = qp.P.rows();
  if (n == 0 || qp.P.nonZeros() == 0) return "";
  double largest = 0.0;
  for (int k = 0; k < qp.P.outerSize(); ++k) {
    for (Eigen::SparseMatrix<double>::InnerIterator it(qp.P, k); it; ++it) {
      largest = std::max(largest, std::abs(it.value()));
    }
  }
  if (!std::isfinite(largest)) return "P holds non-finite values";
  if (largest == 0.0) return "";
  // Sylvester: the LDL^T pivots of P + shift I have the signs of its eigenvalues. The
  // shift (relative to the largest entry) keeps a semidefinite P factorisable.
  const double shift = kIndefiniteTolerance * largest;
  Eigen::SparseMatrix<double> identity(n, n);
  identity.setIdentity();
  const Eigen::SparseMatrix<double> upper = qp.P.triangularView<Eigen::Upper>();
  const Eigen::SparseMatrix<double> shifted = upper + shift * identity;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Upper> ldlt(shifted);
  std::ostringstream msg;
  msg.precision(6);
  if (ldlt.info() != Eigen::Success) {
    msg << "P is not positive semidefinite: P + " << shift << " I cannot be factorised";
    return msg.str();
  }
  const Eigen::VectorXd d = ldlt.vectorD();
  const Eigen::Index negative = (d.array() < 0.0).count();
  if (negative == 0) return "";
  msg << "P is not positive semidefinite (a nonconvex QP, which no solver here takes): P + "
      << shift << " I has " << negative << " negative eigenvalue" << (negative == 1 ? "" : "s")
      << " (LDL^T pivots; smallest " << d.minCoeff() << ")";
  return msg.str();
}

void WriteProblemDirectory(const std::filesystem::path& directory, const SparseQp& qp) {
  fs::create_directories(directory);
  const Eigen::SparseMatrix<double> P_upper = qp.P.triangularView<Eigen::Upper>();
  WriteCoordinate(directory / "P.mtx", P_upper, "quadmpc QP: P (upper triangle)");
  WriteArray(directory / "q.mtx", qp.q, "quadmpc QP: q");
  WriteCoordinate(directory / "A.mtx", qp.A, "quadmpc QP: A");
  WriteArray(directory / "l.mtx", qp.l, "quadmpc QP: l (+-1e20 = infinite)");
  WriteArray(directory / "u.mtx", qp.u, "quadmpc QP: u (+-1e20 = infinite)");
}

SparseQp ToSparseQp(const DenseQp& qp) {
  const int n = qp.num_variables();
  const int m = qp.num_constraints();
  SparseQp out;
  std::vector<Eigen::Triplet<double>> triplets;
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i <= j; ++i) {
      if (qp.H(i, j) != 0.0) triplets.emplace_back(i, j, qp.H(i, j));
    }
  }
  out.P.resize(n, n);
  out.P.setFromTriplets(triplets.begin(), triplets.end());
  out.P.makeCompressed();
  out.q = qp.g;
  std::vector<int> bounded;
  for (int j = 0; j < n; ++j) {
    if (qp.lb[j] > -kInfinity || qp.ub[j] < kInfinity) bounded.push_back(j);
  }
  const int rows = m + static_cast<int>(bounded.size());
  triplets.clear();
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < m; ++i) {
      if (qp.A(i, j) != 0.0) triplets.emplace_back(i, j, qp.A(i, j));
    }
  }
  out.l.resize(rows);
  out.u.resize(rows);
  for (int i = 0; i < m; ++i) {
    out.l[i] = Finite(qp.lbA[i]);
    out.u[i] = Finite(qp.ubA[i]);
  }
  for (std::size_t k = 0; k < bounded.size(); ++k) {
    const int j = bounded[k];
    const int row = m + static_cast<int>(k);
    triplets.emplace_back(row, j, 1.0);
    out.l[row] = Finite(qp.lb[j]);
    out.u[row] = Finite(qp.ub[j]);
  }
  out.A.resize(rows, n);
  out.A.setFromTriplets(triplets.begin(), triplets.end());
  out.A.makeCompressed();
  return out;
}

void WriteProblemDirectory(const std::filesystem::path& directory, const DenseQp& qp) {
  WriteProblemDirectory(directory, ToSparseQp(qp));
}

DenseQp ToDenseQp(const SparseQp& qp) {
  const int n = qp.num_variables();
  const int m = qp.num_constraints();
  DenseQp out(n, m);
  const Eigen::SparseMatrix<double> full = qp.P.selfadjointView<Eigen::Upper>();
  out.H = Eigen::MatrixXd(full);
  out.g = qp.q;
  if (m > 0) out.A = Eigen::MatrixXd(qp.A);
  out.lbA = qp.l;
  out.ubA = qp.u;
  return out;
}

}  // namespace quadmpc::qp
