// A mission: a YAML script of timed GaitCommands, plus what the simulator needs to know
// (start pose, pushes). The format (a command's left-out field keeps its previous value;
// the first command starts from mode passive, gait stand, zero velocity, and 0 = "the
// controller's default" for height, step_height and gait_period):
//
//   name: trot_forward              # optional, informative
//   start_pose: lying               # lying | standing (used by whoever starts the sim)
//   duration: 30.0                  # s of sim time
//   commands:                       # t strictly increasing, 0 <= t < duration
//     - {t: 0.0, mode: stand}
//     - {t: 3.0, mode: locomotion, gait: trot, height: 0.28, step_height: 0.08}
//     - {t: 4.0, vx: 0.5}
//   pushes:                         # force on the trunk, world frame, N, for duration s
//     - {t: 12.0, fx: 0, fy: 50, fz: 0, duration: 0.1}
//
// Command keys: t, mode, gait, vx, vy, yaw_rate (m/s, m/s, rad/s, heading frame),
// height, step_height (m), gait_period (s). A push's |force| is at most kMaxPushForce N
// and its duration at most kMaxPushDuration s (the simulator's bounds). Unknown or
// duplicate keys, wrong types, bad names, values out of bounds and out-of-order times are
// errors whose message starts with "FILE:LINE: field 'KEY': " (LINE >= 1).
#pragma once

#include <stdexcept>
#include <string>
#include <vector>

#include "idl/common.h"

namespace quadmpc::clients {

/// Bounds of a push, as quadmpc-sim's (sim/node/sim_config.h: kMaxPushForce,
/// kMaxPushDuration), so a mission never hands the sim a push it refuses.
inline constexpr double kMaxPushForce = 1000.0;   ///< N, |(fx, fy, fz)|
inline constexpr double kMaxPushDuration = 10.0;  ///< s

/// One command with every field resolved (carried over from the previous command).
struct MissionCommand {
  double t = 0.0;                      ///< s, sim time at which it is published.
  msg::Mode mode = msg::MODE_PASSIVE;  ///< What to do.
  msg::Gait gait = msg::GAIT_STAND;    ///< Gait used in locomotion.
  double vx = 0.0;                     ///< m/s, forward, heading frame.
  double vy = 0.0;                     ///< m/s, left, heading frame.
  double yaw_rate = 0.0;               ///< rad/s, about world z.
  double height = 0.0;                 ///< m, body height; 0 = controller default.
  double step_height = 0.0;            ///< m, swing apex; 0 = controller default.
  double gait_period = 0.0;            ///< s; 0 = the gait's default.
  int line = 0;                        ///< Line of the command in the file (1-based).
};

/// A push the simulator applies to the trunk.
struct MissionPush {
  double t = 0.0;         ///< s, sim time the push starts.
  double fx = 0.0;        ///< N, world frame.
  double fy = 0.0;        ///< N, world frame.
  double fz = 0.0;        ///< N, world frame.
  double duration = 0.1;  ///< s, > 0.
  int line = 0;           ///< Line in the file (1-based).
};

struct Mission {
  std::string name;                      ///< Informative; the file's stem when absent.
  std::string start_pose = "lying";      ///< "lying" or "standing".
  double duration = 0.0;                 ///< s of sim time, > 0.
  std::vector<MissionCommand> commands;  ///< Resolved, t strictly increasing, >= 1.
  std::vector<MissionPush> pushes;       ///< t non-decreasing.

  /// The command in effect at sim time t (the last with command.t <= t); nullptr before
  /// the first.
  const MissionCommand* CommandAt(double t) const;
};

/// A malformed mission file; what() names the file, line and field.
class MissionError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Parses mission YAML text; `source` names it in error messages. Throws MissionError.
Mission ParseMission(const std::string& text, const std::string& source);

/// Reads and parses a mission file. Throws MissionError (also when it cannot be read).
Mission LoadMission(const std::string& path);

}  // namespace quadmpc::clients
