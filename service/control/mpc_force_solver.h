// The ConvexMpc adapter: the controller's ForceSolver backed by the single-rigid-body
// convex MPC (service/mpc) in the configured formulation and QP solver.
//
// Names (ControllerSettings::mpc): formulation "condensed" | "sparse_all_legs" (swing
// forces held at 0 by rows) | "sparse_stance" (swing legs eliminated); solver
// "dual_active_set" (condensed), "admm" (any sparse), "riccati_ipm" (sparse_stance).
// Allocation: the constructor sets the MPC up; Solve() allocates only the first time a
// problem of new sizes is seen (ConvexMpc's contract). Not thread-safe: one per thread.
#pragma once

#include <memory>
#include <string>

#include "service/control/controller_settings.h"
#include "service/control/force_plan.h"
#include "service/mpc/convex_mpc.h"

namespace quadmpc::control {

class MpcForceSolver final : public ForceSolver {
 public:
  /// Throws std::invalid_argument naming the field when the formulation or solver name
  /// is unknown or the pair does not fit together.
  explicit MpcForceSolver(const ControllerSettings& settings);

  [[nodiscard]] ForceSolveInfo Solve(const mpc::MpcProblem& problem,
                                     mpc::TrajectoryMatrix* forces) override;
  std::string_view name() const override { return name_; }

  const mpc::ConvexMpc& mpc() const { return mpc_; }

 private:
  mpc::ConvexMpc mpc_;
  std::string name_;
};

/// The MPC solver the settings name.
std::unique_ptr<ForceSolver> MakeMpcForceSolver(const ControllerSettings& settings);

}  // namespace quadmpc::control
