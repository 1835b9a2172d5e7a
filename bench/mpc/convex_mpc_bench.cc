// Full MPC step (build + solve) per formulation × solver, trot and stand schedules,
// N = 10, 20, 33 (T = 1 s at dt = 0.03), 40. Each iteration solves the next of ten
// consecutive problems (gait phase +1 step, new perturbed state), warm-started as in the
// control loop. 5 repetitions: median and spread. Counters: average build and QP-solve
// time (µs, from MpcInfo) and iterations per solve, QP size.
#include <string>

#include <benchmark/benchmark.h>

#include "bench/mpc/trot_problems.h"
#include "service/mpc/convex_mpc.h"

namespace quadmpc::mpc {
namespace {

void RunMpc(benchmark::State& state, Formulation formulation, const char* solver,
            bench::Schedule schedule) {
  const int N = static_cast<int>(state.range(0));
  MpcSettings settings;
  settings.horizon_steps = N;
  settings.formulation = formulation;
  settings.solver = solver;
  if (!settings.Validate().empty()) {
    state.SkipWithError((std::string(solver) + " not built in").c_str());
    return;
  }
  ConvexMpc mpc;
  mpc.Setup(settings);
  const auto problems = bench::MakeBenchProblems(schedule, N);
  for (const auto& p : problems) {  // warm-up: first use of every size and pattern
    if (!IsSolved(mpc.Solve(p))) {
      state.SkipWithError("warm-up solve failed");
      return;
    }
  }
  size_t k = 0;
  double build = 0.0, solve = 0.0, iterations = 0.0;
  int64_t failures = 0;
  for (auto _ : state) {
    const MpcStatus status = mpc.Solve(problems[k]);
    failures += IsSolved(status) ? 0 : 1;
    build += mpc.solution().info.build_time_s;
    solve += mpc.solution().info.solve_time_s;
    iterations += mpc.solution().info.iterations;
    k = (k + 1) % problems.size();
  }
  const double count = static_cast<double>(state.iterations());
  state.counters["build_us"] = 1e6 * build / count;
  state.counters["solve_us"] = 1e6 * solve / count;
  state.counters["iterations"] = iterations / count;
  state.counters["failures"] = static_cast<double>(failures);
  state.counters["n_vars"] = mpc.solution().info.num_variables;
  state.counters["n_constraints"] = mpc.solution().info.num_constraints;
}

#define QUADMPC_MPC_BENCH(name, formulation, solver)         \
  void BM_Trot_##name(benchmark::State& s) {                 \
    RunMpc(s, formulation, solver, bench::Schedule::kTrot);  \
  }                                                          \
  void BM_Stand_##name(benchmark::State& s) {                \
    RunMpc(s, formulation, solver, bench::Schedule::kStand); \
  }                                                          \
  BENCHMARK(BM_Trot_##name)                                  \
      ->Arg(10)                                              \
      ->Arg(20)                                              \
      ->Arg(33)                                              \
      ->Arg(40)                                              \
      ->Repetitions(5)                                       \
      ->ReportAggregatesOnly(true)                           \
      ->Unit(benchmark::kMicrosecond);                       \
  BENCHMARK(BM_Stand_##name)                                 \
      ->Arg(10)                                              \
      ->Arg(20)                                              \
      ->Arg(40)                                              \
      ->Repetitions(5)                                       \
      ->ReportAggregatesOnly(true)                           \
      ->Unit(benchmark::kMicrosecond)

QUADMPC_MPC_BENCH(Condensed_DualActiveSet, Formulation::kCondensed, "dual_active_set");
QUADMPC_MPC_BENCH(SparseAllLegs_Admm, Formulation::kSparseAllLegs, "admm");
QUADMPC_MPC_BENCH(SparseStance_Admm, Formulation::kSparseStance, "admm");
QUADMPC_MPC_BENCH(SparseStance_RiccatiIpm, Formulation::kSparseStance, "riccati_ipm");

}  // namespace
}  // namespace quadmpc::mpc
