#include "service/mpc/reference_trajectory.h"

#include "service/mpc/srb_dynamics.h"

namespace quadmpc::mpc {

void GenerateReference(const Vector12d& x0, const MotionCommand& command, double dt, int N,
                       TrajectoryMatrix* x_ref) {
  if (x_ref->rows() != N) x_ref->resize(N, kNumStates);
  const Eigen::Vector3d v_heading(command.vx, command.vy, 0.0);
  double yaw = x0[kOrientation + 2];
  Eigen::Vector3d p(x0[kPosition], x0[kPosition + 1], command.body_height);
  for (int i = 0; i < N; ++i) {
    p += dt * YawRotation(yaw) * v_heading;
    yaw += command.yaw_rate * dt;
    auto row = x_ref->row(i);
    row.setZero();
    row[kOrientation + 2] = yaw;
    row.segment<3>(kPosition) = p.transpose();
    row[kAngularVelocity + 2] = command.yaw_rate;
    row.segment<3>(kLinearVelocity) = (YawRotation(yaw) * v_heading).transpose();
  }
}

}  // namespace quadmpc::mpc
