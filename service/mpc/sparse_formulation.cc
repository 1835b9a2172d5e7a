#include "service/mpc/sparse_formulation.h"

#include <stdexcept>
#include <string>

namespace quadmpc::mpc {
namespace {

constexpr int kRowsPerLeg = 5;
constexpr int kNonZerosPerLeg = 21;     // u columns: (4 + 2) + (4 + 2) + (4 + 5)
constexpr int kNonZerosPerState = 12;   // +I of x_{k}
constexpr int kNonZerosPerMinusA = 24;  // −A_k: Θ, p 1 each; ω 3 + 1; v 1 + 1

// Sizes a compressed column-major matrix for (rows, cols, nnz) without allocating when
// the shape is unchanged and nnz fits the reserved capacity.
void Shape(Eigen::SparseMatrix<double>* M, int rows, int cols, int nnz) {
  if (M->rows() != rows || M->cols() != cols) M->resize(rows, cols);
  M->resizeNonZeros(nnz);
}

}  // namespace

void SparseFormulation::Setup(int max_horizon, bool include_swing_legs) {
  if (max_horizon < 1) {
    throw std::invalid_argument("max_horizon must be >= 1, got " + std::to_string(max_horizon));
  }
  include_swing_legs_ = include_swing_legs;
  max_horizon_ = max_horizon;
  layout_.assign(max_horizon, StepLegs{});
  input_offset_.assign(max_horizon + 1, 0);
  steps_.assign(max_horizon, StepDynamics{});
  const int n = max_horizon * (kNumInputs + kNumStates);
  const int m = max_horizon * (kNumStates + kRowsPerLeg * kNumLegs);
  const int nnz_A =
      max_horizon * (kNumLegs * kNonZerosPerLeg + kNonZerosPerState + kNonZerosPerMinusA);
  qp_.A.resize(m, n);
  qp_.A.reserve(nnz_A);
  qp_.P.resize(n, n);
  qp_.P.reserve(n);
  qp_.q.setZero(n);
  qp_.l.setZero(m);
  qp_.u.setZero(m);
}

void SparseFormulation::Build(const MpcProblem& p) {
  const int N = p.horizon_steps;
  const int total_inputs = FillHorizonLayout(p, include_swing_legs_, &layout_);
  int total_legs = 0;
  for (int i = 0; i < N; ++i) {
    ComputeStepDynamics(p, i, &steps_[i]);
    total_legs += layout_[i].count;
    input_offset_[i + 1] = input_offset_[i] + layout_[i].num_inputs() + kNumStates;
  }
  const int n = total_inputs + N * kNumStates;
  const int m = N * kNumStates + kRowsPerLeg * total_legs;
  const int nnz_A =
      kNonZerosPerLeg * total_legs + N * kNonZerosPerState + (N - 1) * kNonZerosPerMinusA;
  Shape(&qp_.A, m, n, nnz_A);
  Shape(&qp_.P, n, n, n);
  if (qp_.q.size() != n) qp_.q.resize(n);
  if (qp_.l.size() != m) {
    qp_.l.resize(m);
    qp_.u.resize(m);
  }

  int* outer = qp_.A.outerIndexPtr();
  int* inner = qp_.A.innerIndexPtr();
  double* value = qp_.A.valuePtr();
  int nz = 0;
  int col = 0;
  auto push = [&](int row, double v) {
    inner[nz] = row;
    value[nz] = v;
    ++nz;
  };
  auto start_column = [&] { outer[col++] = nz; };
  double* P_value = qp_.P.valuePtr();
  int* P_inner = qp_.P.innerIndexPtr();
  int* P_outer = qp_.P.outerIndexPtr();
  auto cost_entry = [&](int j, double diagonal, double linear) {
    P_outer[j] = j;
    P_inner[j] = j;
    P_value[j] = diagonal;
    qp_.q[j] = linear;
  };

  constant_ = 0.0;
  int row_base = 0;  // first row of step i
  for (int i = 0; i < N; ++i) {
    const StepLegs& legs = layout_[i];
    const StepDynamics& d = steps_[i];
    const int leg_rows = row_base + kNumStates;
    const int next_base = leg_rows + kRowsPerLeg * legs.count;

    // Input columns u_i: −B_i in the dynamics rows of step i, then the leg rows.
    for (int a = 0; a < legs.count; ++a) {
      const Eigen::Matrix3d& Bw = d.B_omega[legs.leg[a]];
      const int r = leg_rows + kRowsPerLeg * a;
      for (int c = 0; c < 3; ++c) {
        cost_entry(col, 2.0 * p.force_weight[c], 0.0);
        start_column();
        for (int k = 0; k < 3; ++k) push(row_base + kAngularVelocity + k, -Bw(k, c));
        push(row_base + kLinearVelocity + c, -d.dt_over_mass);
        if (c == 0) {
          push(r + 0, 1.0);
          push(r + 1, 1.0);
        } else if (c == 1) {
          push(r + 2, 1.0);
          push(r + 3, 1.0);
        } else {
          push(r + 0, -p.mu);
          push(r + 1, p.mu);
          push(r + 2, -p.mu);
          push(r + 3, p.mu);
          push(r + 4, 1.0);
        }
      }
      auto lo = qp_.l.segment<kRowsPerLeg>(r);
      auto hi = qp_.u.segment<kRowsPerLeg>(r);
      if (legs.stance[a]) {
        lo << -qp::kInfinity, 0.0, -qp::kInfinity, 0.0, p.f_min;
        hi << 0.0, qp::kInfinity, 0.0, qp::kInfinity, p.f_max;
      } else {
        lo << 0.0, -qp::kInfinity, 0.0, -qp::kInfinity, 0.0;
        hi << 0.0, qp::kInfinity, 0.0, qp::kInfinity, 0.0;
      }
    }

    // Dynamics right-hand side of step i: b (+ A_0 x0 for i = 0).
    Vector12d rhs = d.AffineTerm();
    if (i == 0) rhs += d.ApplyA(p.x0);
    qp_.l.segment<kNumStates>(row_base) = rhs;
    qp_.u.segment<kNumStates>(row_base) = rhs;

    // State columns x_{i+1}: +I in step i's rows, −A_{i+1} in step i+1's rows.
    const bool has_next = i + 1 < N;
    const StepDynamics* dn = has_next ? &steps_[i + 1] : nullptr;
    for (int s = 0; s < kNumStates; ++s) {
      const double w = p.state_weight[s];
      const double ref = p.x_ref(i, s);
      cost_entry(col, 2.0 * w, -2.0 * w * ref);
      constant_ += w * ref * ref;
      start_column();
      push(row_base + s, 1.0);
      if (!has_next) continue;
      if (s >= kAngularVelocity && s < kAngularVelocity + 3) {
        for (int k = 0; k < 3; ++k) {
          push(next_base + kOrientation + k, -dn->dt * dn->R_yaw(s - kAngularVelocity, k));
        }
      } else if (s >= kLinearVelocity) {
        push(next_base + kPosition + (s - kLinearVelocity), -dn->dt);
      }
      push(next_base + s, -1.0);
    }
    row_base = next_base;
  }
  outer[col] = nz;
  P_outer[n] = n;
}

void SparseFormulation::ExtractSolution(const MpcProblem& problem,
                                        const Eigen::Ref<const Eigen::VectorXd>& z,
                                        TrajectoryMatrix* u, TrajectoryMatrix* x) const {
  const int N = problem.horizon_steps;
  if (u->rows() != N) u->resize(N, kNumInputs);
  if (x->rows() != N) x->resize(N, kNumStates);
  ScatterForces(
      layout_, N, [&](int i) { return z.segment(input_offset_[i], layout_[i].num_inputs()); }, u);
  for (int i = 0; i < N; ++i) x->row(i) = z.segment<kNumStates>(state_offset(i)).transpose();
}

}  // namespace quadmpc::mpc
