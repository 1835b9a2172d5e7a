#include "service/qp/ocp_qp.h"

#include <sstream>
#include <stdexcept>

namespace quadmpc::qp {
namespace {

// A raw loop instead of Eigen's hasNaN(), which costs about 1 ns an entry (a solver checks
// every entry of the QP on every Solve()).
bool BoundsNaN(const Eigen::VectorXd& v) {
  const double* p = v.data();
  bool nan = false;
  for (Eigen::Index i = 0; i < v.size(); ++i) nan |= p[i] != p[i];
  return nan;
}

std::string SizeMessage(int k, const char* name, Eigen::Index r, Eigen::Index c, Eigen::Index er,
                        Eigen::Index ec) {
  std::ostringstream msg;
  msg << "stages[" << k << "]." << name << " is " << r << "x" << c << ", expected " << er << "x"
      << ec;
  return msg.str();
}

}  // namespace

void OcpQp::Resize(const std::vector<int>& nx, const std::vector<int>& nu,
                   const std::vector<int>& ng) {
  if (nx.empty() || nu.size() != nx.size() || ng.size() != nx.size()) {
    throw std::invalid_argument(
        "OcpQp::Resize: nx, nu, ng must have the same length N+1 >= 1, got " +
        std::to_string(nx.size()) + ", " + std::to_string(nu.size()) + ", " +
        std::to_string(ng.size()));
  }
  const int stages_count = static_cast<int>(nx.size());
  stages.assign(stages_count, OcpStage{});
  for (int k = 0; k < stages_count; ++k) {
    if (nx[k] < 0 || nu[k] < 0 || ng[k] < 0) {
      throw std::invalid_argument("OcpQp::Resize: negative size at stage " + std::to_string(k));
    }
    OcpStage& s = stages[k];
    const int nn = (k + 1 < stages_count) ? nx[k + 1] : 0;
    s.A = Eigen::MatrixXd::Zero(nn, nx[k]);
    s.B = Eigen::MatrixXd::Zero(nn, nu[k]);
    s.b = Eigen::VectorXd::Zero(nn);
    s.Q = Eigen::MatrixXd::Zero(nx[k], nx[k]);
    s.S = Eigen::MatrixXd::Zero(nu[k], nx[k]);
    s.R = Eigen::MatrixXd::Zero(nu[k], nu[k]);
    s.q = Eigen::VectorXd::Zero(nx[k]);
    s.r = Eigen::VectorXd::Zero(nu[k]);
    s.C = Eigen::MatrixXd::Zero(ng[k], nx[k]);
    s.D = Eigen::MatrixXd::Zero(ng[k], nu[k]);
    s.lg = Eigen::VectorXd::Constant(ng[k], -kInfinity);
    s.ug = Eigen::VectorXd::Constant(ng[k], kInfinity);
    s.lbx = Eigen::VectorXd::Constant(nx[k], -kInfinity);
    s.ubx = Eigen::VectorXd::Constant(nx[k], kInfinity);
    s.lbu = Eigen::VectorXd::Constant(nu[k], -kInfinity);
    s.ubu = Eigen::VectorXd::Constant(nu[k], kInfinity);
  }
  x0 = Eigen::VectorXd::Zero(nx[0]);
}

std::string CheckOcpQp(const OcpQp& qp) {
  if (qp.stages.empty()) return "stages is empty; need N+1 >= 1 stages";
  const int last = qp.horizon();
  for (int k = 0; k <= last; ++k) {
    const OcpStage& s = qp.stages[k];
    const Eigen::Index nx = s.Q.rows(), nu = s.R.rows(), ng = s.C.rows();
    const Eigen::Index nn = (k < last) ? qp.stages[k + 1].Q.rows() : 0;
    if (s.Q.cols() != nx) return SizeMessage(k, "Q", s.Q.rows(), s.Q.cols(), nx, nx);
    if (s.R.cols() != nu) return SizeMessage(k, "R", s.R.rows(), s.R.cols(), nu, nu);
    if (s.A.rows() != nn || s.A.cols() != (nn ? nx : s.A.cols()))
      return SizeMessage(k, "A", s.A.rows(), s.A.cols(), nn, nx);
    if (nn && (s.B.rows() != nn || s.B.cols() != nu))
      return SizeMessage(k, "B", s.B.rows(), s.B.cols(), nn, nu);
    if (!nn && s.B.rows() != 0) return SizeMessage(k, "B", s.B.rows(), s.B.cols(), 0, nu);
    if (s.b.size() != nn) return SizeMessage(k, "b", s.b.size(), 1, nn, 1);
    if (s.S.rows() != nu || s.S.cols() != nx)
      return SizeMessage(k, "S", s.S.rows(), s.S.cols(), nu, nx);
    if (s.q.size() != nx) return SizeMessage(k, "q", s.q.size(), 1, nx, 1);
    if (s.r.size() != nu) return SizeMessage(k, "r", s.r.size(), 1, nu, 1);
    if (s.D.rows() != ng || s.D.cols() != nu)
      return SizeMessage(k, "D", s.D.rows(), s.D.cols(), ng, nu);
    if (s.C.cols() != nx) return SizeMessage(k, "C", s.C.rows(), s.C.cols(), ng, nx);
    if (s.lg.size() != ng) return SizeMessage(k, "lg", s.lg.size(), 1, ng, 1);
    if (s.ug.size() != ng) return SizeMessage(k, "ug", s.ug.size(), 1, ng, 1);
    if (s.lbx.size() != nx) return SizeMessage(k, "lbx", s.lbx.size(), 1, nx, 1);
    if (s.ubx.size() != nx) return SizeMessage(k, "ubx", s.ubx.size(), 1, nx, 1);
    if (s.lbu.size() != nu) return SizeMessage(k, "lbu", s.lbu.size(), 1, nu, 1);
    if (s.ubu.size() != nu) return SizeMessage(k, "ubu", s.ubu.size(), 1, nu, 1);
    auto check_order = [&](const Eigen::VectorXd& lo, const Eigen::VectorXd& hi,
                           const char* name) -> std::string {
      for (Eigen::Index i = 0; i < lo.size(); ++i) {
        if (lo[i] > hi[i]) {
          std::ostringstream msg;
          msg << "stages[" << k << "]: lower bound " << lo[i] << " > upper bound " << hi[i]
              << " in " << name << " row " << i;
          return msg.str();
        }
      }
      return {};
    };
    if (auto m = check_order(s.lg, s.ug, "lg/ug"); !m.empty()) return m;
    if (auto m = check_order(s.lbx, s.ubx, "lbx/ubx"); !m.empty()) return m;
    if (auto m = check_order(s.lbu, s.ubu, "lbu/ubu"); !m.empty()) return m;
  }
  if (qp.fix_initial_state && qp.x0.size() != qp.stages[0].Q.rows()) {
    return "x0 has " + std::to_string(qp.x0.size()) +
           " entries, expected nx_0 = " + std::to_string(qp.stages[0].Q.rows());
  }
  return {};
}

bool HasNonFiniteData(const OcpQp& qp) {
  for (const OcpStage& s : qp.stages) {
    if (!AllFinite(s.A) || !AllFinite(s.B) || !AllFinite(s.b) || !AllFinite(s.Q) ||
        !AllFinite(s.S) || !AllFinite(s.R) || !AllFinite(s.q) || !AllFinite(s.r) ||
        !AllFinite(s.C) || !AllFinite(s.D))
      return true;
    if (BoundsNaN(s.lg) || BoundsNaN(s.ug) || BoundsNaN(s.lbx) || BoundsNaN(s.ubx) ||
        BoundsNaN(s.lbu) || BoundsNaN(s.ubu))
      return true;
  }
  return qp.fix_initial_state && !AllFinite(qp.x0);
}

void OcpSolution::Resize(const OcpQp& qp) {
  const int n = static_cast<int>(qp.stages.size());
  x.resize(n);
  u.resize(n);
  y_g.resize(n);
  y_bx.resize(n);
  y_bu.resize(n);
  pi.resize(n > 0 ? n - 1 : 0);
  for (int k = 0; k < n; ++k) {
    const OcpStage& s = qp.stages[k];
    x[k] = Eigen::VectorXd::Zero(s.num_states());
    u[k] = Eigen::VectorXd::Zero(s.num_inputs());
    y_g[k] = Eigen::VectorXd::Zero(s.num_constraints());
    y_bx[k] = Eigen::VectorXd::Zero(s.num_states());
    y_bu[k] = Eigen::VectorXd::Zero(s.num_inputs());
    if (k + 1 < n) pi[k] = Eigen::VectorXd::Zero(s.num_next_states());
  }
}

double OcpObjective(const OcpQp& qp, const OcpSolution& sol) {
  double f = 0.0;
  for (size_t k = 0; k < qp.stages.size(); ++k) {
    const OcpStage& s = qp.stages[k];
    const auto& x = sol.x[k];
    const auto& u = sol.u[k];
    f += 0.5 * x.dot(s.Q * x) + u.dot(s.S * x) + 0.5 * u.dot(s.R * u) + s.q.dot(x) + s.r.dot(u);
  }
  return f;
}

}  // namespace quadmpc::qp
