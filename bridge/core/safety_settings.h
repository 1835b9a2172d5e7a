// Settings of the bridge's safety layer (bridge/core/safety_layer.h): the limits it clamps
// commands to and its timing. Limits default from the robot model: joint range, velocity
// and effort from the URDF (SafetySettings::FromRobot), gains from the A1 wire bounds.
#pragma once

#include <string>
#include <vector>

#include "bridge/core/joint_targets.h"
#include "service/model/robot_description.h"

namespace quadmpc::bridge {

struct SafetySettings {
  /// No JointCommand for this long → damping [s], in (0, 1]. 20 ms is what the robot's
  /// own watchdog does; an OS stall of the controller longer than that (60 ms were seen
  /// on a loaded machine) then damps a standing robot, so a loaded host may need more.
  double staleness_timeout = 0.020;
  /// Gains and feed-forward ramp linearly from damping to the command over this long
  /// when control begins (first command, after stale or after an e-stop) [s], in [0, 10].
  double soft_start_time = 1.0;
  /// Commands that come back within this long of the last one, after a stale trip, resume
  /// at once instead of ramping in again [s], in [0, 1]; 0 = always a soft start. A trot
  /// rides through a short damping gap, not a 1 s ramp from damping (which dropped it:
  /// with SCHED_FIFO the middleware still delivered a command 35–100 ms late now and then).
  /// 0.25 s: the service's own stale timeout in real time; longer is a controller that
  /// stopped, and control begins again softly.
  double quick_resume_within = 0.25;
  /// The damping command's kd (kp = 0, τ = 0, qd_des = 0) [N·m·s/rad], in [0, max_kd].
  double damping_kd = 2.0;
  /// Largest kp and kd passed on [N·m/rad, N·m·s/rad] (robot/a1_low_level.h CommandBounds).
  double max_kp = 500.0;
  double max_kd = 50.0;
  /// Per joint: q_des range [rad], |qd_des| [rad/s], |tau_ff| [N·m] (URDF limits).
  JointArray q_lower{}, q_upper{}, max_speed{}, max_torque{};

  /// The URDF's joint limits and the defaults above.
  static SafetySettings FromRobot(const model::RobotDescription& robot);
  /// One message per bad field ("staleness_timeout must be in (0, 1] s, got 0"); empty if valid.
  std::vector<std::string> Validate() const;
};

}  // namespace quadmpc::bridge
