// The sparse stance formulation in OCP form (per-stage dynamics, stance forces as inputs)
// solved by the Riccati interior-point method. Warm start: the previous primal point and
// multipliers, shifted by a stage with MpcSettings::warm_start_shift.
//
// ALLOCATES: the solver is set up again (~100 allocations, and without a warm start)
// whenever the sequence of stage input counts differs from the previous solve's, which in
// a walking gait is every solve; only a constant stance pattern (the stand gait) is
// allocation-free here (tests/service/control StepWithMpc).
#pragma once

#include <vector>

#include "service/mpc/ocp_formulation.h"
#include "service/mpc/qp_backend.h"
#include "service/qp/riccati_ipm.h"

namespace quadmpc::mpc {

class StanceRiccatiIpm final : public QpBackend {
 public:
  std::string_view name() const override { return "sparse_stance+riccati_ipm"; }
  void Setup(const MpcSettings& settings) override;
  [[nodiscard]] BackendSolve Solve(const MpcProblem& problem, TrajectoryMatrix* force_plan,
                                   TrajectoryMatrix* predicted_states) override;
  qp::SparseQp BuiltQpInOsqpForm(double* constant) const override;
  const qp::OcpQp* ocp_qp() const override { return built_ ? &ocp_.qp() : nullptr; }

 private:
  bool StageInputsUnchanged(int N) const;

  OcpFormulation ocp_;
  qp::RiccatiIpmSolver solver_;
  qp::RiccatiIpmSettings ipm_settings_;
  bool solver_set_up_ = false;
  bool built_ = false;
  std::vector<int> stage_inputs_;  // per-stage input counts the solver was set up for
};

}  // namespace quadmpc::mpc
