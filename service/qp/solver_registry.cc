#include "service/qp/solver_registry.h"

#include "service/qp/dual_active_set.h"
#include "service/qp/problem_io.h"

namespace quadmpc::qp {
namespace {

SparseSolveResult Failed(const SparseQp& qp, SolveStatus status) {
  SparseSolveResult r;
  r.info.status = status;
  r.x = Eigen::VectorXd::Zero(qp.num_variables());
  r.y = Eigen::VectorXd::Zero(qp.num_constraints());
  return r;
}

// Dense dual active set: P is densified (so it must be positive definite: a semidefinite
// P answers kInvalidInput), the rows of A become general rows, no variable bounds.
SparseSolveResult SolveDualActiveSet(const SparseQp& qp, const SolveOptions& options) {
  if (!CheckSparseQp(qp).empty() || qp.num_variables() < 1) {
    return Failed(qp, SolveStatus::kInvalidInput);
  }
  DualActiveSetSettings settings;
  if (options.eps) settings.common.eps_abs = settings.common.eps_rel = *options.eps;
  if (options.max_iterations) settings.common.max_iterations = *options.max_iterations;
  if (!settings.Validate().empty()) return Failed(qp, SolveStatus::kInvalidInput);
  const DenseQp dense = ToDenseQp(qp);
  DualActiveSetSolver solver(settings);
  solver.Setup(dense.num_variables(), dense.num_constraints());
  const SolveStatus status = solver.Solve(dense);
  SparseSolveResult r;
  r.info = solver.info();
  r.info.status = status;
  r.x = solver.x();
  r.y = solver.y();
  return r;
}

}  // namespace

const std::vector<RegisteredSolver>& RegisteredSolvers() {
  static const std::vector<RegisteredSolver> solvers = {
      {"dual-active-set",
       "dense Goldfarb-Idnani dual active set (strictly convex: P positive definite)",
       SolveDualActiveSet},
      // qp-sparse: add "admm" and "riccati-ipm" here.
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
