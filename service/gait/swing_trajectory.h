// Swing-foot trajectory in the world frame, from the liftoff position to the foothold.
//
// With s = (t − t_lo)/(t_td − t_lo) ∈ [0, 1]:
//  - horizontal: p_xy(s) = p0_xy + (p1_xy − p0_xy)·b(s), b(s) = 10s³ − 15s⁴ + 6s⁵
//    (minimum-jerk: zero velocity and acceleration at both ends);
//  - vertical: up from z0 to the apex z_a = max(z0, z1) + h with b(2s) for s ≤ ½; down
//    from z_a to z1 for s > ½ as a cubic Hermite with zero velocity at the apex and the
//    touchdown velocity −v_td at s = 1 (so the foot meets the ground moving, and a
//    contact sensor trips on time).
// Position and velocity are continuous in t (also at the apex). The foothold p1 may be
// moved during the swing (replanning): the path follows it smoothly, scaled by b(s).
// After s = 1 (late contact) the foot keeps reaching down from p1 at v_td, at most
// `max_reach_down` below p1.
//
// Pure functions of their arguments, no allocation, thread-safe.
#pragma once

#include <Eigen/Core>

namespace quadmpc::gait {

struct SwingSettings {
  double touchdown_velocity = 0.35;  ///< Downward foot speed at touchdown, m/s, >= 0.
  double max_reach_down = 0.08;      ///< How far a late foot reaches below its foothold, m, >= 0.
};

/// One swing, fixed at liftoff except the foothold.
struct SwingSpec {
  Eigen::Vector3d p0_W = Eigen::Vector3d::Zero();  ///< Foot at liftoff, world, m.
  Eigen::Vector3d p1_W = Eigen::Vector3d::Zero();  ///< Foothold, world, m.
  double liftoff_time = 0.0;                       ///< s.
  double touchdown_time = 0.0;                     ///< s, > liftoff_time.
  double apex_height = 0.08;                       ///< Above max(z0, z1), m, >= 0.
};

/// Foot position, velocity and acceleration (world frame) at time t.
struct SwingPoint {
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d v_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d a_W = Eigen::Vector3d::Zero();
};

/// Evaluates the swing at time t (clamped to the start before liftoff).
SwingPoint EvaluateSwing(const SwingSpec& swing, const SwingSettings& settings, double t);

}  // namespace quadmpc::gait
