// A quasi-static force distribution: the stand-in for the MPC (until a ConvexMpc adapter
// is plugged in) and the controller's fallback when plans fail or go stale.
//
// From the first reference row (the state wanted one MPC step ahead) it forms a desired
// COM acceleration and angular acceleration by PD,
//   a = Kp (p_ref − p) + Kd (v_ref − v),   α = R_z [Kr (Θ_ref − Θ) + Kw R_zᵀ(ω_ref − ω)],
// (the reference pose taken back to the current time: p_ref − dt·v_ref, Θ_ref − dt·ω_ref),
// the wrench  F = m (a + g ẑ),  T = I_W α  (I_W = R_z I R_zᵀ), and distributes it over
// the stance legs of each row of the contact table by regularised least squares
//   min ‖A f − [F; T]‖²_S + λ‖f‖²,  A = [I … I; [r_1]× … [r_n]×],  r_j = foot_j − p,
// then clips each force to f_min ≤ f_z ≤ f_max and the friction pyramid. Fixed-size
// maths only: no allocation. Not an MPC (no horizon, no prediction).
#pragma once

#include "service/control/force_plan.h"

namespace quadmpc::control {

struct BalanceGains {
  Eigen::Vector3d kp_position{60, 60, 150};      ///< 1/s².
  Eigen::Vector3d kd_velocity{12, 12, 20};       ///< 1/s.
  Eigen::Vector3d kp_orientation{150, 150, 60};  ///< 1/s².
  Eigen::Vector3d kd_angular{20, 20, 12};        ///< 1/s.
  Eigen::Matrix<double, 6, 1> wrench_weight =
      (Eigen::Matrix<double, 6, 1>() << 1, 1, 1, 20, 20, 10).finished();
  double regularisation = 1e-4;  ///< λ.
};

class BalanceForceSolver final : public ForceSolver {
 public:
  explicit BalanceForceSolver(const BalanceGains& gains = {}) : gains_(gains) {}
  [[nodiscard]] ForceSolveInfo Solve(const mpc::MpcProblem& problem,
                                     mpc::TrajectoryMatrix* forces) override;
  std::string_view name() const override { return "balance"; }

 private:
  BalanceGains gains_;
};

}  // namespace quadmpc::control
