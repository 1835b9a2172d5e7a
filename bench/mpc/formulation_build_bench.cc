// QP build time per formulation (no solve), trot schedule, N = 10, 20, 33 (T = 1 s at
// dt = 0.03), 40. Each iteration builds the next of ten consecutive problems.
// Run with --benchmark_repetitions=5 (set below) for median and spread.
#include <benchmark/benchmark.h>

#include "bench/mpc/trot_problems.h"
#include "service/mpc/condensed_formulation.h"
#include "service/mpc/ocp_formulation.h"
#include "service/mpc/sparse_formulation.h"

namespace quadmpc::mpc {
namespace {

template <class Formulation, class SetupFn>
void RunBuild(benchmark::State& state, SetupFn&& setup) {
  const int N = static_cast<int>(state.range(0));
  const auto problems = bench::MakeBenchProblems(bench::Schedule::kTrot, N);
  Formulation f;
  setup(f, N);
  f.Build(problems[0]);
  size_t k = 0;
  for (auto _ : state) {
    f.Build(problems[k]);
    k = (k + 1) % problems.size();
    benchmark::ClobberMemory();
  }
  state.counters["n_vars"] = f.num_variables();
  state.counters["n_constraints"] = f.num_constraints();
}

void BM_BuildCondensed(benchmark::State& state) {
  RunBuild<CondensedFormulation>(state, [](CondensedFormulation& f, int N) { f.Setup(N); });
}
void BM_BuildSparseAllLegs(benchmark::State& state) {
  RunBuild<SparseFormulation>(state, [](SparseFormulation& f, int N) { f.Setup(N, true); });
}
void BM_BuildSparseStance(benchmark::State& state) {
  RunBuild<SparseFormulation>(state, [](SparseFormulation& f, int N) { f.Setup(N, false); });
}
void BM_BuildSparseStanceOcp(benchmark::State& state) {
  RunBuild<OcpFormulation>(state, [](OcpFormulation& f, int N) { f.Setup(N); });
}

#define QUADMPC_HORIZONS                                                                  \
  ->Arg(10)->Arg(20)->Arg(33)->Arg(40)->Repetitions(5)->ReportAggregatesOnly(true)->Unit( \
      benchmark::kMicrosecond)
BENCHMARK(BM_BuildCondensed) QUADMPC_HORIZONS;
BENCHMARK(BM_BuildSparseAllLegs) QUADMPC_HORIZONS;
BENCHMARK(BM_BuildSparseStance) QUADMPC_HORIZONS;
BENCHMARK(BM_BuildSparseStanceOcp) QUADMPC_HORIZONS;

}  // namespace
}  // namespace quadmpc::mpc
