#include "service/mpc/mpc_settings.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "service/mpc/qp_backend_registry.h"

namespace quadmpc::mpc {
namespace {

std::string Num(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

}  // namespace

std::string_view ToString(Formulation f) {
  switch (f) {
    case Formulation::kSparseAllLegs:
      return "sparse_all_legs";
    case Formulation::kSparseStance:
      return "sparse_stance";
    case Formulation::kCondensed:
      return "condensed";
  }
  return "unknown";
}

bool ParseFormulation(std::string_view name, Formulation* f) {
  for (Formulation c :
       {Formulation::kSparseAllLegs, Formulation::kSparseStance, Formulation::kCondensed}) {
    if (name == ToString(c)) {
      *f = c;
      return true;
    }
  }
  return false;
}

std::vector<std::string> MpcSettings::Validate(std::string_view prefix) const {
  std::vector<std::string> m;
  const std::string p(prefix);
  if (horizon_steps < 1 || horizon_steps > kMaxHorizonSteps) {
    m.push_back(p + "horizon_steps must be in [1, " + std::to_string(kMaxHorizonSteps) + "], got " +
                std::to_string(horizon_steps));
  }
  if (!(dt >= 0.005 && dt <= 0.1)) m.push_back(p + "dt must be in [0.005, 0.1], got " + Num(dt));
  const auto names = SolverNames();
  if (std::find(names.begin(), names.end(), solver) == names.end()) {
    m.push_back(p + "solver must be one of " + SolverNameList() + ", got '" + solver + "'");
  } else if (FindQpBackend(formulation, solver) == nullptr) {
    m.push_back(p + "solver '" + solver + "' cannot solve formulation '" +
                std::string(ToString(formulation)) + "'");
  }
  if (!(eps_abs > 0.0) || !std::isfinite(eps_abs))
    m.push_back(p + "eps_abs must be > 0, got " + Num(eps_abs));
  if (!(eps_rel >= 0.0) || !std::isfinite(eps_rel))
    m.push_back(p + "eps_rel must be >= 0, got " + Num(eps_rel));
  if (max_iterations < 0) {
    m.push_back(p + "max_iterations must be >= 0, got " + std::to_string(max_iterations));
  }
  return m;
}

qp::CommonSettings CommonQpSettings(const MpcSettings& s, int solver_default_iterations) {
  qp::CommonSettings c;
  c.eps_abs = s.eps_abs;
  c.eps_rel = s.eps_rel;
  c.max_iterations = s.max_iterations > 0 ? s.max_iterations : solver_default_iterations;
  c.warm_start = s.warm_start;
  return c;
}

}  // namespace quadmpc::mpc
