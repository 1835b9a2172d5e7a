#include "service/mpc/convex_mpc.h"

#include <chrono>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "service/mpc/condensed_formulation.h"
#include "service/mpc/ocp_formulation.h"
#include "service/mpc/sparse_formulation.h"
#include "service/mpc/srb_dynamics.h"
#include "service/qp/dense_qp.h"
#include "service/qp/dual_active_set.h"
#include "service/qp/ocp_qp.h"
#include "service/qp/sparse_qp.h"
// The sparse solvers land separately; ConvexMpc offers them once they are in the tree
// (QUADMPC_QP_HAS_* come from service/mpc/CMakeLists.txt).
#if defined(QUADMPC_QP_HAS_PROBLEM_IO)
#include <fstream>

#include "service/qp/problem_io.h"
#define QUADMPC_MPC_HAVE_PROBLEM_IO 1
#endif
#if defined(QUADMPC_QP_HAS_ADMM)
#include "service/qp/admm.h"
#define QUADMPC_MPC_HAVE_ADMM 1
#endif
#if defined(QUADMPC_QP_HAS_RICCATI_IPM) && defined(QUADMPC_QP_HAS_OCP_TO_SPARSE)
#include "service/qp/ocp_to_sparse.h"
#include "service/qp/riccati_ipm.h"
#define QUADMPC_MPC_HAVE_RICCATI_IPM 1
#endif

namespace quadmpc::mpc {
namespace {

constexpr int kMaxHorizon = 200;
constexpr std::string_view kDualActiveSet = "dual_active_set";
constexpr std::string_view kAdmm = "admm";
constexpr std::string_view kRiccatiIpm = "riccati_ipm";

bool SolverBuiltIn(std::string_view solver) {
#ifndef QUADMPC_MPC_HAVE_ADMM
  if (solver == kAdmm) return false;
#endif
#ifndef QUADMPC_MPC_HAVE_RICCATI_IPM
  if (solver == kRiccatiIpm) return false;
#endif
  return solver == kDualActiveSet || solver == kAdmm || solver == kRiccatiIpm;
}

bool SolverSuits(std::string_view solver, Formulation f) {
  switch (f) {
    case Formulation::kCondensed: return solver == kDualActiveSet;
    case Formulation::kSparseAllLegs: return solver == kAdmm;
    case Formulation::kSparseStance: return solver == kAdmm || solver == kRiccatiIpm;
  }
  return false;
}

double Seconds(std::chrono::steady_clock::time_point a, std::chrono::steady_clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

qp::CommonSettings Common(const MpcSettings& s, int default_iterations) {
  qp::CommonSettings c;
  c.eps_abs = s.eps_abs;
  c.eps_rel = s.eps_rel;
  c.max_iterations = s.max_iterations > 0 ? s.max_iterations : default_iterations;
  c.warm_start = s.warm_start;
  return c;
}

// OSQP form of a dense QP: P = upper triangle of H, rows = A's rows then one identity row
// per variable with a finite bound.
qp::SparseQp DenseToSparse(const qp::DenseQp& d) {
  const int n = d.num_variables(), m = d.num_constraints();
  std::vector<Eigen::Triplet<double>> p, a;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i <= j; ++i)
      if (d.H(i, j) != 0.0) p.emplace_back(i, j, d.H(i, j));
  std::vector<double> lo, hi;
  for (int i = 0; i < m; ++i) {
    for (int j = 0; j < n; ++j)
      if (d.A(i, j) != 0.0) a.emplace_back(i, j, d.A(i, j));
    lo.push_back(d.lbA[i]);
    hi.push_back(d.ubA[i]);
  }
  int row = m;
  for (int j = 0; j < n; ++j) {
    if (d.lb[j] <= -qp::kInfinity && d.ub[j] >= qp::kInfinity) continue;
    a.emplace_back(row++, j, 1.0);
    lo.push_back(d.lb[j]);
    hi.push_back(d.ub[j]);
  }
  qp::SparseQp s;
  s.P.resize(n, n);
  s.P.setFromTriplets(p.begin(), p.end());
  s.A.resize(row, n);
  s.A.setFromTriplets(a.begin(), a.end());
  s.P.makeCompressed();
  s.A.makeCompressed();
  s.q = d.g;
  s.l = Eigen::Map<Eigen::VectorXd>(lo.data(), row);
  s.u = Eigen::Map<Eigen::VectorXd>(hi.data(), row);
  return s;
}

}  // namespace

std::string_view ToString(Formulation f) {
  switch (f) {
    case Formulation::kSparseAllLegs: return "sparse_all_legs";
    case Formulation::kSparseStance: return "sparse_stance";
    case Formulation::kCondensed: return "condensed";
  }
  return "unknown";
}

bool ParseFormulation(std::string_view name, Formulation* f) {
  for (Formulation c :
       {Formulation::kSparseAllLegs, Formulation::kSparseStance, Formulation::kCondensed}) {
    if (name == ToString(c)) {
      *f = c;
      return true;
    }
  }
  return false;
}

std::string_view ToString(MpcStatus s) {
  switch (s) {
    case MpcStatus::kSolved: return "solved";
    case MpcStatus::kSolvedInaccurate: return "solved_inaccurate";
    case MpcStatus::kInvalidProblem: return "invalid_problem";
    case MpcStatus::kNonFiniteInput: return "non_finite_input";
    case MpcStatus::kSolverFailed: return "solver_failed";
    case MpcStatus::kNotSetUp: return "not_set_up";
  }
  return "unknown";
}

std::vector<std::string> MpcSettings::Validate() const {
  std::vector<std::string> m;
  auto num = [](double v) {
    std::ostringstream s;
    s << v;
    return s.str();
  };
  if (horizon_steps < 1 || horizon_steps > kMaxHorizon) {
    m.push_back("horizon_steps must be in [1, " + std::to_string(kMaxHorizon) + "], got " +
                std::to_string(horizon_steps));
  }
  if (!(dt > 0.0 && dt <= 1.0)) m.push_back("dt must be in (0, 1], got " + num(dt));
  if (solver != kDualActiveSet && solver != kAdmm && solver != kRiccatiIpm) {
    m.push_back("solver must be one of dual_active_set, admm, riccati_ipm, got '" + solver + "'");
  } else if (!SolverSuits(solver, formulation)) {
    m.push_back("solver '" + solver + "' cannot solve formulation '" +
                std::string(ToString(formulation)) + "'");
  } else if (!SolverBuiltIn(solver)) {
    m.push_back("solver '" + solver + "' is not built into this quadmpc");
  }
  if (!(eps_abs > 0.0) || !std::isfinite(eps_abs)) m.push_back("eps_abs must be > 0, got " + num(eps_abs));
  if (!(eps_rel >= 0.0) || !std::isfinite(eps_rel)) m.push_back("eps_rel must be >= 0, got " + num(eps_rel));
  if (max_iterations < 0) {
    m.push_back("max_iterations must be >= 0, got " + std::to_string(max_iterations));
  }
  return m;
}

struct ConvexMpc::Impl {
  CondensedFormulation condensed;
  SparseFormulation sparse;
  OcpFormulation ocp;
  qp::DualActiveSetSolver dual_active_set;
#ifdef QUADMPC_MPC_HAVE_ADMM
  qp::AdmmSolver admm;
#endif
  bool admm_set_up = false;
#ifdef QUADMPC_MPC_HAVE_RICCATI_IPM
  qp::RiccatiIpmSolver ipm;
#endif
  bool ipm_set_up = false;
  std::vector<int> ipm_inputs;  // per-stage input counts the IPM was set up for
  bool built = false;
  std::vector<qp::ConstraintState> shifted_working_set;  // capacity n_max + m_max
  int previous_first_step_variables = -1;                 // after a solved condensed QP
};

ConvexMpc::ConvexMpc() = default;
ConvexMpc::~ConvexMpc() = default;
ConvexMpc::ConvexMpc(ConvexMpc&&) noexcept = default;
ConvexMpc& ConvexMpc::operator=(ConvexMpc&&) noexcept = default;

void ConvexMpc::Setup(const MpcSettings& settings) {
  const auto messages = settings.Validate();
  if (!messages.empty()) {
    std::string all = "MpcSettings: ";
    for (size_t i = 0; i < messages.size(); ++i) all += (i ? "; " : "") + messages[i];
    throw std::invalid_argument(all);
  }
  settings_ = settings;
  auto impl = std::make_unique<Impl>();
  const int N = settings.horizon_steps;
  switch (settings.formulation) {
    case Formulation::kCondensed: {
      impl->condensed.Setup(N);
      qp::DualActiveSetSettings s;
      s.common = Common(settings, s.common.max_iterations);
      impl->dual_active_set.set_settings(s);
      impl->dual_active_set.Setup(kNumInputs * N, 4 * kNumLegs * N);
      impl->shifted_working_set.reserve((kNumInputs + 4 * kNumLegs) * N);
      break;
    }
    case Formulation::kSparseAllLegs:
      impl->sparse.Setup(N, /*include_swing_legs=*/true);
      break;
    case Formulation::kSparseStance:
      if (settings.solver == kRiccatiIpm) {
        impl->ocp.Setup(N);
        impl->ipm_inputs.assign(N + 1, -1);
      } else {
        impl->sparse.Setup(N, /*include_swing_legs=*/false);
      }
      break;
  }
  impl_ = std::move(impl);
  solution_ = MpcSolution{};
  solution_.force_plan.setZero(N, kNumInputs);
  solution_.predicted_states.setZero(N, kNumStates);
}

MpcProblem ConvexMpc::MakeProblem() const {
  MpcProblem p;
  p.Resize(settings_.horizon_steps);
  p.dt = settings_.dt;
  return p;
}

MpcStatus ConvexMpc::Fail(MpcStatus status, qp::SolveStatus qp_status) {
  solution_.forces.setZero();
  solution_.force_plan.setZero();
  solution_.predicted_states.setZero();
  solution_.info.status = status;
  solution_.info.qp_status = qp_status;
  solution_.info.cost = 0.0;
  return status;
}

MpcStatus ConvexMpc::Solve(const MpcProblem& problem) {
  using Clock = std::chrono::steady_clock;
  MpcInfo& info = solution_.info;
  info = MpcInfo{};
  if (!impl_) return Fail(MpcStatus::kNotSetUp, qp::SolveStatus::kInvalidInput);
  switch (CheckProblem(problem)) {
    case ProblemCheck::kValid: break;
    case ProblemCheck::kInvalid: return Fail(MpcStatus::kInvalidProblem, qp::SolveStatus::kInvalidInput);
    case ProblemCheck::kNonFinite: return Fail(MpcStatus::kNonFiniteInput, qp::SolveStatus::kNonFiniteInput);
  }
  const int N = problem.horizon_steps;
  if (N > settings_.horizon_steps) return Fail(MpcStatus::kInvalidProblem, qp::SolveStatus::kInvalidInput);
  info.horizon_steps = N;
  if (solution_.force_plan.rows() != N) {  // a new horizon length: once per size
    solution_.force_plan.setZero(N, kNumInputs);
    solution_.predicted_states.setZero(N, kNumStates);
  }

  Impl& m = *impl_;
  const auto t0 = Clock::now();
  qp::SolveStatus status = qp::SolveStatus::kInvalidInput;
  const qp::SolveInfo* qp_info = nullptr;
  Clock::time_point t1 = t0;
  switch (settings_.formulation) {
    case Formulation::kCondensed: {
      m.condensed.Build(problem);
      t1 = Clock::now();
      info.num_variables = m.condensed.num_variables();
      info.num_constraints = m.condensed.num_constraints();
      if (settings_.warm_start && settings_.warm_start_shift &&
          m.previous_first_step_variables > 0) {
        // Receding horizon: step i+1 of the last QP is step i of this one.
        const auto& previous = m.dual_active_set.working_set();
        const int n = m.condensed.num_variables(), rows = m.condensed.num_constraints();
        if (static_cast<int>(previous.size()) == n + rows) {
          const int s = m.previous_first_step_variables, sr = 4 * s / 3;
          m.shifted_working_set.resize(n + rows);  // within the reserved capacity
          for (int j = 0; j < n; ++j)
            m.shifted_working_set[j] = j + s < n ? previous[j + s] : qp::ConstraintState::kInactive;
          for (int i = 0; i < rows; ++i)
            m.shifted_working_set[n + i] =
                i + sr < rows ? previous[n + i + sr] : qp::ConstraintState::kInactive;
          m.dual_active_set.SetWorkingSet(m.shifted_working_set);
        }
      }
      status = m.dual_active_set.Solve(m.condensed.qp());
      qp_info = &m.dual_active_set.info();
      m.previous_first_step_variables =
          qp::IsSolved(status) ? m.condensed.layout()[0].num_inputs() : -1;
      if (qp::IsSolved(status)) {
        m.condensed.ExtractSolution(problem, m.dual_active_set.x(), &solution_.force_plan,
                                    &solution_.predicted_states);
      }
      break;
    }
    case Formulation::kSparseAllLegs:
    case Formulation::kSparseStance: {
      if (settings_.solver == kRiccatiIpm) {
#ifdef QUADMPC_MPC_HAVE_RICCATI_IPM
        m.ocp.Build(problem);
        t1 = Clock::now();
        info.num_variables = m.ocp.num_variables();
        info.num_constraints = m.ocp.num_constraints();
        const qp::OcpQp& ocp = m.ocp.qp();
        bool same = m.ipm_set_up && static_cast<int>(m.ipm_inputs.size()) == N + 1;
        for (int k = 0; same && k <= N; ++k) same = m.ipm_inputs[k] == ocp.stages[k].num_inputs();
        if (!same) {  // new stage sizes: set up once for them
          qp::RiccatiIpmSettings s;
          s.common = Common(settings_, s.common.max_iterations);
          s.warm_start_shift = settings_.warm_start_shift;
          m.ipm.Setup(ocp, s);
          m.ipm_inputs.resize(N + 1);
          for (int k = 0; k <= N; ++k) m.ipm_inputs[k] = ocp.stages[k].num_inputs();
          m.ipm_set_up = true;
        }
        status = m.ipm.Solve(ocp);
        qp_info = &m.ipm.info();
        if (qp::IsSolved(status)) {
          m.ocp.ExtractSolution(problem, m.ipm.solution(), &solution_.force_plan,
                                &solution_.predicted_states);
        }
#endif
      } else {
#ifdef QUADMPC_MPC_HAVE_ADMM
        m.sparse.Build(problem);
        t1 = Clock::now();
        info.num_variables = m.sparse.num_variables();
        info.num_constraints = m.sparse.num_constraints();
        bool ready = m.admm_set_up && m.admm.num_variables() == m.sparse.num_variables() &&
                     m.admm.num_constraints() == m.sparse.num_constraints() &&
                     m.admm.Update(m.sparse.qp()) == qp::SolveStatus::kSolved;
        if (!ready) {  // first solve or a new sparsity pattern
          qp::AdmmSettings s;
          s.common = Common(settings_, s.common.max_iterations);
          // Polishing is on (the ADMM default): its rejected-polish path used to return
          // a clobbered x (primal residual ~1), and the pinned swing-leg rows made it
          // fail; both fixed in service/qp/admm.cc (tests in tests/service/qp).
          m.admm.Setup(m.sparse.qp(), s);
          m.admm_set_up = true;
        }
        status = m.admm.Solve();
        qp_info = &m.admm.info();
        if (qp::IsSolved(status)) {
          m.sparse.ExtractSolution(problem, m.admm.x(), &solution_.force_plan,
                                   &solution_.predicted_states);
        }
#endif
      }
      break;
    }
  }
  const auto t2 = Clock::now();
  m.built = true;
  info.build_time_s = Seconds(t0, t1);
  info.solve_time_s = Seconds(t1, t2);
  info.iterations = qp_info ? qp_info->iterations : 0;
  info.qp_status = status;
  if (!qp::IsSolved(status)) {
    const int iterations = info.iterations;
    Fail(MpcStatus::kSolverFailed, status);
    info.iterations = iterations;
    return MpcStatus::kSolverFailed;
  }
  if (!solution_.force_plan.allFinite() || !solution_.predicted_states.allFinite()) {
    return Fail(MpcStatus::kSolverFailed, qp::SolveStatus::kNonFiniteSolution);
  }
  for (int leg = 0; leg < kNumLegs; ++leg) {
    solution_.forces.row(leg) = solution_.force_plan.row(0).segment<3>(3 * leg);
  }
  // The forces that will be applied must satisfy the constraints whatever the solver
  // claims (a "solved" status with a bad x must not reach the motors).
  const double tol = 1e-3 * problem.f_max + 10.0 * (settings_.eps_abs + settings_.eps_rel * problem.f_max);
  for (int leg = 0; leg < kNumLegs; ++leg) {
    const auto f = solution_.forces.row(leg);
    const bool ok = problem.contact(0, leg)
                        ? f.z() >= problem.f_min - tol && f.z() <= problem.f_max + tol &&
                              std::abs(f.x()) <= problem.mu * f.z() + tol &&
                              std::abs(f.y()) <= problem.mu * f.z() + tol
                        : f.cwiseAbs().maxCoeff() <= tol;
    if (!ok) return Fail(MpcStatus::kSolverFailed, status);
  }
  info.cost = MpcCost(problem, solution_.predicted_states, solution_.force_plan);
  info.status = status == qp::SolveStatus::kSolved ? MpcStatus::kSolved
                                                   : MpcStatus::kSolvedInaccurate;
  return info.status;
}

const qp::DenseQp* ConvexMpc::condensed_qp() const {
  return impl_ && impl_->built && settings_.formulation == Formulation::kCondensed
             ? &impl_->condensed.qp()
             : nullptr;
}

const qp::SparseQp* ConvexMpc::sparse_qp() const {
  return impl_ && impl_->built && settings_.formulation != Formulation::kCondensed &&
                 settings_.solver != kRiccatiIpm
             ? &impl_->sparse.qp()
             : nullptr;
}

const qp::OcpQp* ConvexMpc::ocp_qp() const {
  return impl_ && impl_->built && settings_.solver == kRiccatiIpm ? &impl_->ocp.qp() : nullptr;
}

void ConvexMpc::ExportBuiltQp(const std::string& directory) const {
#ifdef QUADMPC_MPC_HAVE_PROBLEM_IO
  double constant = 0.0;
  const qp::SparseQp qp = BuiltQpInOsqpForm(&constant);
  qp::WriteProblemDirectory(directory, qp);
  std::ofstream out(std::filesystem::path(directory) / "constant.txt");
  out.precision(17);
  out << constant << "\n";
  if (!out) throw std::runtime_error("cannot write " + directory + "/constant.txt");
#else
  (void)directory;
  throw std::logic_error("ExportBuiltQp: the problem-file writer is not built in");
#endif
}

qp::SparseQp ConvexMpc::BuiltQpInOsqpForm(double* constant) const {
  if (!impl_ || !impl_->built) throw std::logic_error("BuiltQpInOsqpForm: no QP built yet");
  if (const qp::DenseQp* d = condensed_qp()) {
    if (constant) *constant = impl_->condensed.constant();
    return DenseToSparse(*d);
  }
#ifdef QUADMPC_MPC_HAVE_RICCATI_IPM
  if (const qp::OcpQp* o = ocp_qp()) {
    if (constant) *constant = impl_->ocp.constant();
    return qp::OcpToSparse(*o);
  }
#endif
  if (constant) *constant = impl_->sparse.constant();
  return impl_->sparse.qp();
}

}  // namespace quadmpc::mpc
