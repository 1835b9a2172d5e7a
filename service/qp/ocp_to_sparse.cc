#include "service/qp/ocp_to_sparse.h"

#include <stdexcept>

#include <Eigen/SparseCore>

namespace quadmpc::qp {
namespace {

bool Finite(double lo, double hi) { return lo > -kInfinity || hi < kInfinity; }

}  // namespace

SparseQp OcpToSparse(const OcpQp& ocp, OcpSparseLayout* layout_out,
                     const OcpToSparseOptions& options) {
  if (const std::string msg = CheckOcpQp(ocp); !msg.empty()) {
    throw std::invalid_argument("OcpToSparse: " + msg);
  }
  const int stages = static_cast<int>(ocp.stages.size());
  OcpSparseLayout L;
  L.x_offset.resize(stages);
  L.u_offset.resize(stages);
  L.g_row.resize(stages);
  L.bx_row.resize(stages);
  L.bu_row.resize(stages);
  L.dynamics_row.resize(stages - 1);
  int n = 0;
  for (int k = 0; k < stages; ++k) {
    L.x_offset[k] = n;
    n += ocp.stages[k].num_states();
    L.u_offset[k] = n;
    n += ocp.stages[k].num_inputs();
  }
  int m = 0;
  if (ocp.fix_initial_state) {
    L.x0_row = 0;
    m += ocp.stages[0].num_states();
  }
  for (int k = 0; k < stages; ++k) {
    const OcpStage& s = ocp.stages[k];
    L.g_row[k] = m;
    m += s.num_constraints();
    L.bx_row[k].assign(s.num_states(), -1);
    for (int i = 0; i < s.num_states(); ++i) {
      if (k == 0 && ocp.fix_initial_state) continue;
      if (Finite(s.lbx[i], s.ubx[i])) L.bx_row[k][i] = m++;
    }
    L.bu_row[k].assign(s.num_inputs(), -1);
    for (int i = 0; i < s.num_inputs(); ++i) {
      if (Finite(s.lbu[i], s.ubu[i])) L.bu_row[k][i] = m++;
    }
    if (k + 1 < stages) {
      L.dynamics_row[k] = m;
      m += s.num_next_states();
    }
  }
  L.num_variables = n;
  L.num_constraints = m;

  SparseQp qp;
  qp.q.resize(n);
  qp.l.resize(m);
  qp.u.resize(m);
  std::vector<Eigen::Triplet<double>> p_trip, a_trip;
  auto keep = [&](double v) { return !options.drop_zeros || v != 0.0; };
  for (int k = 0; k < stages; ++k) {
    const OcpStage& s = ocp.stages[k];
    const int xo = L.x_offset[k], uo = L.u_offset[k];
    const int nx = s.num_states(), nu = s.num_inputs();
    // Upper triangle of [Q S'; S R] with x before u: Q upper, S' (x rows, u columns), R upper.
    for (int j = 0; j < nx; ++j)
      for (int i = 0; i <= j; ++i)
        if (keep(s.Q(i, j))) p_trip.emplace_back(xo + i, xo + j, s.Q(i, j));
    for (int j = 0; j < nu; ++j) {
      for (int i = 0; i < nx; ++i)
        if (keep(s.S(j, i))) p_trip.emplace_back(xo + i, uo + j, s.S(j, i));
      for (int i = 0; i <= j; ++i)
        if (keep(s.R(i, j))) p_trip.emplace_back(uo + i, uo + j, s.R(i, j));
    }
    qp.q.segment(xo, nx) = s.q;
    qp.q.segment(uo, nu) = s.r;
    // General rows.
    for (int r = 0; r < s.num_constraints(); ++r) {
      const int row = L.g_row[k] + r;
      for (int i = 0; i < nx; ++i)
        if (keep(s.C(r, i))) a_trip.emplace_back(row, xo + i, s.C(r, i));
      for (int i = 0; i < nu; ++i)
        if (keep(s.D(r, i))) a_trip.emplace_back(row, uo + i, s.D(r, i));
      qp.l[row] = s.lg[r];
      qp.u[row] = s.ug[r];
    }
    for (int i = 0; i < nx; ++i) {
      const int row = L.bx_row[k][i];
      if (row < 0) continue;
      a_trip.emplace_back(row, xo + i, 1.0);
      qp.l[row] = s.lbx[i];
      qp.u[row] = s.ubx[i];
    }
    for (int i = 0; i < nu; ++i) {
      const int row = L.bu_row[k][i];
      if (row < 0) continue;
      a_trip.emplace_back(row, uo + i, 1.0);
      qp.l[row] = s.lbu[i];
      qp.u[row] = s.ubu[i];
    }
    if (k + 1 < stages) {
      const int row0 = L.dynamics_row[k];
      const int xn = L.x_offset[k + 1];
      for (int r = 0; r < s.num_next_states(); ++r) {
        for (int i = 0; i < nx; ++i)
          if (keep(s.A(r, i))) a_trip.emplace_back(row0 + r, xo + i, s.A(r, i));
        for (int i = 0; i < nu; ++i)
          if (keep(s.B(r, i))) a_trip.emplace_back(row0 + r, uo + i, s.B(r, i));
        a_trip.emplace_back(row0 + r, xn + r, -1.0);
        qp.l[row0 + r] = -s.b[r];
        qp.u[row0 + r] = -s.b[r];
      }
    }
  }
  if (ocp.fix_initial_state) {
    for (int i = 0; i < ocp.stages[0].num_states(); ++i) {
      a_trip.emplace_back(i, L.x_offset[0] + i, 1.0);
      qp.l[i] = ocp.x0[i];
      qp.u[i] = ocp.x0[i];
    }
  }
  qp.P.resize(n, n);
  qp.P.setFromTriplets(p_trip.begin(), p_trip.end());
  qp.P.makeCompressed();
  qp.A.resize(m, n);
  qp.A.setFromTriplets(a_trip.begin(), a_trip.end());
  qp.A.makeCompressed();
  if (layout_out) *layout_out = std::move(L);
  return qp;
}

void SparseToOcpSolution(const OcpQp& ocp, const OcpSparseLayout& layout,
                         const Eigen::Ref<const Eigen::VectorXd>& x,
                         const Eigen::Ref<const Eigen::VectorXd>& y, OcpSolution* sol) {
  const int stages = static_cast<int>(ocp.stages.size());
  if (static_cast<int>(sol->x.size()) != stages) sol->Resize(ocp);
  for (int k = 0; k < stages; ++k) {
    const OcpStage& s = ocp.stages[k];
    const int nx = s.num_states(), nu = s.num_inputs();
    sol->x[k] = x.segment(layout.x_offset[k], nx);
    sol->u[k] = x.segment(layout.u_offset[k], nu);
    sol->y_g[k] = y.segment(layout.g_row[k], s.num_constraints());
    for (int i = 0; i < nx; ++i) {
      const int row = layout.bx_row[k][i];
      sol->y_bx[k][i] = row >= 0 ? y[row] : 0.0;
    }
    for (int i = 0; i < nu; ++i) {
      const int row = layout.bu_row[k][i];
      sol->y_bu[k][i] = row >= 0 ? y[row] : 0.0;
    }
    if (k + 1 < stages) sol->pi[k] = y.segment(layout.dynamics_row[k], s.num_next_states());
  }
  if (ocp.fix_initial_state) sol->y_bx[0] = y.segment(layout.x0_row, ocp.stages[0].num_states());
}

}  // namespace quadmpc::qp
