#include "service/gait/foothold_planner.h"

#include <algorithm>
#include <cmath>

namespace quadmpc::gait {
namespace {
Eigen::Vector2d RotZ(double yaw, const Eigen::Vector2d& v) {
  const double c = std::cos(yaw), s = std::sin(yaw);
  return {c * v.x() - s * v.y(), s * v.x() + c * v.y()};
}
}  // namespace

Eigen::Vector3d FootholdPlanner::Plan(int leg, double time_to_touchdown, double stance_duration,
                                      const FootholdInput& in) const {
  const double dt = std::max(time_to_touchdown, 0.0);
  const Eigen::Vector2d r = settings_.nominal_foot_B[leg].head<2>();
  const double w = in.yaw_rate_cmd;

  const Eigen::Vector2d p_hip = in.p_WB.head<2>() + in.v_cmd_W * dt + RotZ(in.yaw + w * dt, r);
  const Eigen::Vector2d r_now = RotZ(in.yaw, r);
  const Eigen::Vector2d v_hip = in.v_cmd_W + w * Eigen::Vector2d(-r_now.y(), r_now.x());
  const double h = std::max(in.height, 0.0);
  const double g = settings_.gravity;
  const Eigen::Vector2d v = in.v_WB_W.head<2>();

  Eigen::Vector2d offset =
      settings_.raibert_gain * 0.5 * stance_duration * v_hip +
      settings_.capture_point_gain * std::sqrt(h / g) * (v - in.v_cmd_W) +
      settings_.centripetal_gain * (h / g) * w * Eigen::Vector2d(v.y(), -v.x());
  const double n = offset.norm();
  if (n > settings_.max_offset) offset *= settings_.max_offset / n;
  if (!offset.allFinite()) offset.setZero();
  return {p_hip.x() + offset.x(), p_hip.y() + offset.y(), in.ground_z};
}

void FootholdPlanner::PredictFootholds(const HorizonSchedule& schedule,
                                       const std::array<Eigen::Vector3d, kNumLegs>& current_foot_W,
                                       const FootholdInput& in, FootholdMatrix* out) const {
  const int steps = std::min<int>(schedule.steps, static_cast<int>(out->rows()));
  for (int i = 0; i < kNumLegs; ++i) {
    // Footholds of the predicted touchdowns, computed once each.
    std::array<Eigen::Vector3d, HorizonSchedule::kMaxTouchdowns> planned;
    const int n = schedule.num_touchdowns[i];
    for (int j = 0; j < n; ++j) {
      const auto& td = schedule.touchdowns[i][j];
      planned[j] = Plan(i, td.time - schedule.t0, td.stance_duration, in);
    }
    for (int k = 0; k < steps; ++k) {
      const int idx = schedule.stance_index(k, i);
      Eigen::Vector3d p;
      if (idx == 0) {
        p = current_foot_W[i];
      } else if (idx > 0) {
        p = planned[std::min(idx, n) - 1];
      } else {
        // Swing: the foothold it is heading for (the next touchdown after step k).
        int next = 0;
        for (int kk = k + 1; kk < steps; ++kk) {
          if (schedule.stance_index(kk, i) > 0) {
            next = schedule.stance_index(kk, i);
            break;
          }
        }
        p = next > 0 ? planned[std::min(next, n) - 1] : current_foot_W[i];
      }
      out->block<1, 3>(k, 3 * i) = p.transpose();
    }
  }
}

}  // namespace quadmpc::gait
