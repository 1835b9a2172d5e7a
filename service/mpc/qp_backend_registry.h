// The QP backends ConvexMpc can use, by formulation and solver name: the one list of
// which solver suits which formulation (MpcSettings::Validate, the controller's YAML and
// the benches read it from here).
#pragma once

#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "service/mpc/qp_backend.h"

namespace quadmpc::mpc {

struct QpBackendEntry {
  Formulation formulation;
  std::string_view solver;       ///< As MpcSettings::solver.
  std::string_view description;  ///< One line for listings.
  std::unique_ptr<QpBackend> (*make)();
};

/// Every backend, in a fixed order (the first is the default pairing).
const std::vector<QpBackendEntry>& QpBackends();

/// The backend pairing `formulation` with `solver`, or nullptr.
const QpBackendEntry* FindQpBackend(Formulation formulation, std::string_view solver);

/// The distinct solver names, in registry order.
std::vector<std::string_view> SolverNames();
/// The solver names joined with ", " (for messages).
std::string SolverNameList();

}  // namespace quadmpc::mpc
