// The input of one MPC solve: the single-rigid-body model data, the horizon, the
// reference, the contact schedule and the weights (DESIGN.md §1).
//
// State x (12): [Θ = roll, pitch, yaw (rad, Z-Y-X); p = COM position (m, world);
//                ω = angular velocity (rad/s, world); v = COM velocity (m/s, world)].
// Input u_i (12): ground-reaction forces on the robot, [FR, FL, RR, RL] × (x, y, z), N,
// world frame. Steps i = 0..N-1 of length dt; x_{i+1} = A_i x_i + B_i u_i + b.
//
// Cost (the MPC cost, what `MpcSolution::cost` reports):
//   J = Σ_{i=1..N} (x_i − x_ref,i)ᵀ diag(state_weight) (x_i − x_ref,i)
//     + Σ_{i=0..N-1} Σ_{stance legs j} f_ijᵀ diag(force_weight) f_ij.
// Constraints for a stance leg: |f_x| ≤ μ f_z, |f_y| ≤ μ f_z, f_min ≤ f_z ≤ f_max;
// swing legs: f = 0.
//
// Row conventions (each matrix has N rows, row i belongs to step i):
//   x_ref row i          = reference for x_{i+1} (the state at the END of step i);
//   contact row i        = legs in stance during step i (they carry u_i);
//   foot_positions row i = [FR xyz, FL xyz, RR xyz, RL xyz] (m, world) during step i.
// The model of step i uses the yaw ψ_i and COM c_i at the START of step i: the current
// state for i = 0, the reference x_ref row i-1 for i ≥ 1; lever arms r_j = foot_j − c_i.
//
// A plain aggregate: Resize() allocates, nothing else here does except Validate().
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

namespace quadmpc::mpc {

inline constexpr int kNumStates = 12;
inline constexpr int kNumLegs = 4;
inline constexpr int kForcesPerLeg = 3;
inline constexpr int kNumInputs = kNumLegs * kForcesPerLeg;  // 12, all legs
// Offsets of the state blocks in x.
inline constexpr int kOrientation = 0;      // roll, pitch, yaw
inline constexpr int kPosition = 3;         // p, world
inline constexpr int kAngularVelocity = 6;  // ω, world
inline constexpr int kLinearVelocity = 9;   // v, world

using Vector12d = Eigen::Matrix<double, kNumStates, 1>;
using Matrix12d = Eigen::Matrix<double, kNumStates, kNumStates>;
/// N×12 trajectory, row i = one state (or all four legs' forces / foot positions).
using TrajectoryMatrix = Eigen::Matrix<double, Eigen::Dynamic, 12, Eigen::RowMajor>;
/// N×4 contact table, true = stance.
using ContactTable = Eigen::Matrix<bool, Eigen::Dynamic, kNumLegs, Eigen::RowMajor>;

/// The cost and contact defaults quadmpc ships: MpcProblem starts from them and the
/// controller's settings (control::MpcSettings, deploy/config/a1.yaml) take them as theirs.
/// State weight: MIT Cheetah's convex-MPC weights with roll/pitch raised from 0.25 to 1 and
/// the v_z weight from 0.1 to 1: with forward Euler the last force reaches only v_N, and
/// MIT's pair (v_z 0.1, force 4e-5) makes a 13 kg robot at rest push 12 % more than m·g
/// in the first step at N = 10 (0.2 % with these).
inline Vector12d DefaultStateWeight() {
  return (Vector12d() << 1, 1, 10, 2, 2, 50, 0, 0, 0.3, 0.2, 0.2, 1.0).finished();
}
inline constexpr double kDefaultForceWeight = 1e-5;  ///< Per force component.
inline constexpr double kDefaultMu = 0.6;
inline constexpr double kDefaultFMin = 5.0;    ///< N.
inline constexpr double kDefaultFMax = 150.0;  ///< N.

struct MpcProblem {
  int horizon_steps = 10;  ///< N, number of steps, >= 1 (at most the ConvexMpc's horizon).
  double dt = 0.03;        ///< Step length (s), > 0.
  Vector12d x0 = Vector12d::Zero();  ///< Current state (see the layout above).
  TrajectoryMatrix x_ref;            ///< N×12 reference, row i for x_{i+1}.
  ContactTable contact;              ///< N×4 stance flags, row i for step i.
  TrajectoryMatrix foot_positions;   ///< N×12 predicted foot positions (m, world).
  double mass = 13.0;                ///< Robot mass (kg), > 0.
  Eigen::Matrix3d inertia =          ///< COM inertia in the body frame (kg·m²),
      Eigen::Vector3d(0.15, 0.37, 0.39).asDiagonal();  ///< symmetric positive definite.
  Vector12d state_weight = DefaultStateWeight();       ///< Diagonal state weight, >= 0.
  /// Diagonal force weight per stance leg (x, y, z), > 0 (keeps the condensed H definite).
  Eigen::Vector3d force_weight = Eigen::Vector3d::Constant(kDefaultForceWeight);
  double mu = kDefaultMu;       ///< Friction coefficient of the pyramid, > 0.
  double f_min = kDefaultFMin;  ///< Minimum normal force of a stance leg (N), > 0.
  double f_max = kDefaultFMax;  ///< Maximum normal force of a stance leg (N), > f_min.
  double gravity = 9.81;        ///< Gravitational acceleration (m/s²), >= 0, along −z.

  /// Sets horizon_steps = N and sizes x_ref, contact, foot_positions to N rows
  /// (allocates; contents zero / all stance).
  void Resize(int N);

  /// Foot position of `leg` (0..3) at step i.
  Eigen::Vector3d foot_position(int i, int leg) const {
    return foot_positions.row(i).segment<3>(3 * leg).transpose();
  }
  int num_stance(int i) const;

  /// One message per bad field (empty when valid), e.g. "mass must be > 0, got -1".
  /// Allocates (strings).
  std::vector<std::string> Validate() const;
};

/// Outcome of the allocation-free check ConvexMpc runs before building.
enum class ProblemCheck { kValid, kInvalid, kNonFinite };

/// kNonFinite if any number is NaN/Inf, kInvalid if any field is out of range or has the
/// wrong size (the messages come from Validate()), else kValid. Allocation-free.
ProblemCheck CheckProblem(const MpcProblem& problem);

}  // namespace quadmpc::mpc
