#include "service/mpc/mpc_problem.h"

#include <cmath>
#include <sstream>

#include <Eigen/Cholesky>

namespace quadmpc::mpc {
namespace {

enum class Fault { kInvalid, kNonFinite };

std::string Num(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

// Calls report(fault, make_message) once per bad field; make_message() builds the text
// only when the caller wants it, so the check itself does not allocate.
template <class Report>
void CheckFields(const MpcProblem& p, Report&& report) {
  const int N = p.horizon_steps;
  if (N < 1) {
    report(Fault::kInvalid, [&] { return "horizon_steps must be >= 1, got " + std::to_string(N); });
  }
  if (!std::isfinite(p.dt)) {
    report(Fault::kNonFinite, [&] { return "dt must be finite, got " + Num(p.dt); });
  } else if (p.dt <= 0.0) {
    report(Fault::kInvalid, [&] { return "dt must be > 0, got " + Num(p.dt); });
  }
  if (!p.x0.allFinite()) {
    report(Fault::kNonFinite, [&] { return std::string("x0 holds a non-finite value"); });
  }
  auto check_rows = [&](const char* name, Eigen::Index rows) {
    if (N >= 1 && rows != N) {
      report(Fault::kInvalid, [&, name, rows] {
        return std::string(name) + " has " + std::to_string(rows) +
               " rows, expected horizon_steps = " + std::to_string(N);
      });
      return false;
    }
    return true;
  };
  if (check_rows("x_ref", p.x_ref.rows()) && !p.x_ref.allFinite()) {
    report(Fault::kNonFinite, [&] { return std::string("x_ref holds a non-finite value"); });
  }
  check_rows("contact", p.contact.rows());
  if (check_rows("foot_positions", p.foot_positions.rows()) && !p.foot_positions.allFinite()) {
    report(Fault::kNonFinite,
           [&] { return std::string("foot_positions holds a non-finite value"); });
  }
  auto positive = [&](const char* name, double v) {
    if (!std::isfinite(v)) {
      report(Fault::kNonFinite,
             [&, name, v] { return std::string(name) + " must be finite, got " + Num(v); });
    } else if (v <= 0.0) {
      report(Fault::kInvalid,
             [&, name, v] { return std::string(name) + " must be > 0, got " + Num(v); });
    }
  };
  positive("mass", p.mass);
  if (!p.inertia.allFinite()) {
    report(Fault::kNonFinite, [&] { return std::string("inertia holds a non-finite value"); });
  } else {
    const bool symmetric =
        (p.inertia - p.inertia.transpose()).cwiseAbs().maxCoeff() <= 1e-9 * p.inertia.norm();
    Eigen::LLT<Eigen::Matrix3d> llt(p.inertia);
    if (!symmetric || llt.info() != Eigen::Success) {
      report(Fault::kInvalid, [&] {
        return std::string("inertia must be symmetric positive definite, diagonal (") +
               Num(p.inertia(0, 0)) + ", " + Num(p.inertia(1, 1)) + ", " + Num(p.inertia(2, 2)) +
               ")";
      });
    }
  }
  if (!p.state_weight.allFinite()) {
    report(Fault::kNonFinite, [&] { return std::string("state_weight holds a non-finite value"); });
  } else if (p.state_weight.minCoeff() < 0.0) {
    report(Fault::kInvalid,
           [&] { return "state_weight must be >= 0, got " + Num(p.state_weight.minCoeff()); });
  }
  if (!p.force_weight.allFinite()) {
    report(Fault::kNonFinite, [&] { return std::string("force_weight holds a non-finite value"); });
  } else if (p.force_weight.minCoeff() <= 0.0) {
    report(Fault::kInvalid,
           [&] { return "force_weight must be > 0, got " + Num(p.force_weight.minCoeff()); });
  }
  positive("mu", p.mu);
  positive("f_min", p.f_min);
  if (!std::isfinite(p.f_max)) {
    report(Fault::kNonFinite, [&] { return "f_max must be finite, got " + Num(p.f_max); });
  } else if (std::isfinite(p.f_min) && p.f_max <= p.f_min) {
    report(Fault::kInvalid,
           [&] { return "f_max must be > f_min = " + Num(p.f_min) + ", got " + Num(p.f_max); });
  }
  if (!std::isfinite(p.gravity)) {
    report(Fault::kNonFinite, [&] { return "gravity must be finite, got " + Num(p.gravity); });
  } else if (p.gravity < 0.0) {
    report(Fault::kInvalid, [&] { return "gravity must be >= 0, got " + Num(p.gravity); });
  }
}

}  // namespace

void MpcProblem::Resize(int N) {
  horizon_steps = N;
  x_ref.setZero(N, kNumStates);
  contact.setConstant(N, kNumLegs, true);
  foot_positions.setZero(N, kNumInputs);
}

int MpcProblem::num_stance(int i) const {
  int n = 0;
  for (int leg = 0; leg < kNumLegs; ++leg) n += contact(i, leg) ? 1 : 0;
  return n;
}

std::vector<std::string> MpcProblem::Validate() const {
  std::vector<std::string> messages;
  CheckFields(*this, [&](Fault, auto&& make_message) { messages.push_back(make_message()); });
  return messages;
}

ProblemCheck CheckProblem(const MpcProblem& problem) {
  ProblemCheck result = ProblemCheck::kValid;
  CheckFields(problem, [&](Fault fault, auto&&) {
    if (fault == Fault::kNonFinite) {
      result = ProblemCheck::kNonFinite;
    } else if (result == ProblemCheck::kValid) {
      result = ProblemCheck::kInvalid;
    }
  });
  return result;
}

}  // namespace quadmpc::mpc
