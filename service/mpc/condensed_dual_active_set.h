// The condensed formulation (stance forces only, states substituted: a dense QP) solved by
// the dense dual active-set method. Warm start: the previous solve's working set, shifted
// by one step when MpcSettings::warm_start_shift says each solve is one dt later.
// Allocation-free after the first solve at each stance count (one dense QP per size).
#pragma once

#include <vector>

#include "service/mpc/condensed_formulation.h"
#include "service/mpc/qp_backend.h"
#include "service/qp/dual_active_set.h"

namespace quadmpc::mpc {

class CondensedDualActiveSet final : public QpBackend {
 public:
  std::string_view name() const override { return "condensed+dual_active_set"; }
  void Setup(const MpcSettings& settings) override;
  [[nodiscard]] BackendSolve Solve(const MpcProblem& problem, TrajectoryMatrix* force_plan,
                                   TrajectoryMatrix* predicted_states) override;
  qp::SparseQp BuiltQpInOsqpForm(double* constant) const override;
  const qp::DenseQp* condensed_qp() const override { return built_ ? &condensed_.qp() : nullptr; }

 private:
  void ShiftWorkingSet();

  CondensedFormulation condensed_;
  qp::DualActiveSetSolver solver_;
  bool shift_ = true;
  bool built_ = false;
  std::vector<qp::ConstraintState> shifted_working_set_;  // capacity n_max + m_max
  int previous_first_step_variables_ = -1;                // after a solved QP, else -1
  int previous_first_step_rows_ = 0;
};

}  // namespace quadmpc::mpc
