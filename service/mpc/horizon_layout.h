// Which legs carry force variables at each step of the horizon, and where their
// variables sit in a QP. Shared by the formulations; sized at Setup, filled per build.
#pragma once

#include <array>
#include <vector>

#include "service/mpc/mpc_problem.h"

namespace quadmpc::mpc {

/// The legs with force variables in one step: the stance legs, or all four legs in the
/// sparse all-legs formulation (then `stance` says which of them may push).
struct StepLegs {
  int count = 0;                        ///< Legs with variables in this step.
  std::array<int, kNumLegs> leg{};      ///< Their indices (0..3, FR FL RR RL), ascending.
  std::array<bool, kNumLegs> stance{};  ///< stance[a]: leg[a] is in contact.
  int num_inputs() const { return kForcesPerLeg * count; }
};

/// Fills layout[0..N-1] from the contact table (allocation-free if layout has >= N entries).
/// Returns Σ num_inputs().
int FillHorizonLayout(const MpcProblem& problem, bool include_swing_legs,
                      std::vector<StepLegs>* layout);

/// Writes u (N×12, all legs, zeros for legs without variables) from per-step input
/// vectors laid out as `layout` says; `inputs(i)` returns step i's inputs (3·count).
template <class InputsOfStep>
void ScatterForces(const std::vector<StepLegs>& layout, int N, InputsOfStep&& inputs,
                   TrajectoryMatrix* u) {
  for (int i = 0; i < N; ++i) {
    u->row(i).setZero();
    const auto v = inputs(i);
    for (int a = 0; a < layout[i].count; ++a) {
      u->row(i).segment<3>(3 * layout[i].leg[a]) = v.template segment<3>(3 * a).transpose();
    }
  }
}

}  // namespace quadmpc::mpc
