#include "service/mpc/convex_mpc.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "service/mpc/qp_backend_registry.h"
#include "service/mpc/srb_dynamics.h"
#include "service/qp/problem_io.h"
#include "service/qp/sparse_qp.h"

namespace quadmpc::mpc {

std::string_view ToString(MpcStatus s) {
  switch (s) {
    case MpcStatus::kSolved:
      return "solved";
    case MpcStatus::kSolvedInaccurate:
      return "solved_inaccurate";
    case MpcStatus::kInvalidProblem:
      return "invalid_problem";
    case MpcStatus::kNonFiniteInput:
      return "non_finite_input";
    case MpcStatus::kSolverFailed:
      return "solver_failed";
    case MpcStatus::kNotSetUp:
      return "not_set_up";
  }
  return "unknown";
}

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
  std::unique_ptr<QpBackend> backend = FindQpBackend(settings.formulation, settings.solver)->make();
  backend->Setup(settings);
  settings_ = settings;
  backend_ = std::move(backend);
  const int N = settings.horizon_steps;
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

// The forces that will be applied must satisfy the constraints whatever the solver
// claims (a "solved" status with a bad x must not reach the motors).
bool ConvexMpc::FirstStepForcesFeasible(const MpcProblem& problem) const {
  const double tol =
      1e-3 * problem.f_max + 10.0 * (settings_.eps_abs + settings_.eps_rel * problem.f_max);
  for (int leg = 0; leg < kNumLegs; ++leg) {
    const auto f = solution_.forces.row(leg);
    const bool ok = problem.contact(0, leg)
                        ? f.z() >= problem.f_min - tol && f.z() <= problem.f_max + tol &&
                              std::abs(f.x()) <= problem.mu * f.z() + tol &&
                              std::abs(f.y()) <= problem.mu * f.z() + tol
                        : f.cwiseAbs().maxCoeff() <= tol;
    if (!ok) return false;
  }
  return true;
}

MpcStatus ConvexMpc::Solve(const MpcProblem& problem) {
  MpcInfo& info = solution_.info;
  info = MpcInfo{};
  if (!backend_) return Fail(MpcStatus::kNotSetUp, qp::SolveStatus::kInvalidInput);
  switch (CheckProblem(problem)) {
    case ProblemCheck::kValid:
      break;
    case ProblemCheck::kInvalid:
      return Fail(MpcStatus::kInvalidProblem, qp::SolveStatus::kInvalidInput);
    case ProblemCheck::kNonFinite:
      return Fail(MpcStatus::kNonFiniteInput, qp::SolveStatus::kNonFiniteInput);
  }
  const int N = problem.horizon_steps;
  if (N > settings_.horizon_steps)
    return Fail(MpcStatus::kInvalidProblem, qp::SolveStatus::kInvalidInput);
  info.horizon_steps = N;
  if (solution_.force_plan.rows() != N) {  // a new horizon length: once per size
    solution_.force_plan.setZero(N, kNumInputs);
    solution_.predicted_states.setZero(N, kNumStates);
  }

  const BackendSolve solve =
      backend_->Solve(problem, &solution_.force_plan, &solution_.predicted_states);
  info.num_variables = solve.num_variables;
  info.num_constraints = solve.num_constraints;
  info.build_time_s = solve.build_time_s;
  info.solve_time_s = solve.solve_time_s;
  info.iterations = solve.iterations;
  info.qp_status = solve.status;
  if (!qp::IsSolved(solve.status)) return Fail(MpcStatus::kSolverFailed, solve.status);
  if (!solution_.force_plan.allFinite() || !solution_.predicted_states.allFinite()) {
    return Fail(MpcStatus::kSolverFailed, qp::SolveStatus::kNonFiniteSolution);
  }
  for (int leg = 0; leg < kNumLegs; ++leg) {
    solution_.forces.row(leg) = solution_.force_plan.row(0).segment<3>(3 * leg);
  }
  if (!FirstStepForcesFeasible(problem)) return Fail(MpcStatus::kSolverFailed, solve.status);
  info.cost = MpcCost(problem, solution_.predicted_states, solution_.force_plan);
  info.status =
      solve.status == qp::SolveStatus::kSolved ? MpcStatus::kSolved : MpcStatus::kSolvedInaccurate;
  return info.status;
}

const qp::DenseQp* ConvexMpc::condensed_qp() const {
  return backend_ ? backend_->condensed_qp() : nullptr;
}

const qp::SparseQp* ConvexMpc::sparse_qp() const {
  return backend_ ? backend_->sparse_qp() : nullptr;
}

const qp::OcpQp* ConvexMpc::ocp_qp() const { return backend_ ? backend_->ocp_qp() : nullptr; }

qp::SparseQp ConvexMpc::BuiltQpInOsqpForm(double* constant) const {
  if (!backend_) throw std::logic_error("BuiltQpInOsqpForm: no QP built yet");
  return backend_->BuiltQpInOsqpForm(constant);
}

void ConvexMpc::ExportBuiltQp(const std::string& directory) const {
  double constant = 0.0;
  const qp::SparseQp qp = BuiltQpInOsqpForm(&constant);
  qp::WriteProblemDirectory(directory, qp);
  std::ofstream out(std::filesystem::path(directory) / "constant.txt");
  out.precision(17);
  out << constant << "\n";
  if (!out) throw std::runtime_error("cannot write " + directory + "/constant.txt");
}

}  // namespace quadmpc::mpc
