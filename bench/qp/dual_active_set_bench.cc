// Dense dual active-set solver on condensed trot QPs (MPC-shaped, see condensed_trot_qp.h)
// and on random dense QPs. Run with --benchmark_repetitions=10 for median and spread.
//
//  *NewQp:        a different QP each call (gait phase, yaw, initial error change), cold
//                 start: what the MPC pays every tick without warm start (Solve() factors H).
//  *SetupAndSolve: Setup() (allocation) + cold Solve() each call, as a solver built anew.
//  *WarmStart:    a slowly changing sequence (initial error drifts), warm-started from the
//                 previous working set.
#include <benchmark/benchmark.h>

#include <vector>

#include "bench/qp/condensed_trot_qp.h"
#include "service/qp/dual_active_set.h"
#include "tests/service/qp/random_qp.h"

namespace quadmpc::qp {
namespace {

constexpr int kPoolSize = 16;

// level 0: nominal trotting (2-4 active constraints); level 1: hard manoeuvres (large
// initial error and turn rate: f_z limits bind over much of the horizon, 8-25 active).
std::vector<DenseQp> TrotPool(int horizon, int level, bool sequence) {
  std::vector<DenseQp> pool;
  const double base = level == 0 ? 1.0 : 6.0;
  for (int i = 0; i < kPoolSize; ++i) {
    bench::TrotQpOptions o;
    o.horizon = horizon;
    if (sequence) {  // consecutive ticks: same schedule, drifting state error
      o.disturbance = base + 0.02 * i;
      o.yaw0 = 0.2 + 0.005 * i;
    } else {  // unrelated problems
      o.phase = i % 10;
      o.disturbance = base * (0.5 + 0.1 * i);
      o.yaw0 = 0.3 * i;
      o.forward_speed = 0.2 + 0.05 * i;
    }
    o.yaw_rate = 0.3 * o.disturbance;
    pool.push_back(bench::CondensedTrotQp(o));
  }
  return pool;
}

class DenseFixture : public benchmark::Fixture {
 public:
  void Build(const benchmark::State& state, bool sequence) {
    pool_.clear();
    const int horizon = static_cast<int>(state.range(0));
    pool_ = TrotPool(horizon, static_cast<int>(state.range(1)), sequence);
    max_n_ = max_m_ = 0;
    for (const auto& qp : pool_) {
      max_n_ = std::max(max_n_, qp.num_variables());
      max_m_ = std::max(max_m_, qp.num_constraints());
    }
  }
  void Report(benchmark::State& state, long iterations, long active, long solves) {
    state.counters["n"] = pool_[0].num_variables();
    state.counters["m"] = pool_[0].num_constraints();
    state.counters["qp_iterations"] = static_cast<double>(iterations) / solves;
    state.counters["active"] = static_cast<double>(active) / solves;
  }
  std::vector<DenseQp> pool_;
  int max_n_ = 0, max_m_ = 0;
};

BENCHMARK_DEFINE_F(DenseFixture, TrotNewQp)(benchmark::State& state) {
  Build(state, false);
  DualActiveSetSettings settings;
  settings.common.warm_start = false;
  DualActiveSetSolver solver(settings);
  solver.Setup(max_n_, max_m_);
  long it = 0, active = 0, solves = 0;
  int i = 0;
  for (auto _ : state) {
    const SolveStatus s = solver.Solve(pool_[i]);
    benchmark::DoNotOptimize(s);
    if (s != SolveStatus::kSolved) state.SkipWithError("not solved");
    it += solver.info().iterations;
    active += solver.num_active();
    ++solves;
    i = (i + 1) % kPoolSize;
  }
  Report(state, it, active, solves);
}

BENCHMARK_DEFINE_F(DenseFixture, TrotSetupAndSolve)(benchmark::State& state) {
  Build(state, false);
  DualActiveSetSettings settings;
  settings.common.warm_start = false;
  long it = 0, active = 0, solves = 0;
  int i = 0;
  for (auto _ : state) {
    DualActiveSetSolver solver(settings);
    solver.Setup(pool_[i].num_variables(), pool_[i].num_constraints());
    const SolveStatus s = solver.Solve(pool_[i]);
    benchmark::DoNotOptimize(s);
    if (s != SolveStatus::kSolved) state.SkipWithError("not solved");
    it += solver.info().iterations;
    active += solver.num_active();
    ++solves;
    i = (i + 1) % kPoolSize;
  }
  Report(state, it, active, solves);
}

BENCHMARK_DEFINE_F(DenseFixture, TrotWarmStart)(benchmark::State& state) {
  Build(state, true);
  DualActiveSetSolver solver;
  solver.Setup(max_n_, max_m_);
  if (solver.Solve(pool_[0]) != SolveStatus::kSolved) state.SkipWithError("not solved");
  long it = 0, active = 0, solves = 0;
  int i = 1;
  for (auto _ : state) {
    const SolveStatus s = solver.Solve(pool_[i]);
    benchmark::DoNotOptimize(s);
    if (s != SolveStatus::kSolved) state.SkipWithError("not solved");
    it += solver.info().iterations;
    active += solver.num_active();
    ++solves;
    i = (i + 1) % kPoolSize;
  }
  Report(state, it, active, solves);
}

// Arguments: horizon N, difficulty level (0 nominal, 1 hard).
BENCHMARK_REGISTER_F(DenseFixture, TrotNewQp)
    ->ArgsProduct({{10, 20, 40}, {0, 1}})
    ->ArgNames({"N", "hard"})
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_REGISTER_F(DenseFixture, TrotSetupAndSolve)
    ->ArgsProduct({{10, 40}, {0, 1}})
    ->ArgNames({"N", "hard"})
    ->Unit(benchmark::kMicrosecond);
BENCHMARK_REGISTER_F(DenseFixture, TrotWarmStart)
    ->ArgsProduct({{10, 20, 40}, {0, 1}})
    ->ArgNames({"N", "hard"})
    ->Unit(benchmark::kMicrosecond);

class RandomFixture : public benchmark::Fixture {
 public:
  void SetUp(const benchmark::State& state) override {
    pool_.clear();
    const int n = static_cast<int>(state.range(0));
    for (int i = 0; i < 8; ++i) {
      testing::RandomQpOptions o;
      o.n = n;
      o.m = 3 * n / 2;
      o.density = std::min(1.0, 6.0 / n);
      o.condition = 1e4;
      o.equality_fraction = 0.05;
      o.seed = static_cast<unsigned>(100 + i);
      pool_.push_back(testing::RandomFeasibleQp(o));
    }
  }
  void TearDown(const benchmark::State&) override { pool_.clear(); }
  std::vector<DenseQp> pool_;
};

BENCHMARK_DEFINE_F(RandomFixture, RandomNewQp)(benchmark::State& state) {
  DualActiveSetSettings settings;
  settings.common.warm_start = false;
  DualActiveSetSolver solver(settings);
  solver.Setup(pool_[0].num_variables(), pool_[0].num_constraints());
  long it = 0, solves = 0;
  int i = 0;
  for (auto _ : state) {
    const SolveStatus s = solver.Solve(pool_[i]);
    benchmark::DoNotOptimize(s);
    if (s != SolveStatus::kSolved) state.SkipWithError("not solved");
    it += solver.info().iterations;
    ++solves;
    i = (i + 1) % static_cast<int>(pool_.size());
  }
  state.counters["qp_iterations"] = static_cast<double>(it) / solves;
}

BENCHMARK_REGISTER_F(RandomFixture, RandomNewQp)
    ->Arg(20)
    ->Arg(60)
    ->Arg(120)
    ->Arg(240)
    ->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace quadmpc::qp
