// quadmpc-qp — solve a QP problem directory with a registered solver.
//
//   quadmpc-qp solve DIR [--solver NAME] [--eps TOL] [--max-iter K] [--memory-budget MB] [--json]
//   quadmpc-qp list-solvers
//
// DIR holds P.mtx q.mtx A.mtx l.mtx u.mtx (service/qp/problem_io.h). --json prints one
// object: status, solver, objective, iterations, solve_time_s, prim_res, dual_res, x, y
// (y: multipliers of the rows of A, y > 0 at an active upper bound), plus "error" when
// the files could not be read or the solver found the input invalid (e.g. a semidefinite
// P for the dual active set; the reason also goes to stderr).
//
// Exit codes: 0 solved or solved_inaccurate; 1 any other solver outcome (infeasible,
// iteration cap, invalid input such as a semidefinite P for the dual active set);
// 2 bad problem files (malformed, non-finite values with file and line, sizes beyond the
// file or the memory budget, an indefinite P) or command line, and any unexpected error
// (never an abort); 3 the solver does not support the problem (status "unsupported",
// e.g. riccati_ipm, or a dense form beyond the memory budget).
//
// JSON output replaces bytes that are not UTF-8 (e.g. quoted from a bad file) with U+FFFD.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <new>
#include <string>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "service/qp/problem_io.h"
#include "service/qp/solver_registry.h"

namespace {

using quadmpc::qp::SolveStatus;

constexpr int kExitSolved = 0;
constexpr int kExitNotSolved = 1;
constexpr int kExitMalformed = 2;
constexpr int kExitUnsupported = 3;

// dump() throws on invalid UTF-8 (an error message quoting a bad file); replace instead.
std::string Dump(const nlohmann::ordered_json& j) {
  return j.dump(-1, ' ', false, nlohmann::ordered_json::error_handler_t::replace);
}

nlohmann::ordered_json Array(const Eigen::VectorXd& v) {
  nlohmann::ordered_json a = nlohmann::ordered_json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(v[i]);  // NaN/inf print as null
  return a;
}

void PrintVector(const char* name, const Eigen::VectorXd& v) {
  std::printf("%-12s", name);
  for (Eigen::Index i = 0; i < v.size(); ++i) std::printf(" %.10g", v[i]);
  std::printf("\n");
}

void PrintError(bool json, const std::string& solver, const std::string& status,
                const std::string& message) {
  std::cerr << "quadmpc-qp: " << message << "\n";
  if (json) {
    nlohmann::ordered_json out = {{"status", status}, {"solver", solver}, {"error", message}};
    std::cout << Dump(out) << "\n";
  }
}

int Solve(const std::string& directory, const std::string& solver_name,
          const quadmpc::qp::SolveOptions& options, bool json) {
  const quadmpc::qp::RegisteredSolver* solver = quadmpc::qp::FindSolver(solver_name);
  if (solver == nullptr) {
    std::cerr << "quadmpc-qp: unknown solver '" << solver_name
              << "' (see quadmpc-qp list-solvers)\n";
    return kExitMalformed;
  }
  quadmpc::qp::SparseQp qp;
  try {
    qp = quadmpc::qp::ReadProblemDirectory(
        directory, options.memory_budget_bytes.value_or(quadmpc::qp::kDefaultMemoryBudgetBytes));
  } catch (const quadmpc::qp::ProblemFileError& e) {
    PrintError(json, solver->name, "invalid_input", e.what());
    return kExitMalformed;
  }
  // A nonconvex QP is a bad problem file for every solver here.
  if (const std::string why = quadmpc::qp::FindIndefiniteHessian(qp); !why.empty()) {
    PrintError(json, solver->name, "invalid_input",
               (std::filesystem::path(directory) / "P.mtx").string() + ": " + why);
    return kExitMalformed;
  }
  const quadmpc::qp::SparseSolveResult result = solver->solve(qp, options);
  const SolveStatus status = result.info.status;
  if (!result.message.empty()) {
    std::cerr << "quadmpc-qp: " << solver->name << ": "
              << (status == SolveStatus::kUnsupported ? "unsupported: " : "invalid input: ")
              << result.message << "\n";
  }
  if (json) {
    nlohmann::ordered_json out;
    out["status"] = std::string(quadmpc::qp::ToString(status));
    out["solver"] = solver->name;
    out["objective"] = result.info.objective;
    out["iterations"] = result.info.iterations;
    out["solve_time_s"] = result.info.solve_time_s;
    out["prim_res"] = result.info.primal_residual;
    out["dual_res"] = result.info.dual_residual;
    out["x"] = Array(result.x);
    out["y"] = Array(result.y);
    if (!result.message.empty()) out["error"] = result.message;
    std::cout << Dump(out) << "\n";
  } else {
    std::printf("%-12s %s\n", "status", std::string(quadmpc::qp::ToString(status)).c_str());
    std::printf("%-12s %s\n", "solver", solver->name.c_str());
    std::printf("%-12s %.17g\n", "objective", result.info.objective);
    std::printf("%-12s %d\n", "iterations", result.info.iterations);
    std::printf("%-12s %.6g s\n", "solve_time", result.info.solve_time_s);
    std::printf("%-12s %.3g\n", "prim_res", result.info.primal_residual);
    std::printf("%-12s %.3g\n", "dual_res", result.info.dual_residual);
    PrintVector("x", result.x);
    PrintVector("y", result.y);
  }
  if (quadmpc::qp::IsSolved(status)) return kExitSolved;
  if (status == SolveStatus::kUnsupported) return kExitUnsupported;
  return kExitNotSolved;
}

int Main(int argc, char** argv) {
  CLI::App app{
      "quadmpc-qp: solve OSQP-form QP problem directories (Matrix Market files "
      "P.mtx q.mtx A.mtx l.mtx u.mtx)"};
  app.require_subcommand(1);

  CLI::App* solve = app.add_subcommand("solve", "solve the problem in DIR");
  std::string directory;
  std::string solver_name = quadmpc::qp::RegisteredSolvers().front().name;
  double eps = 0.0;
  int max_iterations = 0;
  bool json = false;
  solve->add_option("DIR", directory, "problem directory")->required();
  solve->add_option("--solver", solver_name, "solver name (see list-solvers)")
      ->capture_default_str();
  CLI::Option* eps_option = solve->add_option("--eps", eps, "absolute and relative tolerance (> 0)")
                                ->check(CLI::PositiveNumber);
  CLI::Option* iter_option = solve->add_option("--max-iter", max_iterations, "iteration cap (>= 1)")
                                 ->check(CLI::PositiveNumber);
  double memory_budget_mb = quadmpc::qp::kDefaultMemoryBudgetBytes / 1e6;
  solve
      ->add_option("--memory-budget", memory_budget_mb,
                   "MB the reader and solver may allocate; larger declared sizes are refused")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  solve->add_flag("--json", json, "print one JSON object");

  CLI::App* list = app.add_subcommand("list-solvers", "print the solvers, one a line");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : kExitMalformed;
  }

  if (*list) {
    for (const auto& s : quadmpc::qp::RegisteredSolvers()) {
      std::printf("%s  %s\n", s.name.c_str(), s.description.c_str());
    }
    return 0;
  }
  quadmpc::qp::SolveOptions options;
  if (*eps_option) options.eps = eps;
  if (*iter_option) options.max_iterations = max_iterations;
  options.memory_budget_bytes = memory_budget_mb * 1e6;
  return Solve(directory, solver_name, options, json);
}

}  // namespace

// Nothing escapes as an abort: an allocation beyond the machine or any other exception is
// reported and exits 2.
int main(int argc, char** argv) {
  try {
    return Main(argc, argv);
  } catch (const std::bad_alloc&) {
    std::fputs(
        "quadmpc-qp: out of memory (lower --memory-budget to refuse such problems up front)\n",
        stderr);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "quadmpc-qp: unexpected error: %s\n", e.what());
  } catch (...) { std::fputs("quadmpc-qp: unexpected error\n", stderr); }
  return kExitMalformed;
}
