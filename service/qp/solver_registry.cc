#include "service/qp/solver_registry.h"

#include <cstdio>
#include <stdexcept>
#include <string>
#include <utility>

#include "service/qp/admm.h"
#include "service/qp/dual_active_set.h"
#include "service/qp/problem_io.h"

namespace quadmpc::qp {
namespace {

SparseSolveResult Failed(const SparseQp& qp, SolveStatus status, std::string message = {}) {
  SparseSolveResult r;
  r.info.status = status;
  r.message = std::move(message);
  r.x = Eigen::VectorXd::Zero(qp.num_variables());
  r.y = Eigen::VectorXd::Zero(qp.num_constraints());
  return r;
}

// Dense dual active set: P is densified (so it must be positive definite: a semidefinite
// P answers kInvalidInput), the rows of A become general rows, no variable bounds.
SparseSolveResult SolveDualActiveSet(const SparseQp& qp, const SolveOptions& options) {
  if (std::string msg = CheckSparseQp(qp); !msg.empty()) {
    return Failed(qp, SolveStatus::kInvalidInput, std::move(msg));
  }
  if (qp.num_variables() < 1) return Failed(qp, SolveStatus::kInvalidInput, "no variables");
  // The dense H and A of ToDenseQp and the solver's two n x n factors.
  const double n = qp.num_variables();
  const double dense_bytes = 8.0 * (3.0 * n * n + 2.0 * n * qp.num_constraints());
  const double budget = options.memory_budget_bytes.value_or(kDefaultMemoryBudgetBytes);
  if (dense_bytes > budget) {
    char text[240];
    std::snprintf(text, sizeof(text),
                  "the dense form of this problem (n = %d, m = %d) needs about %.0f MB, above the "
                  "memory budget of %.0f MB; admm solves it sparse",
                  qp.num_variables(), qp.num_constraints(), dense_bytes / 1e6, budget / 1e6);
    return Failed(qp, SolveStatus::kUnsupported, text);
  }
  DualActiveSetSettings settings;
  if (options.eps) settings.common.eps_abs = settings.common.eps_rel = *options.eps;
  if (options.max_iterations) settings.common.max_iterations = *options.max_iterations;
  if (const auto errors = settings.Validate(); !errors.empty()) {
    return Failed(qp, SolveStatus::kInvalidInput, errors.front());
  }
  const DenseQp dense = ToDenseQp(qp);
  DualActiveSetSolver solver(settings);
  solver.Setup(dense.num_variables(), dense.num_constraints());
  const SolveStatus status = solver.Solve(dense);
  SparseSolveResult r;
  r.info = solver.info();
  r.info.status = status;
  r.x = solver.x();
  r.y = solver.y();
  if (status == SolveStatus::kInvalidInput) {
    // Sizes and bounds passed CheckSparseQp, so it is the Hessian.
    r.message =
        "P is not positive definite (the dual active set takes strictly convex QPs only; "
        "admm takes a positive semidefinite P)";
  }
  return r;
}

// ADMM (OSQP algorithm) on the OSQP form as it is; eps sets eps_abs and eps_rel.
SparseSolveResult SolveAdmm(const SparseQp& qp, const SolveOptions& options) {
  if (std::string msg = CheckSparseQp(qp); !msg.empty()) {
    return Failed(qp, SolveStatus::kInvalidInput, std::move(msg));
  }
  if (std::string msg = FindIndefiniteHessian(qp); !msg.empty()) {
    return Failed(qp, SolveStatus::kInvalidInput, std::move(msg));
  }
  AdmmSettings settings;
  if (options.eps) settings.common.eps_abs = settings.common.eps_rel = *options.eps;
  if (options.max_iterations) settings.common.max_iterations = *options.max_iterations;
  if (const auto errors = settings.Validate(); !errors.empty()) {
    return Failed(qp, SolveStatus::kInvalidInput, errors.front());
  }
  AdmmSolver solver;
  try {
    solver.Setup(qp, settings);
  } catch (const std::invalid_argument& e) {
    return Failed(qp, SolveStatus::kInvalidInput, e.what());
  }
  const SolveStatus status = solver.Solve();
  SparseSolveResult r;
  r.info = solver.info();
  r.info.status = status;
  r.x = solver.x();
  r.y = solver.y();
  return r;
}

// The Riccati interior point needs the stage structure of an OcpQp (ocp_qp.h), which an
// OSQP-form problem does not carry: always kUnsupported here. Programs that have an
// OcpQp call RiccatiIpmSolver directly (service/qp/riccati_ipm.h).
SparseSolveResult SolveRiccatiIpm(const SparseQp& qp, const SolveOptions&) {
  return Failed(qp, SolveStatus::kUnsupported);
}

}  // namespace

const std::vector<RegisteredSolver>& RegisteredSolvers() {
  static const std::vector<RegisteredSolver> solvers = {
      {"dual_active_set",
       "dense Goldfarb-Idnani dual active set (strictly convex: P positive definite)",
       SolveDualActiveSet},
      {"admm", "sparse ADMM (OSQP algorithm: Ruiz scaling, cached LDL^T, adaptive rho, polishing)",
       SolveAdmm},
      {"riccati_ipm",
       "Riccati interior point for OCP-structured QPs (answers unsupported for OSQP-form files)",
       SolveRiccatiIpm},
  };
  return solvers;
}

const RegisteredSolver* FindSolver(std::string_view name) {
  for (const RegisteredSolver& s : RegisteredSolvers()) {
    if (s.name == name) return &s;
  }
  return nullptr;
}

}  // namespace quadmpc::qp
