// The ConvexMpc (service/mpc/convex_mpc.h) behind the controller's ForceSolver seam.
//
// MakeMpcForceSolver(settings) sets a ConvexMpc up from the solver's part of the MPC
// settings (mpc::MpcSettings, which control::MpcSettings embeds) and returns it wrapped;
// Solve() copies the N×12 force plan and reports the MPC's and the QP's own outcomes
// (ForceSolveInfo). Allocation: as ConvexMpc. Throws std::invalid_argument on settings
// ConvexMpc rejects.
#pragma once

#include <memory>

#include "service/control/controller_settings.h"
#include "service/control/force_plan.h"

namespace quadmpc::control {

std::unique_ptr<ForceSolver> MakeMpcForceSolver(const MpcSettings& settings);

}  // namespace quadmpc::control
