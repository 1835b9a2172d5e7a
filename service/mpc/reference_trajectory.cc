#include "service/mpc/reference_trajectory.h"

#include "service/mpc/srb_dynamics.h"

namespace quadmpc::mpc {

void GenerateReference(const Vector12d& x0, const MotionCommand& command, double dt, int N,
                       TrajectoryMatrix* x_ref) {
  if (x_ref->rows() != N) x_ref->resize(N, kNumStates);
  const Eigen::Vector3d v_heading(command.vx, command.vy, 0.0);
  const bool blend = command.blend_accel > 0.0;
  const double max_step = command.blend_accel * dt;
  double yaw = x0[kOrientation + 2];
  Eigen::Vector3d p(x0[kPosition], x0[kPosition + 1], command.body_height);
  Eigen::Vector3d u(x0[kLinearVelocity], x0[kLinearVelocity + 1], 0.0);  // blended velocity
  for (int i = 0; i < N; ++i) {
    const Eigen::Vector3d target = YawRotation(yaw) * v_heading;
    if (blend) {
      Eigen::Vector3d step = target - u;
      const double norm = step.norm();
      if (norm > max_step) step *= max_step / norm;
      u += step;
    }
    p += dt * (blend ? u : target);
    yaw += command.yaw_rate * dt;
    auto row = x_ref->row(i);
    row.setZero();
    row[kOrientation + 2] = yaw;
    row.segment<3>(kPosition) = p.transpose();
    row[kAngularVelocity + 2] = command.yaw_rate;
    row.segment<3>(kLinearVelocity) = (blend ? u : YawRotation(yaw) * v_heading).transpose();
  }
}

}  // namespace quadmpc::mpc
