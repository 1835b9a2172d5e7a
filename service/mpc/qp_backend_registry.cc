#include "service/mpc/qp_backend_registry.h"

#include <algorithm>

#include "service/mpc/condensed_dual_active_set.h"
#include "service/mpc/sparse_admm.h"
#include "service/mpc/stance_riccati_ipm.h"

namespace quadmpc::mpc {

const std::vector<QpBackendEntry>& QpBackends() {
  static const std::vector<QpBackendEntry> backends{
      {Formulation::kCondensed, "dual_active_set",
       "dense QP of the stance forces, Goldfarb-Idnani dual active set, warm-started working set",
       [] { return std::unique_ptr<QpBackend>(new CondensedDualActiveSet()); }},
      {Formulation::kSparseAllLegs, "admm", "states and all legs' forces, OSQP-form ADMM",
       [] { return std::unique_ptr<QpBackend>(new SparseAdmm(/*include_swing_legs=*/true)); }},
      {Formulation::kSparseStance, "admm", "states and stance forces, OSQP-form ADMM",
       [] { return std::unique_ptr<QpBackend>(new SparseAdmm(/*include_swing_legs=*/false)); }},
      {Formulation::kSparseStance, "riccati_ipm",
       "states and stance forces in OCP form, Riccati interior point",
       [] { return std::unique_ptr<QpBackend>(new StanceRiccatiIpm()); }},
  };
  return backends;
}

const QpBackendEntry* FindQpBackend(Formulation formulation, std::string_view solver) {
  for (const QpBackendEntry& e : QpBackends()) {
    if (e.formulation == formulation && e.solver == solver) return &e;
  }
  return nullptr;
}

std::vector<std::string_view> SolverNames() {
  std::vector<std::string_view> names;
  for (const QpBackendEntry& e : QpBackends()) {
    if (std::find(names.begin(), names.end(), e.solver) == names.end()) names.push_back(e.solver);
  }
  return names;
}

std::string SolverNameList() {
  std::string out;
  for (const std::string_view name : SolverNames()) {
    if (!out.empty()) out += ", ";
    out += name;
  }
  return out;
}

}  // namespace quadmpc::mpc
