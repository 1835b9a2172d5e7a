// The MPC's settings: which QP is built (formulation), which solver solves it, the horizon
// it is sized for and the QP solver's options. One default per value: these are the values
// quadmpc ships (deploy/config/a1.yaml's `mpc:` section maps to them 1:1, through
// control::MpcSettings, which embeds this struct).
//
// Formulations × solvers (the backends of qp_backend_registry.h):
//   condensed        dual_active_set  (dense Goldfarb–Idnani, warm-started working set)
//   sparse_all_legs  admm             (OSQP-form ADMM)
//   sparse_stance    admm (OSQP form) or riccati_ipm (OCP form, Riccati interior point)
// All three formulations have the same optimum (tests/service/mpc).
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "service/qp/qp_types.h"

namespace quadmpc::mpc {

enum class Formulation : std::uint8_t {
  kSparseAllLegs,  ///< States and all legs' forces as variables, swing forces = 0 by rows.
  kSparseStance,   ///< States and stance forces as variables (OSQP or OCP form).
  kCondensed,      ///< Stance forces only, states substituted (dense QP).
};
/// "sparse_all_legs", "sparse_stance", "condensed".
std::string_view ToString(Formulation formulation);
/// Parses ToString()'s names; false if unknown.
bool ParseFormulation(std::string_view name, Formulation* formulation);

/// Largest horizon a ConvexMpc can be set up for.
inline constexpr int kMaxHorizonSteps = 200;

struct MpcSettings {
  /// Largest N the workspace is sized for, in [1, kMaxHorizonSteps]. 12 × 0.03 s = 0.36 s
  /// = one trot cycle.
  int horizon_steps = 12;
  double dt = 0.03;  ///< MPC step and re-plan period (s), in [0.005, 0.1].
  Formulation formulation = Formulation::kCondensed;  ///< Which QP is built.
  /// A solver that suits the formulation (see above and qp_backend_registry.h).
  std::string solver = "dual_active_set";
  double eps_abs = 1e-6;   ///< QP absolute tolerance, > 0.
  double eps_rel = 1e-6;   ///< QP relative tolerance, >= 0.
  int max_iterations = 0;  ///< QP iteration cap, >= 0; 0: the solver's default.
  /// Start the QP from the previous solve (dual active set: its working set; ADMM: x, y;
  /// Riccati IPM: the primal point and multipliers). Riccati IPM, interleaved A/B over the
  /// bench's 10 consecutive problems (40 rounds), warm (shifted) vs cold: trot N = 10 3.1
  /// vs 4.1 iterations, median 137 vs 165 µs; N = 40 3.4 vs 4.2, 641 vs 725 µs; stand
  /// N = 10 3.6 vs 5.3, 158 vs 210 µs; stand N = 40 9.0 vs 11.1, 1467 vs 1801 µs.
  bool warm_start = true;
  /// With warm_start: assume each Solve() is one step (dt) later than the previous one and
  /// shift the previous solution by a stage (the receding horizon) instead of reusing it
  /// index for index — the dual active set shifts its working set by the first step's
  /// variables, the Riccati IPM starts stage k from the previous stage k + 1. (ADMM
  /// warm-starts unshifted.)
  bool warm_start_shift = true;

  /// One message per bad field (empty when valid), each starting with `prefix` and the
  /// field's name, e.g. "mpc.solver 'riccati_ipm' cannot solve formulation 'condensed'".
  std::vector<std::string> Validate(std::string_view prefix = "") const;
};

/// The options every QP solver takes, from `settings`; `solver_default_iterations` where
/// max_iterations is 0.
qp::CommonSettings CommonQpSettings(const MpcSettings& settings, int solver_default_iterations);

}  // namespace quadmpc::mpc
