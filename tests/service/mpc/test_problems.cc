#include "tests/service/mpc/test_problems.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <Eigen/LU>

#include "service/mpc/reference_trajectory.h"
#include "service/mpc/srb_dynamics.h"

namespace quadmpc::mpc::testing {
namespace {

constexpr double kInf = 1e20;

struct Schedule {
  int offset[kNumLegs];
  int duration;
};

Schedule ScheduleOf(Gait gait) {
  switch (gait) {
    case Gait::kStand:
      return {{0, 0, 0, 0}, 10};
    case Gait::kTrot:
      return {{0, 5, 5, 0}, 5};
    case Gait::kPace:
      return {{5, 0, 5, 0}, 5};
    case Gait::kBound:
      return {{5, 5, 0, 0}, 4};
    case Gait::kPronk:
      return {{0, 0, 0, 0}, 4};
  }
  return {{0, 0, 0, 0}, 10};
}

}  // namespace

std::string GaitName(Gait gait) {
  switch (gait) {
    case Gait::kStand:
      return "stand";
    case Gait::kTrot:
      return "trot";
    case Gait::kPace:
      return "pace";
    case Gait::kBound:
      return "bound";
    case Gait::kPronk:
      return "pronk";
  }
  return "?";
}

bool InStance(Gait gait, int step, int leg, int phase) {
  const Schedule s = ScheduleOf(gait);
  const int t = ((step + phase - s.offset[leg]) % 10 + 10) % 10;
  return t < s.duration;
}

MpcProblem MakeProblem(Gait gait, int N, unsigned seed, double vx, double vy, double yaw_rate,
                       int phase) {
  MpcProblem p;
  p.Resize(N);
  p.dt = 0.03;
  p.mass = 13.0;
  p.inertia << 0.15, 0.002, -0.01, 0.002, 0.37, 0.001, -0.01, 0.001, 0.39;
  p.mu = 0.6;
  p.f_min = 1.0;
  p.f_max = 150.0;
  MotionCommand command{vx, vy, yaw_rate, 0.3};
  Vector12d x0 = Vector12d::Zero();
  x0[kOrientation + 2] = 0.1;
  x0[kPosition + 2] = 0.3;
  x0.segment<3>(kLinearVelocity) = YawRotation(0.1) * Eigen::Vector3d(vx, vy, 0.0);
  x0[kAngularVelocity + 2] = yaw_rate;
  if (seed > 0) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    x0[0] += 0.1 * u(rng);
    x0[1] += 0.1 * u(rng);
    x0[2] += 0.5 * u(rng);
    for (int k = 3; k < 6; ++k) x0[k] += 0.05 * u(rng);
    for (int k = 6; k < 12; ++k) x0[k] += 0.3 * u(rng);
  }
  p.x0 = x0;
  GenerateReference(x0, command, p.dt, N, &p.x_ref);
  const Eigen::Vector3d hips[kNumLegs] = {
      {0.18, -0.13, 0.0}, {0.18, 0.13, 0.0}, {-0.18, -0.13, 0.0}, {-0.18, 0.13, 0.0}};
  Eigen::Vector3d last[kNumLegs];
  for (int i = 0; i < N; ++i) {
    const Eigen::Vector3d com = StepCom(p, i);
    const Eigen::Matrix3d R = YawRotation(StepYaw(p, i));
    for (int leg = 0; leg < kNumLegs; ++leg) {
      const bool stance = InStance(gait, i, leg, phase);
      p.contact(i, leg) = stance;
      const bool continuing = i > 0 && stance && p.contact(i - 1, leg);
      if (!continuing) {
        Eigen::Vector3d foot = com + R * hips[leg];
        foot.head<2>() += 0.5 * 5 * p.dt * p.x_ref.row(i).segment<2>(kLinearVelocity).transpose();
        foot.z() = 0.0;
        last[leg] = foot;
      }
      p.foot_positions.row(i).segment<3>(3 * leg) = last[leg].transpose();
    }
  }
  return p;
}

DenseOsqpForm FromDense(const qp::DenseQp& qp) {
  const int n = qp.num_variables(), m = qp.num_constraints();
  DenseOsqpForm d;
  d.H = qp.H;
  d.g = qp.g;
  d.A.setZero(m + n, n);
  d.A.topRows(m) = qp.A;
  d.A.bottomRows(n).setIdentity();
  d.l.resize(m + n);
  d.u.resize(m + n);
  d.l << qp.lbA, qp.lb;
  d.u << qp.ubA, qp.ub;
  return d;
}

DenseOsqpForm FromSparse(const qp::SparseQp& qp) {
  DenseOsqpForm d;
  Eigen::MatrixXd P = Eigen::MatrixXd(qp.P);
  d.H = P + P.transpose();
  d.H.diagonal() = P.diagonal();
  d.g = qp.q;
  d.A = Eigen::MatrixXd(qp.A);
  d.l = qp.l;
  d.u = qp.u;
  return d;
}

DenseOsqpForm FromOcp(const qp::OcpQp& qp) {
  const int N = qp.horizon();
  // Variable offsets: u_0 first, then x_k, u_k for k = 1..N.
  std::vector<int> xo(N + 1, -1), uo(N + 1, 0);
  int n = 0;
  for (int k = 0; k <= N; ++k) {
    if (k > 0) {
      xo[k] = n;
      n += qp.stages[k].num_states();
    }
    uo[k] = n;
    n += qp.stages[k].num_inputs();
  }
  std::vector<Eigen::RowVectorXd> rows;
  std::vector<double> lo, hi;
  auto add_row = [&](const Eigen::RowVectorXd& r, double l, double u) {
    rows.push_back(r);
    lo.push_back(l);
    hi.push_back(u);
  };
  DenseOsqpForm d;
  d.H.setZero(n, n);
  d.g.setZero(n);
  for (int k = 0; k <= N; ++k) {
    const qp::OcpStage& s = qp.stages[k];
    const int nx = s.num_states(), nu = s.num_inputs();
    d.H.block(uo[k], uo[k], nu, nu) += s.R;
    d.g.segment(uo[k], nu) += s.r;
    if (k > 0) {
      d.H.block(xo[k], xo[k], nx, nx) += s.Q;
      d.H.block(uo[k], xo[k], nu, nx) += s.S;
      d.H.block(xo[k], uo[k], nx, nu) += s.S.transpose();
      d.g.segment(xo[k], nx) += s.q;
    } else {
      d.g.segment(uo[0], nu) += s.S * qp.x0;
    }
    for (int r = 0; r < s.num_constraints(); ++r) {
      Eigen::RowVectorXd row = Eigen::RowVectorXd::Zero(n);
      double shift = 0.0;
      if (k > 0)
        row.segment(xo[k], nx) = s.C.row(r);
      else
        shift = s.C.row(r).dot(qp.x0);
      row.segment(uo[k], nu) = s.D.row(r);
      add_row(row, s.lg[r] - shift, s.ug[r] - shift);
    }
    for (int j = 0; j < nu; ++j) {
      Eigen::RowVectorXd row = Eigen::RowVectorXd::Zero(n);
      row[uo[k] + j] = 1.0;
      add_row(row, s.lbu[j], s.ubu[j]);
    }
    if (k > 0) {
      for (int j = 0; j < nx; ++j) {
        Eigen::RowVectorXd row = Eigen::RowVectorXd::Zero(n);
        row[xo[k] + j] = 1.0;
        add_row(row, s.lbx[j], s.ubx[j]);
      }
    }
    if (k < N) {
      for (int r = 0; r < s.num_next_states(); ++r) {
        Eigen::RowVectorXd row = Eigen::RowVectorXd::Zero(n);
        row[xo[k + 1] + r] = 1.0;
        row.segment(uo[k], nu) = -s.B.row(r);
        double rhs = s.b[r];
        if (k > 0)
          row.segment(xo[k], nx) = -s.A.row(r);
        else
          rhs += s.A.row(r).dot(qp.x0);
        add_row(row, rhs, rhs);
      }
    }
  }
  d.A.resize(static_cast<int>(rows.size()), n);
  for (size_t r = 0; r < rows.size(); ++r) d.A.row(r) = rows[r];
  d.l = Eigen::Map<Eigen::VectorXd>(lo.data(), lo.size());
  d.u = Eigen::Map<Eigen::VectorXd>(hi.data(), hi.size());
  return d;
}

ReferenceResult SolveReference(const DenseOsqpForm& qp, bool equality_only) {
  const int n = static_cast<int>(qp.g.size());
  std::vector<int> eq, le, ge;
  for (int i = 0; i < qp.A.rows(); ++i) {
    if (qp.l[i] == qp.u[i]) {
      eq.push_back(i);
    } else if (!equality_only) {
      if (qp.u[i] < kInf) le.push_back(i);
      if (qp.l[i] > -kInf) ge.push_back(i);
    }
  }
  const int ne = static_cast<int>(eq.size());
  const int ni = static_cast<int>(le.size() + ge.size());
  Eigen::MatrixXd E(ne, n), C(ni, n);
  Eigen::VectorXd f(ne), dvec(ni);
  for (int k = 0; k < ne; ++k) {
    E.row(k) = qp.A.row(eq[k]);
    f[k] = qp.u[eq[k]];
  }
  int r = 0;
  for (int i : le) {
    C.row(r) = qp.A.row(i);
    dvec[r++] = qp.u[i];
  }
  for (int i : ge) {
    C.row(r) = -qp.A.row(i);
    dvec[r++] = -qp.l[i];
  }
  Eigen::VectorXd x = Eigen::VectorXd::Zero(n), y = Eigen::VectorXd::Zero(ne);
  Eigen::VectorXd s = Eigen::VectorXd::Ones(ni), z = Eigen::VectorXd::Ones(ni);
  ReferenceResult result;
  const double scale = 1.0 + qp.g.cwiseAbs().maxCoeff();
  for (int it = 0; it < 200; ++it) {
    const Eigen::VectorXd rd = qp.H * x + qp.g + E.transpose() * y + C.transpose() * z;
    const Eigen::VectorXd re = E * x - f;
    const Eigen::VectorXd ri = C * x + s - dvec;
    const double mu = ni > 0 ? s.dot(z) / ni : 0.0;
    double res = rd.size() ? rd.cwiseAbs().maxCoeff() / scale : 0.0;
    if (ne) res = std::max(res, re.cwiseAbs().maxCoeff());
    if (ni) res = std::max(res, ri.cwiseAbs().maxCoeff());
    if (res < 1e-11 && mu < 1e-12) {
      result.converged = true;
      break;
    }
    const Eigen::VectorXd D = z.cwiseQuotient(s);
    Eigen::MatrixXd K = Eigen::MatrixXd::Zero(n + ne, n + ne);
    K.topLeftCorner(n, n) = qp.H + C.transpose() * D.asDiagonal() * C;
    K.topRightCorner(n, ne) = E.transpose();
    K.bottomLeftCorner(ne, n) = E;
    const Eigen::PartialPivLU<Eigen::MatrixXd> lu(K);
    // comp = target of s∘z after the step (minus the current s∘z).
    auto direction = [&](const Eigen::VectorXd& comp, Eigen::VectorXd* dx, Eigen::VectorXd* dy,
                         Eigen::VectorXd* ds, Eigen::VectorXd* dz) {
      Eigen::VectorXd rhs(n + ne);
      rhs.head(n) = -rd - C.transpose() * (comp.cwiseQuotient(s) + D.cwiseProduct(ri));
      rhs.tail(ne) = -re;
      const Eigen::VectorXd sol = lu.solve(rhs);
      *dx = sol.head(n);
      *dy = sol.tail(ne);
      *ds = -ri - C * *dx;
      *dz = (comp - z.cwiseProduct(*ds)).cwiseQuotient(s);
    };
    auto max_step = [&](const Eigen::VectorXd& v, const Eigen::VectorXd& dv) {
      double a = 1.0;
      for (int k = 0; k < v.size(); ++k) {
        if (dv[k] < 0) a = std::min(a, -v[k] / dv[k]);
      }
      return a;
    };
    Eigen::VectorXd dx, dy, ds, dz;
    direction(-s.cwiseProduct(z), &dx, &dy, &ds, &dz);
    if (ni > 0) {
      const double a = std::min(max_step(s, ds), max_step(z, dz));
      const double mu_aff = (s + a * ds).dot(z + a * dz) / ni;
      const double sigma = std::pow(mu_aff / mu, 3);
      const Eigen::VectorXd comp =
          Eigen::VectorXd::Constant(ni, sigma * mu) - s.cwiseProduct(z) - ds.cwiseProduct(dz);
      direction(comp, &dx, &dy, &ds, &dz);
    }
    const double alpha =
        ni > 0 ? std::min(1.0, 0.995 * std::min(max_step(s, ds), max_step(z, dz))) : 1.0;
    x += alpha * dx;
    y += alpha * dy;
    s += alpha * ds;
    z += alpha * dz;
  }
  result.x = x;
  result.objective = 0.5 * x.dot(qp.H * x) + qp.g.dot(x);
  return result;
}

}  // namespace quadmpc::mpc::testing
