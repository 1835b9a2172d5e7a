// A sparse formulation (states and forces as variables, OSQP form) solved by ADMM — the
// all-legs form (swing forces pinned to zero by rows) or the stance-only form. Warm start:
// the previous x, y, unshifted. A new sparsity pattern (stance counts) sets the solver up
// again; while the pattern repeats only the values are updated.
#pragma once

#include "service/mpc/qp_backend.h"
#include "service/mpc/sparse_formulation.h"
#include "service/qp/admm.h"

namespace quadmpc::mpc {

class SparseAdmm final : public QpBackend {
 public:
  explicit SparseAdmm(bool include_swing_legs) : include_swing_legs_(include_swing_legs) {}
  std::string_view name() const override {
    return include_swing_legs_ ? "sparse_all_legs+admm" : "sparse_stance+admm";
  }
  void Setup(const MpcSettings& settings) override;
  [[nodiscard]] BackendSolve Solve(const MpcProblem& problem, TrajectoryMatrix* force_plan,
                                   TrajectoryMatrix* predicted_states) override;
  qp::SparseQp BuiltQpInOsqpForm(double* constant) const override;
  const qp::SparseQp* sparse_qp() const override { return built_ ? &sparse_.qp() : nullptr; }

 private:
  bool include_swing_legs_;
  SparseFormulation sparse_;
  qp::AdmmSolver solver_;
  qp::AdmmSettings admm_settings_;
  bool solver_set_up_ = false;
  bool built_ = false;
};

}  // namespace quadmpc::mpc
