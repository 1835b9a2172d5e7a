// Discrete single-rigid-body dynamics of one MPC step (DESIGN.md §1, Di Carlo et al. 2018):
//
//   x_{i+1} = A_i x_i + B_i u_i + b,   forward Euler with step dt,
//   A_i = I + dt·E_i,  E_i[Θ, ω] = R_z(ψ_i)ᵀ,  E_i[p, v] = I (all other blocks 0),
//   B_i[ω, leg j] = dt · I_w⁻¹ [r_ij]×,  B_i[v, leg j] = dt/m · I,  other rows 0,
//   I_w = R_z(ψ_i) I_B R_z(ψ_i)ᵀ,  r_ij = foot_j(i) − c_i,  b = [0…0, −g·dt] (v_z row).
//
// ψ_i and c_i are the yaw and COM at the start of step i (see mpc_problem.h). A_i and B_i
// are kept in this factored form; the formulations exploit the structure (A_i x costs
// 12 multiply-adds, not 144). Everything here is allocation-free.
#pragma once

#include <array>

#include <Eigen/Core>

#include "service/mpc/mpc_problem.h"

namespace quadmpc::mpc {

struct StepDynamics {
  double dt = 0.0;
  double dt_over_mass = 0.0;                            ///< Input gain of the v rows.
  double gravity_dt = 0.0;                              ///< g·dt, subtracted from v_z each step.
  Eigen::Matrix3d R_yaw = Eigen::Matrix3d::Identity();  ///< R_z(ψ_i) (body→world yaw).
  std::array<Eigen::Matrix3d, kNumLegs> B_omega;        ///< dt · I_w⁻¹ [r_ij]× per leg.

  /// y = A_i x.
  Vector12d ApplyA(const Vector12d& x) const {
    Vector12d y = x;
    y.segment<3>(kOrientation).noalias() += dt * R_yaw.transpose() * x.segment<3>(kAngularVelocity);
    y.segment<3>(kPosition) += dt * x.segment<3>(kLinearVelocity);
    return y;
  }
  /// In place K ← A_iᵀ K for a 12×c block (c columns).
  void ApplyATransposeInPlace(
      Eigen::Ref<Eigen::Matrix<double, kNumStates, Eigen::Dynamic>> K) const {
    K.middleRows<3>(kAngularVelocity).noalias() += dt * R_yaw * K.middleRows<3>(kOrientation);
    K.middleRows<3>(kLinearVelocity) += dt * K.middleRows<3>(kPosition);
  }
  /// y = A_i x + B_i u + b for all four legs' forces u (12).
  Vector12d Step(const Vector12d& x, const Vector12d& u) const;

  /// Dense A_i (for tests, the OCP QP and exporters).
  Matrix12d DenseA() const;
  /// Dense 12×3 block of B_i for one leg.
  Eigen::Matrix<double, kNumStates, 3> DenseBLeg(int leg) const;
  /// Affine term b (12).
  Vector12d AffineTerm() const {
    Vector12d b = Vector12d::Zero();
    b[kLinearVelocity + 2] = -gravity_dt;
    return b;
  }
};

/// The cross-product matrix [r]×, [r]× v = r × v.
inline Eigen::Matrix3d CrossMatrix(const Eigen::Vector3d& r) {
  Eigen::Matrix3d m;
  m << 0, -r.z(), r.y(), r.z(), 0, -r.x(), -r.y(), r.x(), 0;
  return m;
}

/// R_z(ψ).
Eigen::Matrix3d YawRotation(double yaw);

/// Yaw ψ_i and COM c_i at the start of step i: x0 for i = 0, x_ref row i-1 otherwise.
double StepYaw(const MpcProblem& problem, int i);
Eigen::Vector3d StepCom(const MpcProblem& problem, int i);

/// Fills `dynamics` for step i (0 ≤ i < N) of a valid problem. Allocation-free.
void ComputeStepDynamics(const MpcProblem& problem, int i, StepDynamics* dynamics);

/// Rolls x_{i+1} = A_i x_i + B_i u_i + b forward from x0 with the N×12 forces `u`
/// (all legs, world), writing the N×12 states x_1..x_N into `x`. Allocation-free when
/// `x` already has N rows.
void RollOut(const MpcProblem& problem, const TrajectoryMatrix& u, TrajectoryMatrix* x);

/// The MPC cost J of mpc_problem.h for the states x_1..x_N (N×12) and forces (N×12);
/// swing-leg forces are not weighted (they must be zero anyway). Allocation-free.
double MpcCost(const MpcProblem& problem, const TrajectoryMatrix& x, const TrajectoryMatrix& u);

}  // namespace quadmpc::mpc
