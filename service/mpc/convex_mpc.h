// ConvexMpc: the single-rigid-body convex MPC of DESIGN.md §1 — build the QP of one
// MpcProblem in the chosen formulation, solve it with the chosen solver, return the
// first step's foot forces, the force plan and the predicted trajectory.
//
//   MpcSettings settings;  settings.horizon_steps = 20;  settings.dt = 0.03;
//   ConvexMpc mpc;
//   mpc.Setup(settings);                                  // allocates; throws on bad settings
//   MpcProblem problem = mpc.MakeProblem();  …fill…       // see mpc_problem.h
//   const MpcStatus status = mpc.Solve(problem);
//   if (IsSolved(status)) apply(mpc.solution().forces);  // else fall back (DESIGN.md §6)
//
// The formulation × solver pair is a QpBackend (qp_backend.h; the pairs in
// qp_backend_registry.h, the settings in mpc_settings.h). ConvexMpc validates the
// settings and the problem, picks the backend, and checks what it returns: finite, and
// first-step forces within the constraints whatever the solver claims.
//
// Frames and units: as mpc_problem.h (world frame, N, m, rad). Forces are the
// ground-reaction forces acting on the robot.
//
// Allocation: Setup() sizes everything for settings.horizon_steps. Solve() does not
// allocate once each problem size has been met, except with the sparse stance + Riccati
// IPM backend in a walking gait (stance_riccati_ipm.h says why); the controller's
// StepWithMpc tests prove it per backend.
// Not thread-safe. Failure never yields NaN: solution() is zeroed and the status says why.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "service/mpc/mpc_problem.h"
#include "service/mpc/mpc_settings.h"
#include "service/mpc/qp_backend.h"
#include "service/qp/qp_types.h"

namespace quadmpc::mpc {

enum class MpcStatus : std::uint8_t {
  kSolved,            ///< QP solved; forces usable.
  kSolvedInaccurate,  ///< QP solved to a looser tolerance; forces usable.
  kInvalidProblem,    ///< MpcProblem failed validation (see Validate()) or N > horizon.
  kNonFiniteInput,    ///< MpcProblem holds NaN/Inf; nothing built.
  kSolverFailed,      ///< The QP solver failed (info.qp_status says how), or claimed success
                      ///< with first-step forces that break the constraints; forces zero.
  kNotSetUp,          ///< Solve() before Setup().
};
std::string_view ToString(MpcStatus status);
constexpr bool IsSolved(MpcStatus s) {
  return s == MpcStatus::kSolved || s == MpcStatus::kSolvedInaccurate;
}

struct MpcInfo {
  MpcStatus status = MpcStatus::kNotSetUp;
  qp::SolveStatus qp_status = qp::SolveStatus::kInvalidInput;  ///< The solver's own status.
  int horizon_steps = 0;                                       ///< N of the problem.
  int num_variables = 0;                                       ///< QP variables.
  int num_constraints = 0;    ///< QP rows (dense: rows of A, bounds not counted; sparse:
                              ///< rows of A; OCP: dynamics + general rows).
  int iterations = 0;         ///< QP solver iterations.
  double build_time_s = 0.0;  ///< Building the QP (steady clock).
  double solve_time_s = 0.0;  ///< The QP solve (steady clock).
  double cost = 0.0;          ///< MPC cost J (mpc_problem.h) of the solution, constants included.
};

struct MpcSolution {
  /// First step's forces, row = leg (FR, FL, RR, RL), columns x, y, z (N, world); zeros
  /// for swing legs.
  Eigen::Matrix<double, kNumLegs, 3, Eigen::RowMajor> forces =
      Eigen::Matrix<double, kNumLegs, 3, Eigen::RowMajor>::Zero();
  TrajectoryMatrix force_plan;        ///< N×12 forces u_0..u_{N-1} (zeros for swing).
  TrajectoryMatrix predicted_states;  ///< N×12 predicted x_1..x_N.
  MpcInfo info;
};

class ConvexMpc {
 public:
  ConvexMpc();
  ~ConvexMpc();
  ConvexMpc(ConvexMpc&&) noexcept;
  ConvexMpc& operator=(ConvexMpc&&) noexcept;

  /// Sizes formulation, solver and solution for settings.horizon_steps. Throws
  /// std::invalid_argument listing every message of settings.Validate().
  void Setup(const MpcSettings& settings);

  /// Builds and solves. Allocation-free after the first solve at the same sizes.
  [[nodiscard]] MpcStatus Solve(const MpcProblem& problem);

  const MpcSolution& solution() const { return solution_; }
  const MpcSettings& settings() const { return settings_; }
  bool is_set_up() const { return backend_ != nullptr; }
  /// The backend in use (name() says which pair); nullptr before Setup().
  const QpBackend* backend() const { return backend_.get(); }

  /// A problem sized for settings().horizon_steps with dt = settings().dt (allocates).
  MpcProblem MakeProblem() const;

  /// The QP the last Solve() built, in OSQP form (l ≤ Ax ≤ u, P upper triangle), whatever
  /// the formulation: for export to problem files and other solvers. Objective + `constant`
  /// = MPC cost. Allocates. Throws std::logic_error before the first build.
  qp::SparseQp BuiltQpInOsqpForm(double* constant = nullptr) const;
  /// Writes BuiltQpInOsqpForm() to `directory` as Matrix Market files (P, q, A, l, u; the
  /// format of service/qp/problem_io.h), plus `constant.txt` holding the constant term.
  /// Allocates and does I/O: not for the control loop. Throws std::logic_error before
  /// the first build, std::runtime_error on I/O errors.
  void ExportBuiltQp(const std::string& directory) const;
  /// The formulation-specific QP of the last build; nullptr for the other formulations.
  const qp::DenseQp* condensed_qp() const;
  const qp::SparseQp* sparse_qp() const;
  const qp::OcpQp* ocp_qp() const;

 private:
  MpcStatus Fail(MpcStatus status, qp::SolveStatus qp_status);
  bool FirstStepForcesFeasible(const MpcProblem& problem) const;
  MpcSettings settings_;
  MpcSolution solution_;
  std::unique_ptr<QpBackend> backend_;
};

}  // namespace quadmpc::mpc
