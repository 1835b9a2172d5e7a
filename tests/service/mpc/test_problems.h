// Test problems for the MPC tests: A1-like robot, gait schedules, randomised states, and
// an independent dense reference QP solver (primal-dual interior point on the plain
// KKT system) that every formulation can be checked against.
#pragma once

#include <random>
#include <string>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "service/mpc/mpc_problem.h"
#include "service/qp/dense_qp.h"
#include "service/qp/ocp_qp.h"
#include "service/qp/sparse_qp.h"

namespace quadmpc::mpc::testing {

enum class Gait { kStand, kTrot, kPace, kBound, kPronk };
std::string GaitName(Gait gait);

/// MIT Cheetah-style offset/duration schedule with period 10 steps, shifted by `phase`.
bool InStance(Gait gait, int step, int leg, int phase = 0);

/// An A1-like problem: mass 13 kg, composite inertia, feet under the hips on the ground
/// (the stance foot stays at its predicted position; swing legs follow the hip), the
/// reference from a command (vx, vy, yaw rate). `seed` > 0 randomises x0 around the
/// reference start (roll/pitch ±0.1, yaw, position, velocities ±0.3). Allocates.
MpcProblem MakeProblem(Gait gait, int N, unsigned seed = 0, double vx = 0.3, double vy = 0.0,
                       double yaw_rate = 0.2, int phase = 0);

/// Dense OSQP-form QP: min ½x'Hx + g'x s.t. l ≤ Ax ≤ u (l == u: equality, ±1e20: none).
struct DenseOsqpForm {
  Eigen::MatrixXd H;
  Eigen::VectorXd g;
  Eigen::MatrixXd A;
  Eigen::VectorXd l, u;
};
DenseOsqpForm FromDense(const qp::DenseQp& qp);    // bounds as identity rows
DenseOsqpForm FromSparse(const qp::SparseQp& qp);  // P upper triangle mirrored
/// OCP QP over z = [u_0, x_1, u_1, …, x_N] (x_0 fixed, substituted), read from the stages.
DenseOsqpForm FromOcp(const qp::OcpQp& qp);

struct ReferenceResult {
  bool converged = false;
  Eigen::VectorXd x;
  double objective = 0.0;
};
/// Primal-dual interior point on the dense KKT system, to ~1e-10. `equality_only` drops
/// every row with l != u (the relaxed problem). Slow; tests only.
ReferenceResult SolveReference(const DenseOsqpForm& qp, bool equality_only = false);

}  // namespace quadmpc::mpc::testing
