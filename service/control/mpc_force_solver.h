// The ConvexMpc (service/mpc/convex_mpc.h) behind the controller's ForceSolver seam.
//
// MakeMpcForceSolver(settings) sets a ConvexMpc up from MpcSettings (formulation, solver,
// horizon, dt) and returns it wrapped; Solve() copies the N×12 force plan and maps
// MpcStatus → PlanStatus (kSolved/kSolvedInaccurate → same; kInvalidProblem, kNotSetUp →
// kInvalidInput; kNonFiniteInput → same; kSolverFailed → kFailed). Allocation: as
// ConvexMpc (none after the first solve at the same sizes). Throws std::invalid_argument
// on settings ConvexMpc rejects, std::runtime_error if this build has no ConvexMpc.
#pragma once

#include <memory>

#include "service/control/controller_settings.h"
#include "service/control/force_plan.h"

namespace quadmpc::control {

/// True if this build includes service/mpc/convex_mpc.h.
bool HasConvexMpc();

std::unique_ptr<ForceSolver> MakeMpcForceSolver(const MpcSettings& settings);

}  // namespace quadmpc::control
