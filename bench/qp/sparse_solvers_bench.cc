// Benchmarks of the sparse QP solvers on the MPC-shaped A1 trot problem
// (bench/qp/a1_trot_problem.h), N = 10, 20, 40, 80:
//   - RiccatiIpm/cold/<N>: IPM on the trot OcpQp (stance legs only, nu = 6), a new problem
//                           every call (cycled through 16 precomputed ticks: gait phase,
//                           reference and x0 change), cold start;
//   - RiccatiIpm/warm/<N>: the same sequence with warm start on (previous solution);
//   - RiccatiIpm/warm_shift/<N>: warm start shifted by one stage (warm_start_shift), as
//                           the ticks are one stage apart;
//   - AdmmSetupSolve/dense_blocks/<N>:  ADMM at eps 1e-6 on the all-legs SparseQp (nu = 12, swing legs
//                           pinned), Setup() (scaling, AMD, symbolic + numeric LDLᵀ) plus
//                           Solve() on every new problem, cold;
//   - AdmmSetupSolve/drop_zeros/<N>: the same with the exact zeros of the stage blocks left
//                           out of the pattern (OcpToSparseOptions::drop_zeros: a new Setup
//                           per tick may take a new pattern); K has ~5x fewer entries;
//   - AdmmUpdateSolve/<N>: Update() (same pattern) + Solve(), warm-started from the last tick.
// Run with --benchmark_repetitions=5 (or more) for median and spread.
#include <vector>

#include <benchmark/benchmark.h>

#include "bench/qp/a1_trot_problem.h"
#include "service/qp/admm.h"
#include "service/qp/ocp_to_sparse.h"
#include "service/qp/riccati_ipm.h"

namespace quadmpc::qp {
namespace {

constexpr int kTicks = 16;

std::vector<OcpQp> Ticks(int N, bool all_legs) {
  std::vector<OcpQp> ticks;
  for (int t = 0; t < kTicks; ++t) {
    bench::A1TrotOptions o;
    o.horizon = N;
    o.start_time = 0.03 * t;  // one MPC tick apart
    o.seed = static_cast<unsigned>(t);
    o.all_legs = all_legs;
    ticks.push_back(bench::MakeA1TrotOcp(o));
  }
  return ticks;
}

void RiccatiIpm(benchmark::State& state, bool warm, bool shift) {
  const int N = static_cast<int>(state.range(0));
  const std::vector<OcpQp> ticks = Ticks(N, false);
  RiccatiIpmSettings settings;
  settings.common.warm_start = warm;
  settings.warm_start_shift = shift;
  RiccatiIpmSolver solver;
  solver.Setup(ticks[0], settings);
  int t = 0;
  double iterations = 0;
  int64_t failures = 0;
  for (auto _ : state) {
    const SolveStatus s = solver.Solve(ticks[t]);
    failures += IsSolved(s) ? 0 : 1;
    iterations += solver.info().iterations;
    t = (t + 1) % kTicks;
  }
  state.counters["iterations"] = iterations / state.iterations();
  state.counters["failures"] = static_cast<double>(failures);
}

void AdmmSetupSolve(benchmark::State& state, bool drop_zeros) {
  const int N = static_cast<int>(state.range(0));
  std::vector<SparseQp> ticks;
  OcpToSparseOptions options;
  options.drop_zeros = drop_zeros;
  for (const OcpQp& o : Ticks(N, true)) ticks.push_back(OcpToSparse(o, nullptr, options));
  AdmmSettings settings;  // eps_abs = eps_rel = 1e-6
  int t = 0;
  double iterations = 0, refactorisations = 0;
  int64_t failures = 0;
  for (auto _ : state) {
    AdmmSolver solver;
    solver.Setup(ticks[t], settings);
    const SolveStatus s = solver.Solve();
    failures += IsSolved(s) ? 0 : 1;
    iterations += solver.info().iterations;
    refactorisations += solver.num_refactorisations();
    benchmark::DoNotOptimize(solver.x().data());
    t = (t + 1) % kTicks;
  }
  state.counters["iterations"] = iterations / state.iterations();
  state.counters["factorisations"] = refactorisations / state.iterations();
  state.counters["failures"] = static_cast<double>(failures);
}

void AdmmUpdateSolve(benchmark::State& state) {
  const int N = static_cast<int>(state.range(0));
  std::vector<SparseQp> ticks;
  for (const OcpQp& o : Ticks(N, true)) ticks.push_back(OcpToSparse(o));
  AdmmSettings settings;
  AdmmSolver solver;
  solver.Setup(ticks[0], settings);
  (void)solver.Solve();
  int t = 1;
  double iterations = 0;
  int64_t failures = 0;
  for (auto _ : state) {
    const SolveStatus u = solver.Update(ticks[t]);
    const SolveStatus s = solver.Solve();
    failures += (u == SolveStatus::kSolved && IsSolved(s)) ? 0 : 1;
    iterations += solver.info().iterations;
    t = (t + 1) % kTicks;
  }
  state.counters["iterations"] = iterations / state.iterations();
  state.counters["failures"] = static_cast<double>(failures);
}

void Horizons(benchmark::internal::Benchmark* b) {
  for (int N : {10, 20, 40, 80}) b->Arg(N);
  b->Unit(benchmark::kMicrosecond);
}

BENCHMARK_CAPTURE(RiccatiIpm, cold, false, false)->Apply(Horizons);
BENCHMARK_CAPTURE(RiccatiIpm, warm, true, false)->Apply(Horizons);
BENCHMARK_CAPTURE(RiccatiIpm, warm_shift, true, true)->Apply(Horizons);
BENCHMARK_CAPTURE(AdmmSetupSolve, dense_blocks, false)->Apply(Horizons);
BENCHMARK_CAPTURE(AdmmSetupSolve, drop_zeros, true)->Apply(Horizons);
BENCHMARK(AdmmUpdateSolve)->Apply(Horizons);

}  // namespace
}  // namespace quadmpc::qp
