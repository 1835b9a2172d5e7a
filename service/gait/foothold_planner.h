// Foothold planner: where a swing foot should land, and the foot positions the MPC's
// B_i uses at each horizon step.
//
// For leg i touching down Δt from now, with nominal stance duration T_st:
//   p_hip   = p_WB + v_cmd·Δt + R_z(ψ + ψ̇_cmd·Δt) · r_i        (hip, yaw-rotated, at touchdown)
//   v_hip   = v_cmd + ψ̇_cmd ẑ × (R_z(ψ) r_i)                    (commanded hip velocity)
//   raibert = k_r · (T_st / 2) · v_hip                          (symmetric stance about the hip)
//   capture = k_c · √(h/g) · (v − v_cmd)                        (capture-point velocity feedback)
//   turn    = k_t · (h/g) · (v × ψ̇_cmd ẑ)                       (centripetal term)
//   p_F     = p_hip + clamp_r(raibert + capture + turn),  z = ground height
// r_i: the nominal foot position under hip i in the body frame (xy used); v, v_cmd in
// the world frame; h the body height; clamp_r limits the horizontal offset from the hip
// to `max_offset` (reach). All positions world frame, m.
//
// No allocation; const methods are thread-safe.
#pragma once

#include <array>

#include <Eigen/Core>

#include "service/gait/gait_pattern.h"
#include "service/gait/gait_scheduler.h"

namespace quadmpc::gait {

/// N×12 foot positions, row k = [FR xyz, FL xyz, RR xyz, RL xyz] (the same type as
/// mpc::TrajectoryMatrix).
using FootholdMatrix = Eigen::Matrix<double, Eigen::Dynamic, 3 * kNumLegs, Eigen::RowMajor>;

struct FootholdSettings {
  /// r_i: nominal foot positions under the hips, body frame, m (xy used). Defaults: A1
  /// hips (±0.1805, ±0.047) plus the 0.0838 m thigh offset sideways.
  std::array<Eigen::Vector3d, kNumLegs> nominal_foot_B{
      Eigen::Vector3d(0.1805, -0.1308, 0.0), Eigen::Vector3d(0.1805, 0.1308, 0.0),
      Eigen::Vector3d(-0.1805, -0.1308, 0.0), Eigen::Vector3d(-0.1805, 0.1308, 0.0)};
  double raibert_gain = 1.0;        ///< k_r, >= 0.
  double capture_point_gain = 1.0;  ///< k_c, >= 0.
  double centripetal_gain = 0.5;    ///< k_t, >= 0.
  double max_offset = 0.25;         ///< Horizontal reach from the hip, m, > 0.
  double gravity = 9.81;            ///< g, m/s², > 0.
};

/// What the planner needs to know about the body and the command.
struct FootholdInput {
  Eigen::Vector3d p_WB = Eigen::Vector3d::Zero();     ///< Body position, world, m.
  double yaw = 0.0;                                   ///< Body yaw ψ, rad.
  Eigen::Vector3d v_WB_W = Eigen::Vector3d::Zero();   ///< Measured velocity v, world, m/s.
  Eigen::Vector2d v_cmd_W = Eigen::Vector2d::Zero();  ///< Commanded velocity, world xy, m/s.
  double yaw_rate_cmd = 0.0;                          ///< ψ̇_cmd, rad/s.
  double height = 0.28;                               ///< Body height h above ground, m.
  double ground_z = 0.0;                              ///< Ground height under the feet, m.
};

class FootholdPlanner {
 public:
  explicit FootholdPlanner(const FootholdSettings& settings) : settings_(settings) {}

  /// Foothold (world, m) of leg `leg` touching down `time_to_touchdown` s from now
  /// (>= 0), followed by a stance of `stance_duration` s.
  Eigen::Vector3d Plan(int leg, double time_to_touchdown, double stance_duration,
                       const FootholdInput& in) const;

  /// Foot positions for each horizon step: row k, columns 3i..3i+2 = leg i's foot (world).
  /// Legs in their current stance (stance_index 0) use `current_foot_W[i]`; a later
  /// stance uses Plan() for its touchdown; swing steps hold the next foothold (the MPC
  /// gives them no force). `out` must have >= schedule.steps rows.
  void PredictFootholds(const HorizonSchedule& schedule,
                        const std::array<Eigen::Vector3d, kNumLegs>& current_foot_W,
                        const FootholdInput& in, FootholdMatrix* out) const;

  const FootholdSettings& settings() const { return settings_; }

 private:
  FootholdSettings settings_;
};

}  // namespace quadmpc::gait
