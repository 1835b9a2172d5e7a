// Reference trajectory over the MPC horizon from an operator command (DESIGN.md §3):
// velocities in the heading frame (world rotated by the current yaw), yaw rate about
// world z, body height above the ground plane.
//
// Row i of the N×12 result is the reference for x_{i+1} (t = (i+1)·dt):
//   roll = pitch = 0,  yaw_{i+1} = yaw_i + yaw_rate·dt  (yaw_0 = current yaw),
//   v_{i+1} = R_z(yaw_{i+1}) [vx, vy, 0],   ω = [0, 0, yaw_rate],
//   xy_{i+1} = xy_i + dt·R_z(yaw_i)[vx, vy]  (xy_0 = current position), z = body_height.
// With `blend_accel` a > 0 the xy velocity starts from the current one instead and moves
// towards the command by at most a·dt per step (|Δv| bounded), and the positions follow it:
//   u_i = u_{i-1} + clamp_{a·dt}(R_z(yaw_i)[vx, vy] − u_{i-1}),  u_{-1} = v_xy(x0),
//   xy_{i+1} = xy_i + dt·u_i,  v_{i+1} = u_i.
// After a push that is a path the robot can take: the command's path from the current
// position asks, over a long horizon, to undo the whole drift at once.
// Allocation-free when x_ref already has N rows.
#pragma once

#include "service/mpc/mpc_problem.h"

namespace quadmpc::mpc {

struct MotionCommand {
  double vx = 0.0;           ///< Forward velocity in the heading frame (m/s).
  double vy = 0.0;           ///< Leftward velocity in the heading frame (m/s).
  double yaw_rate = 0.0;     ///< About world z (rad/s).
  double body_height = 0.3;  ///< Trunk height above ground (m).
  /// a: rate at which the reference velocity moves from the current velocity to the
  /// command, m/s², >= 0; 0 = the command from the first step.
  double blend_accel = 0.0;
};

/// Writes the N×12 reference starting from the current state x0.
void GenerateReference(const Vector12d& x0, const MotionCommand& command, double dt, int N,
                       TrajectoryMatrix* x_ref);

}  // namespace quadmpc::mpc
