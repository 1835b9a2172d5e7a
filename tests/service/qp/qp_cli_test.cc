// Runs the quadmpc-qp binary on the problem directories in tests/data/qp and checks its
// JSON answers and exit codes.

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "service/qp/problem_io.h"
#include "service/qp/solver_registry.h"

namespace quadmpc::qp {
namespace {

namespace fs = std::filesystem;

const fs::path kData = fs::path(QUADMPC_SOURCE_DIR) / "tests" / "data" / "qp";

struct CliRun {
  int exit_code = -1;
  std::string out;
};

// Runs quadmpc-qp with `arguments` (stderr discarded), capturing stdout.
CliRun RunCli(const std::string& arguments) {
  const std::string command =
      std::string("\"") + QUADMPC_QP_CLI + "\" " + arguments + " 2>/dev/null";
  CliRun run;
  FILE* pipe = ::popen(command.c_str(), "r");
  if (pipe == nullptr) return run;
  std::array<char, 4096> buffer;
  std::size_t got;
  while ((got = std::fread(buffer.data(), 1, buffer.size(), pipe)) > 0)
    run.out.append(buffer.data(), got);
  const int status = ::pclose(pipe);
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return run;
}

std::string Dir(const std::string& name) { return "\"" + (kData / name).string() + "\""; }

Eigen::VectorXd ToVector(const nlohmann::json& array) {
  Eigen::VectorXd v(static_cast<Eigen::Index>(array.size()));
  for (std::size_t i = 0; i < array.size(); ++i)
    v[static_cast<Eigen::Index>(i)] = array[i].get<double>();
  return v;
}

TEST(QpCliTest, SolvesSmallProblemAndPrintsJson) {
  const CliRun run = RunCli("solve " + Dir("small") + " --json");
  ASSERT_EQ(run.exit_code, 0) << run.out;
  const nlohmann::json j = nlohmann::json::parse(run.out);
  EXPECT_EQ(j.at("status"), "solved");
  EXPECT_EQ(j.at("solver"), "dual_active_set");
  for (const char* key : {"objective", "iterations", "solve_time_s", "prim_res", "dual_res"}) {
    EXPECT_TRUE(j.at(key).is_number()) << key;
  }
  // Check the answer against the KKT conditions of the problem as read from the files.
  const SparseQp qp = ReadProblemDirectory(kData / "small");
  const Eigen::VectorXd x = ToVector(j.at("x"));
  const Eigen::VectorXd y = ToVector(j.at("y"));
  ASSERT_EQ(x.size(), 3);
  ASSERT_EQ(y.size(), 4);
  const KktResiduals r = ComputeKktResiduals(qp, x, y);
  EXPECT_LE(r.primal, 1e-9);
  EXPECT_LE(r.dual, 1e-9);
  EXPECT_LE(r.complementarity, 1e-9);
  EXPECT_NEAR(j.at("objective").get<double>(), SparseObjective(qp, x), 1e-12);
  EXPECT_GT(y[3], 0.0);  // x3 <= 0.5 active at its upper bound: y > 0 (OSQP's sign)
}

// P = diag(4, 0): the dense dual active set rejects it and says why (JSON "error", exit
// 1); ADMM solves it (unique optimum x = (0.5, 0.5): x1 + x2 >= 1 active).
TEST(QpCliTest, SemidefinitePIsRejectedByTheDenseSolverWithItsReason) {
  const CliRun das = RunCli("solve " + Dir("semidefinite") + " --json");
  EXPECT_EQ(das.exit_code, 1) << das.out;
  const nlohmann::json j = nlohmann::json::parse(das.out);
  EXPECT_EQ(j.at("status"), "invalid_input");
  EXPECT_NE(j.at("error").get<std::string>().find("not positive definite"), std::string::npos);
  const CliRun admm = RunCli("solve " + Dir("semidefinite") + " --solver admm --eps 1e-8 --json");
  ASSERT_EQ(admm.exit_code, 0) << admm.out;
  const nlohmann::json a = nlohmann::json::parse(admm.out);
  EXPECT_EQ(a.at("status"), "solved");
  EXPECT_FALSE(a.contains("error"));
  EXPECT_NEAR(a.at("x")[0].get<double>(), 0.5, 1e-5);
  EXPECT_NEAR(a.at("x")[1].get<double>(), 0.5, 1e-5);
}

TEST(QpCliTest, ExitCodesForOutcomes) {
  CliRun run = RunCli("solve " + Dir("infeasible") + " --json");
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_EQ(nlohmann::json::parse(run.out).at("status"), "primal_infeasible");

  run = RunCli("solve " + Dir("small") + " --json --max-iter 1");
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_EQ(nlohmann::json::parse(run.out).at("status"), "max_iterations");

  run = RunCli("solve " + Dir("unconstrained") + " --json --eps 1e-9");
  EXPECT_EQ(run.exit_code, 0);
  const nlohmann::json j = nlohmann::json::parse(run.out);
  EXPECT_EQ(j.at("status"), "solved");
  EXPECT_TRUE(j.at("y").empty());
  EXPECT_NEAR(j.at("x")[0].get<double>(), 1.0, 1e-12);  // [2 -1; -1 2] x = (1, 1)
}

TEST(QpCliTest, MalformedFilesExitTwoNamingFileAndLine) {
  CliRun run = RunCli("solve " + Dir("malformed") + " --json");
  EXPECT_EQ(run.exit_code, 2);
  const nlohmann::json j = nlohmann::json::parse(run.out);
  EXPECT_EQ(j.at("status"), "invalid_input");
  const std::string error = j.at("error");
  EXPECT_NE(error.find("A.mtx:4: bad value 'x'"), std::string::npos) << error;
  run = RunCli("solve " + Dir("does_not_exist"));
  EXPECT_EQ(run.exit_code, 2);
}

TEST(QpCliTest, CommandLineErrorsExitTwo) {
  EXPECT_EQ(RunCli("solve " + Dir("small") + " --solver no-such-solver").exit_code, 2);
  EXPECT_EQ(RunCli("solve " + Dir("small") + " --eps -1").exit_code, 2);
  EXPECT_EQ(RunCli("solve " + Dir("small") + " --max-iter 0").exit_code, 2);
  EXPECT_EQ(RunCli("solve").exit_code, 2);
  EXPECT_EQ(RunCli("").exit_code, 2);
  EXPECT_EQ(RunCli("frobnicate").exit_code, 2);
}

TEST(QpCliTest, HumanReadableOutput) {
  const CliRun run = RunCli("solve " + Dir("small"));
  EXPECT_EQ(run.exit_code, 0);
  EXPECT_NE(run.out.find("status       solved"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("objective"), std::string::npos);
}

TEST(QpCliTest, ListSolversOneALineNameFirst) {
  const CliRun run = RunCli("list-solvers");
  ASSERT_EQ(run.exit_code, 0);
  std::istringstream lines(run.out);
  std::string line;
  std::size_t count = 0;
  while (std::getline(lines, line)) {
    ASSERT_LT(count, RegisteredSolvers().size());
    const RegisteredSolver& s = RegisteredSolvers()[count];
    EXPECT_EQ(line.rfind(s.name + " ", 0), 0u) << line;
    EXPECT_NE(line.find(s.description), std::string::npos) << line;
    ++count;
  }
  EXPECT_EQ(count, RegisteredSolvers().size());
  // Every registered solver answers the small problem with solved or unsupported.
  for (const RegisteredSolver& s : RegisteredSolvers()) {
    const CliRun r = RunCli("solve " + Dir("small") + " --json --solver " + s.name);
    const nlohmann::json j = nlohmann::json::parse(r.out);
    if (j.at("status") == "unsupported") {
      EXPECT_EQ(r.exit_code, 3) << s.name;
    } else {
      EXPECT_EQ(j.at("status"), "solved") << s.name;
      EXPECT_EQ(r.exit_code, 0) << s.name;
    }
  }
}

}  // namespace
}  // namespace quadmpc::qp
