// quadmpc-qp — solve a QP problem directory with a registered solver.
//
//   quadmpc-qp solve DIR [--solver NAME] [--eps TOL] [--max-iter K] [--json]
//   quadmpc-qp list-solvers
//
// DIR holds P.mtx q.mtx A.mtx l.mtx u.mtx (service/qp/problem_io.h). --json prints one
// object: status, solver, objective, iterations, solve_time_s, prim_res, dual_res, x, y
// (y: multipliers of the rows of A, y > 0 at an active upper bound), plus "error" when
// the files could not be read or the solver found the input invalid (e.g. a semidefinite
// P for the dual active set; the reason also goes to stderr).
//
// Exit codes: 0 solved or solved_inaccurate; 1 any other solver outcome (infeasible,
// iteration cap, non-finite or invalid input); 2 malformed problem files or command line;
// 3 the solver does not support the problem (status "unsupported").
#include <cmath>
#include <cstdio>
#include <iostream>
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
    qp = quadmpc::qp::ReadProblemDirectory(directory);
  } catch (const quadmpc::qp::ProblemFileError& e) {
    std::cerr << "quadmpc-qp: " << e.what() << "\n";
    if (json) {
      nlohmann::ordered_json out = {{"status", "invalid_input"}, {"solver", solver->name}, {"error", e.what()}};
      std::cout << out.dump() << "\n";
    }
    return kExitMalformed;
  }
  const quadmpc::qp::SparseSolveResult result = solver->solve(qp, options);
  const SolveStatus status = result.info.status;
  if (!result.message.empty()) {
    std::cerr << "quadmpc-qp: " << solver->name << ": invalid input: " << result.message << "\n";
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
    std::cout << out.dump() << "\n";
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

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"quadmpc-qp: solve OSQP-form QP problem directories (Matrix Market files "
               "P.mtx q.mtx A.mtx l.mtx u.mtx)"};
  app.require_subcommand(1);

  CLI::App* solve = app.add_subcommand("solve", "solve the problem in DIR");
  std::string directory;
  std::string solver_name = quadmpc::qp::RegisteredSolvers().front().name;
  double eps = 0.0;
  int max_iterations = 0;
  bool json = false;
  solve->add_option("DIR", directory, "problem directory")->required();
  solve->add_option("--solver", solver_name, "solver name (see list-solvers)")->capture_default_str();
  CLI::Option* eps_option =
      solve->add_option("--eps", eps, "absolute and relative tolerance (> 0)")
          ->check(CLI::PositiveNumber);
  CLI::Option* iter_option =
      solve->add_option("--max-iter", max_iterations, "iteration cap (>= 1)")
          ->check(CLI::PositiveNumber);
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
  return Solve(directory, solver_name, options, json);
}
