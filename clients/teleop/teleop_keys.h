// Keyboard teleop logic, without a terminal or DDS: the command the operator is building,
// what each key does to it, the `--send key=value` form, and the settings (steps, limits).
//
// Keys: w/s (or Up/Down) forward/back, a/d sidestep left/right, q/e (or Left/Right) turn
// left/right, space zero velocity, 0 gait stand, 1 trot, 2 walk, 3 pace, 4 bound, 5 pronk,
// 6 gallop, u stand up, j sit down, p passive, x damp, +/- body height, [ ] step height,
// b E-STOP (quadmpc/estop engaged: the service damps and latches), r release the e-stop
// (then press u to stand up), h help, Esc or Ctrl-C quit.
// A velocity key while standing switches to locomotion with the current gait; a gait key
// while standing or walking selects locomotion with that gait. In passive, sit or damp
// they only change the values (press u to stand up first).
#pragma once

#include <string>
#include <vector>

#include "idl/common.h"

namespace quadmpc::clients {

struct TeleopSettings {
  double vx_step = 0.1;               ///< m/s per w/s key press, > 0.
  double vy_step = 0.1;               ///< m/s per a/d key press, > 0.
  double yaw_rate_step = 0.2;         ///< rad/s per q/e key press, > 0.
  double vx_max = 2.0;                ///< m/s, |vx| limit, > 0.
  double vy_max = 0.8;                ///< m/s, |vy| limit, > 0.
  double yaw_rate_max = 2.5;          ///< rad/s, |yaw_rate| limit, > 0.
  double height_step = 0.01;          ///< m per +/- key press, > 0.
  double height_min = 0.18;           ///< m, body height range [min, max].
  double height_max = 0.32;           ///< m.
  double default_height = 0.28;       ///< m, where +/- start when the controller reported none.
  double step_height_step = 0.01;     ///< m per [ ] key press, > 0.
  double step_height_min = 0.02;      ///< m, swing apex range [min, max].
  double step_height_max = 0.15;      ///< m.
  double default_step_height = 0.08;  ///< m, where [ ] start when none was reported.

  /// One message per bad field ("vx_step must be > 0, got -1"); empty when valid.
  std::vector<std::string> Validate() const;
};

/// The command being built (the fields of GaitCommand the operator controls).
struct TeleopCommand {
  msg::Mode mode = msg::MODE_PASSIVE;
  msg::Gait gait = msg::GAIT_TROT;
  double vx = 0.0;           ///< m/s, heading frame.
  double vy = 0.0;           ///< m/s, heading frame, left +.
  double yaw_rate = 0.0;     ///< rad/s, counter-clockwise +.
  double body_height = 0.0;  ///< m; 0 = controller default.
  double step_height = 0.0;  ///< m; 0 = controller default.
  double gait_period = 0.0;  ///< s; 0 = the gait's default.

  bool operator==(const TeleopCommand& o) const;
  bool operator!=(const TeleopCommand& o) const { return !(*this == o); }
};

/// Key codes beyond bytes.
enum Key : int {
  kKeyEscape = 27,
  kKeyCtrlC = 3,
  kKeyUp = 1000,
  kKeyDown,
  kKeyRight,
  kKeyLeft,
};

enum class KeyEffect {
  kNone,          ///< Not a key of ours, or nothing changed.
  kChanged,       ///< The command changed: publish it.
  kHelp,          ///< Toggle the help text.
  kEStop,         ///< Engage the e-stop (publish EStop engaged).
  kEStopRelease,  ///< Clear the e-stop (publish EStop not engaged).
  kQuit,          ///< Leave.
};

/// What the controller last reported, used where the operator starts from "default".
struct ReportedHeights {
  double body_height = 0.0;  ///< m, 0 = unknown.
  double step_height = 0.0;  ///< m, 0 = unknown.
};

/// Applies one key to *command (velocities clamped to the limits, heights to their ranges).
KeyEffect ApplyKey(int key, const TeleopSettings& settings, const ReportedHeights& reported,
                   TeleopCommand* command);

/// Applies `key=value` words (mode, gait, vx, vy, yaw_rate, height, step_height,
/// gait_period) to *command. Returns one message per bad word (empty when all applied).
/// Values are not clamped here: the service clamps and reports.
std::vector<std::string> ApplyAssignments(const std::vector<std::string>& words,
                                          TeleopCommand* command);

/// "mode locomotion gait trot vx 0.40 vy 0.00 yaw_rate 0.00 height 0.28 step_height 0.08 ..."
std::string Describe(const TeleopCommand& command);

}  // namespace quadmpc::clients
