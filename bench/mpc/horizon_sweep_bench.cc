// Horizon sweep (issue 4; the thesis' Figure 4.2): MPC solve time against horizon length.
//
// Horizons T ∈ {0.3, 0.45, 0.6, 0.9, 1.0, 1.2, 1.5} s at dt = 0.03 s (N = round(T/dt) =
// 10, 15, 20, 30, 33, 40, 50), gaits trot and stand (all legs in stance), and every
// formulation × solver pair that makes sense:
//   condensed        + dual_active_set   (ConvexMpc, the controller's default)
//   condensed        + admm              (the condensed dense QP in OSQP form; see below)
//   sparse_all_legs  + admm              (ConvexMpc)
//   sparse_stance    + admm              (ConvexMpc)
//   sparse_stance    + riccati_ipm       (ConvexMpc, OCP form)
// Each benchmark iteration is one MPC tick on the next of ten consecutive problems of
// bench/mpc/trot_problems.h (gait phase +1 step, new perturbed non-zero state), so every
// solve gets a fresh QP, warm-started from the previous tick as the controller does. The
// ten problems are solved once before the point's first timed run (first use of every
// size and pattern); its repetitions then continue the same tick sequence.
//
// Timing: build = formulation → QP in the solver's form; solve = the solver on that QP
// (data update, refactorisation, iterations, solution extraction) — the split ConvexMpc
// reports in MpcInfo. Iteration time is the solve time (UseManualTime); per run the
// counters hold median build time, median and 90th-percentile solve time (µs) over that
// run's ticks, mean solver iterations, QP size, N, T (ms), the number of ticks and the
// failed ticks, and the median wall and thread-CPU time of a whole tick (their ratio
// shows how much the machine's load stretched the wall-clock figures). 5 repetitions, aggregates only: bench/mpc/plot_horizon.py takes the
// median over them. Run time is capped by MinTime: 0.3 s of solve time per repetition,
// so a slow point (ADMM on sparse_all_legs at N = 50, ~50 ms a solve) gets only ~6 ticks
// per repetition (~30 in all) while a fast one gets thousands; the solver settings
// themselves are the controller's (ADMM keeps its 4000-iteration cap and eps 1e-6). The
// whole sweep takes a few minutes. `./quadmpc bench mpc` runs it and the script.
//
// condensed + admm: ConvexMpc does not offer it, so it is assembled here from the same
// parts — CondensedFormulation::Build, then the dense QP copied into a fixed-pattern
// OSQP form (P = the full upper triangle of H; A = the friction rows' non-zeros, then one
// identity row per bounded variable) with no allocation, counted in the build time; then
// AdmmSolver::Update + Solve with ConvexMpc's ADMM settings (eps 1e-6, polish off, warm
// start) and CondensedFormulation::ExtractSolution, counted in the solve time. In the
// warm-up every one of the ten QPs is checked to fit the pattern, and ADMM's forces are
// compared with the dual active set's on the same QP: counter force_diff_N, the largest
// difference (ADMM's eps 1e-6 is on its scaled problem, so on the long, badly
// conditioned stand QPs it can be off by newtons; the report flags that).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <ctime>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/SparseCore>
#include <benchmark/benchmark.h>

#include "bench/mpc/trot_problems.h"
#include "service/mpc/condensed_formulation.h"
#include "service/mpc/convex_mpc.h"
#include "service/qp/admm.h"
#include "service/qp/dense_qp.h"
#include "service/qp/dual_active_set.h"
#include "service/qp/sparse_qp.h"

namespace quadmpc::mpc {
namespace {

using Clock = std::chrono::steady_clock;

constexpr double kDt = 0.03;
constexpr double kHorizons[] = {0.3, 0.45, 0.6, 0.9, 1.0, 1.2, 1.5};
constexpr double kMinSolveTime = 0.3;  // s of (manual) solve time per repetition
constexpr int kRepetitions = 5;

struct Pair {
  Formulation formulation;
  const char* solver;
};
constexpr Pair kPairs[] = {
    {Formulation::kCondensed, "dual_active_set"}, {Formulation::kCondensed, "admm"},
    {Formulation::kSparseAllLegs, "admm"},        {Formulation::kSparseStance, "admm"},
    {Formulation::kSparseStance, "riccati_ipm"},
};

double Seconds(Clock::time_point a, Clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

/// CPU time of this thread (s): with the wall times it shows how much the machine's load
/// stretched a tick.
double ThreadCpuSeconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

/// Quantile q ∈ [0, 1] with linear interpolation between order statistics (sorts v).
double Quantile(std::vector<double>* v, double q) {
  if (v->empty()) return 0.0;
  std::sort(v->begin(), v->end());
  const double pos = q * static_cast<double>(v->size() - 1);
  const size_t lo = static_cast<size_t>(std::floor(pos));
  const size_t hi = std::min(lo + 1, v->size() - 1);
  return (*v)[lo] + (pos - static_cast<double>(lo)) * ((*v)[hi] - (*v)[lo]);
}

/// What one tick reports.
struct Tick {
  bool solved = false;
  double build_s = 0.0;
  double solve_s = 0.0;
  int iterations = 0;
};

/// One formulation × solver pair as the controller runs it each tick.
class Runner {
 public:
  virtual ~Runner() = default;
  virtual Tick Step(const MpcProblem& problem) = 0;
  virtual int num_variables() const = 0;
  virtual int num_constraints() const = 0;
  /// After each warm-up tick: empty, or why the pair cannot be timed.
  virtual std::string CheckWarmupTick(const MpcProblem&) { return ""; }
  /// Largest |force difference| (N) from a reference solver seen in the warm-up; < 0: none.
  virtual double force_diff() const { return -1.0; }
};

class ConvexMpcRunner final : public Runner {
 public:
  ConvexMpcRunner(Formulation formulation, const char* solver, int N) {
    MpcSettings s;
    s.horizon_steps = N;
    s.dt = kDt;
    s.formulation = formulation;
    s.solver = solver;
    mpc_.Setup(s);  // throws on unsuitable or missing solver
  }
  Tick Step(const MpcProblem& problem) override {
    Tick t;
    t.solved = IsSolved(mpc_.Solve(problem));
    const MpcInfo& info = mpc_.solution().info;
    t.build_s = info.build_time_s;
    t.solve_s = info.solve_time_s;
    t.iterations = info.iterations;
    return t;
  }
  int num_variables() const override { return mpc_.solution().info.num_variables; }
  int num_constraints() const override { return mpc_.solution().info.num_constraints; }

 private:
  ConvexMpc mpc_;
};

/// The condensed QP solved by ADMM (see the header comment).
class CondensedAdmmRunner final : public Runner {
 public:
  explicit CondensedAdmmRunner(int N) {
    formulation_.Setup(N);
    u_.setZero(N, kNumInputs);
    x_.setZero(N, kNumStates);
    settings_.common = qp::CommonSettings{1e-6, 1e-6, settings_.common.max_iterations, true};
    settings_.polish = false;  // as ConvexMpc
    reference_.Setup(kNumInputs * N, 4 * kNumLegs * N);
  }

  Tick Step(const MpcProblem& problem) override {
    Tick t;
    const auto t0 = Clock::now();
    formulation_.Build(problem);
    const qp::DenseQp& d = formulation_.qp();
    const bool same_shape = set_up_ && d.num_variables() == n_ && d.num_constraints() == m_;
    if (same_shape) Fill(d);
    const auto t1 = Clock::now();
    if (!same_shape) {  // first tick at this size: pattern and solver set-up (allocates)
      MakePattern(d);
      Fill(d);
      admm_.Setup(osqp_, settings_);
      set_up_ = true;
    } else if (admm_.Update(osqp_) != qp::SolveStatus::kSolved) {
      return t;
    }
    const qp::SolveStatus status = admm_.Solve();
    t.solved = qp::IsSolved(status);
    if (t.solved) formulation_.ExtractSolution(problem, admm_.x(), &u_, &x_);
    const auto t2 = Clock::now();
    t.build_s = Seconds(t0, t1);
    t.solve_s = Seconds(t1, t2);
    t.iterations = admm_.info().iterations;
    return t;
  }
  int num_variables() const override { return n_; }
  int num_constraints() const override { return static_cast<int>(osqp_.l.size()); }

  // After each warm-up tick: the QP fits the pattern (else ADMM solved a wrong copy),
  // and the distance of ADMM's forces from the dual active set's on the same QP.
  std::string CheckWarmupTick(const MpcProblem&) override {
    const qp::DenseQp& d = formulation_.qp();
    if (!FitsPattern(d)) return "a condensed QP does not fit the OSQP pattern of the first";
    reference_.ClearWorkingSet();
    if (!qp::IsSolved(reference_.Solve(d))) return "dual active set failed on a condensed QP";
    for (int j = 0; j < n_; ++j)  // a plain loop: GCC 12 warns on the AVX-512 Eigen expression
      force_diff_ = std::max(force_diff_, std::abs(admm_.x()[j] - reference_.x()[j]));
    return "";
  }
  double force_diff() const override { return force_diff_; }

 private:
  // Pattern from `d`: P the full upper triangle; A the non-zeros of d.A, then identity
  // rows for the variables with a finite bound.
  void MakePattern(const qp::DenseQp& d) {
    n_ = d.num_variables();
    m_ = d.num_constraints();
    std::vector<Eigen::Triplet<double>> p, a;
    for (int j = 0; j < n_; ++j)
      for (int i = 0; i <= j; ++i) p.emplace_back(i, j, 1.0);
    for (int j = 0; j < n_; ++j)
      for (int i = 0; i < m_; ++i)
        if (d.A(i, j) != 0.0) a.emplace_back(i, j, 1.0);
    bounded_.clear();
    for (int j = 0; j < n_; ++j)
      if (d.lb[j] > -qp::kInfinity || d.ub[j] < qp::kInfinity) bounded_.push_back(j);
    const int rows = m_ + static_cast<int>(bounded_.size());
    for (size_t k = 0; k < bounded_.size(); ++k)
      a.emplace_back(m_ + static_cast<int>(k), bounded_[k], 1.0);
    osqp_.P.resize(n_, n_);
    osqp_.P.setFromTriplets(p.begin(), p.end());
    osqp_.P.makeCompressed();
    osqp_.A.resize(rows, n_);
    osqp_.A.setFromTriplets(a.begin(), a.end());
    osqp_.A.makeCompressed();
    osqp_.q.setZero(n_);
    osqp_.l.setZero(rows);
    osqp_.u.setZero(rows);
  }

  // Copies the values of `d` into the pattern. Allocation-free.
  void Fill(const qp::DenseQp& d) {
    for (int j = 0; j < n_; ++j)
      for (Eigen::SparseMatrix<double>::InnerIterator it(osqp_.P, j); it; ++it)
        it.valueRef() = d.H(it.row(), j);
    for (int j = 0; j < n_; ++j)
      for (Eigen::SparseMatrix<double>::InnerIterator it(osqp_.A, j); it; ++it)
        it.valueRef() = it.row() < m_ ? d.A(it.row(), j) : 1.0;
    osqp_.q = d.g;
    osqp_.l.head(m_) = d.lbA;
    osqp_.u.head(m_) = d.ubA;
    for (size_t k = 0; k < bounded_.size(); ++k) {
      osqp_.l[m_ + static_cast<int>(k)] = d.lb[bounded_[k]];
      osqp_.u[m_ + static_cast<int>(k)] = d.ub[bounded_[k]];
    }
  }

  // True if every non-zero of d.A lies in the pattern and the bounded variables match.
  bool FitsPattern(const qp::DenseQp& d) const {
    for (int j = 0; j < n_; ++j) {
      int in_pattern = 0;
      for (Eigen::SparseMatrix<double>::InnerIterator it(osqp_.A, j); it; ++it)
        in_pattern += it.row() < m_ && d.A(it.row(), j) != 0.0 ? 1 : 0;
      if (in_pattern != (d.A.col(j).array() != 0.0).count()) return false;
    }
    size_t k = 0;
    for (int j = 0; j < n_; ++j) {
      const bool bounded = d.lb[j] > -qp::kInfinity || d.ub[j] < qp::kInfinity;
      if (bounded != (k < bounded_.size() && bounded_[k] == j)) return false;
      if (bounded) ++k;
    }
    return true;
  }

  CondensedFormulation formulation_;
  qp::AdmmSolver admm_;
  qp::AdmmSettings settings_;
  qp::DualActiveSetSolver reference_;
  double force_diff_ = 0.0;
  qp::SparseQp osqp_;
  std::vector<int> bounded_;
  TrajectoryMatrix u_, x_;
  int n_ = 0, m_ = 0;
  bool set_up_ = false;
};

// One sweep point: its problems and its runner, warmed up. Google Benchmark calls the
// benchmark function several times per point (iteration-count trials, repetitions, all
// consecutive), so the last point is kept and its tick sequence continues across calls.
struct SweepPoint {
  std::string name;
  std::vector<MpcProblem> problems;
  std::unique_ptr<Runner> runner;
  size_t next = 0;    // index of the next problem
  std::string error;  // set up / warm-up failure, reported by every call
};

SweepPoint& Prepare(const std::string& name, bench::Schedule schedule, Pair pair, int N) {
  static SweepPoint point;
  if (point.name == name) return point;
  point = SweepPoint{};
  point.name = name;
  point.problems = bench::MakeBenchProblems(schedule, N);
  try {
    if (pair.formulation == Formulation::kCondensed && std::string(pair.solver) == "admm") {
      point.runner = std::make_unique<CondensedAdmmRunner>(N);
    } else {
      point.runner = std::make_unique<ConvexMpcRunner>(pair.formulation, pair.solver, N);
    }
  } catch (const std::exception& e) {
    point.error = e.what();
    return point;
  }
  for (const auto& p : point.problems) {  // warm-up: first use of every size and pattern
    if (!point.runner->Step(p).solved) {
      point.error = "warm-up solve failed";
      return point;
    }
    point.error = point.runner->CheckWarmupTick(p);
    if (!point.error.empty()) return point;
  }
  return point;
}

void RunSweepPoint(benchmark::State& state, const std::string& name, bench::Schedule schedule,
                   Pair pair, double T) {
  const int N = static_cast<int>(std::lround(T / kDt));
  SweepPoint& point = Prepare(name, schedule, pair, N);
  if (!point.error.empty()) {
    state.SkipWithError(point.error.c_str());
    return;
  }
  Runner* runner = point.runner.get();
  const auto& problems = point.problems;
  std::vector<double> build, solve, wall, cpu;
  for (auto* v : {&build, &solve, &wall, &cpu})
    v->reserve(static_cast<size_t>(state.max_iterations));
  double iterations = 0.0;
  int64_t failures = 0;
  size_t k = point.next;
  for (auto _ : state) {
    const double c0 = ThreadCpuSeconds();
    const auto w0 = Clock::now();
    const Tick t = runner->Step(problems[k]);
    wall.push_back(Seconds(w0, Clock::now()));
    cpu.push_back(ThreadCpuSeconds() - c0);
    state.SetIterationTime(t.solve_s);
    build.push_back(t.build_s);
    solve.push_back(t.solve_s);
    iterations += t.iterations;
    failures += t.solved ? 0 : 1;
    k = (k + 1) % problems.size();
  }
  point.next = k;
  const double count = static_cast<double>(state.iterations());
  state.counters["build_us_p50"] = 1e6 * Quantile(&build, 0.5);
  state.counters["solve_us_p50"] = 1e6 * Quantile(&solve, 0.5);
  state.counters["solve_us_p90"] = 1e6 * Quantile(&solve, 0.9);
  state.counters["tick_wall_us_p50"] = 1e6 * Quantile(&wall, 0.5);  // whole Step()
  state.counters["tick_cpu_us_p50"] = 1e6 * Quantile(&cpu, 0.5);    // its thread CPU time
  // Not "iterations": Google Benchmark writes its own iteration count under that JSON key.
  state.counters["solver_iterations"] = iterations / count;
  state.counters["failures"] = static_cast<double>(failures);
  state.counters["ticks"] = count;
  state.counters["n_vars"] = runner->num_variables();
  state.counters["n_constraints"] = runner->num_constraints();
  state.counters["N"] = N;
  state.counters["T_ms"] = std::lround(1000.0 * T);
  if (runner->force_diff() >= 0.0) state.counters["force_diff_N"] = runner->force_diff();
}

// Names: HorizonSweep/gait:trot/formulation:condensed/solver:admm/T:1.2 (plot_horizon.py
// parses the key:value parts).
const bool kRegistered = [] {
  for (const auto schedule : {bench::Schedule::kTrot, bench::Schedule::kStand}) {
    for (const Pair& pair : kPairs) {
      for (const double T : kHorizons) {
        std::ostringstream name;
        name << "HorizonSweep/gait:" << (schedule == bench::Schedule::kTrot ? "trot" : "stand")
             << "/formulation:" << ToString(pair.formulation) << "/solver:" << pair.solver
             << "/T:" << T;
        const std::string point = name.str();
        benchmark::RegisterBenchmark(point.c_str(),
                                     [point, schedule, pair, T](benchmark::State& s) {
                                       RunSweepPoint(s, point, schedule, pair, T);
                                     })
            ->UseManualTime()
            ->MinTime(kMinSolveTime)
            ->Repetitions(kRepetitions)
            ->ReportAggregatesOnly(true)
            ->Unit(benchmark::kMillisecond);
      }
    }
  }
  return true;
}();

}  // namespace
}  // namespace quadmpc::mpc
