// Configuration of the quadmpc-sim participant: YAML file and command-line flags.
//
//   quadmpc-sim [--config sim.yaml] [--rate 500] [--step 0.0005] [--mode lockstep|realtime]
//               [--start-pose standing|lying] [--friction 0.8] [--duration 10]
//               [--watchdog-timeout S] [--rt-priority N] [--mlockall] [--cpu N]
//               [--push t=5.0,fy=60,duration=0.1 ...] [--platform x_min=1,x_max=3,height=0.02]
//               [--domain N] [--profile NAME|FILE]
//               [--robot-interface dds|a1-udp|unitree-dds] [--a1-address 127.0.0.1] [--a1-port 8007]
//               [--unitree-domain N]
//               [--sensor-noise on|off] [--sensor-delay N] [--sensor-seed N]
//               [--gyro-noise-density X ... one flag per SensorSettings field]
//
// Flags override the YAML file, which overrides the defaults. The YAML keys are the flag
// names with '_' for '-' (see ApplyYamlFile); unknown keys are rejected.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "idl/dds/options.h"
#include "idl/dds/realtime.h"
#include "sim/plant/plant_settings.h"
#include "sim/plant/plant_types.h"
#include "sim/sensors/sensor_settings.h"

namespace quadmpc::sim {

enum class SteppingMode {
  kLockStep,  ///< publish a state, wait for the JointCommand answering it, then step
  kRealTime,  ///< step with the wall clock, holding the latest command
};
std::string_view ToString(SteppingMode mode);

/// Where the sim's sensors go and its motor commands come from (sim/node/robot_port.h).
enum class RobotInterface {
  kDds,    ///< SensorState out, JointCommand in, over DDS (the default)
  kA1Udp,  ///< the A1's legged_sdk 3.3 low-level UDP (a fake A1 for quadmpc-bridge); real time only
  kUnitreeDds,  ///< Unitree's rt/lowstate + rt/lowcmd (a fake Go2-class robot); real time only
};
std::string_view ToString(RobotInterface robot_interface);

/// The motor watchdog's default in real time [s of sim time]. Lock-step keeps the plant's
/// 0.05 s: there the clock stops while the sim waits for a command, so the watchdog sees
/// only missed periods. In real time the sim's clock runs on while the controller's
/// process is held up by the OS; 0.25 s lets the motors hold the last command through a
/// stall of tens of milliseconds, instead of going soft under a trotting robot, and still
/// damps a controller that has died within one trot period (0.36 s).
inline constexpr double kRealTimeWatchdogTimeout = 0.25;

struct SimConfig {
  /// The plant (urdf_path empty = ResolveUrdfPath("")). Its watchdog_timeout is replaced
  /// by `watchdog_timeout` when that is set, else by the real-time default in real time
  /// (see plant_settings()).
  PlantSettings plant;
  /// Pose at t = 0.
  StartPose start_pose = StartPose::kStanding;
  SteppingMode mode = SteppingMode::kLockStep;
  /// RobotState rate = control rate [Hz]; 1 / (rate step) must be an integer.
  double rate = 500.0;
  /// Sim time to run [s]; 0 runs until SIGINT/SIGTERM.
  double duration = 0.0;
  /// Lock-step: wall time to wait for the JointCommand answering a state [s], > 0. Long,
  /// like the service's lock-step stale timeout: a miss changes the run, and a loaded
  /// machine can hold the controller up for a second.
  double command_timeout = 5.0;
  /// Lock-step: wall time after which an unanswered state is published again (same seq,
  /// same content) [s], > 0. The controller answers a repeated state with its answer
  /// again, so a sample lost on the way (or written before discovery finished) costs
  /// this long, not command_timeout.
  double resend_period = 0.05;
  /// Stepping starts once this many state readers are matched, RobotState and SensorState
  /// readers counted together (the service reads SensorState in its default mode, a
  /// mission runner RobotState; a program reading both counts twice), so discovery time
  /// never changes a run. >= 1.
  int wait_readers = 1;
  /// Wall time between status lines [s]; 0 = none.
  double status_period = 1.0;
  /// Motor watchdog: no accepted command for this long (sim time) -> damping [s], > 0.
  /// Unset = 0.05 s in lock-step (PlantSettings' default), kRealTimeWatchdogTimeout in
  /// real time.
  std::optional<double> watchdog_timeout;
  /// Real-time scheduling of the process (SCHED_FIFO priority, mlockall, CPU), applied
  /// before the participant is created. Off by default.
  dds::RealTimeOptions scheduling;
  /// The sensor model behind SensorState (YAML keys sensor_noise, sensor_delay,
  /// sensor_seed and the other fields' names; flags the same with '-').
  SensorSettings sensors;
  /// DDS domain and profile.
  dds::DdsOptions dds;
  /// The controller's side of the robot: DDS SensorState/JointCommand, or a fake A1 on UDP
  /// (flags --robot-interface, --a1-address, --a1-port). RobotState stays on DDS always.
  RobotInterface robot_interface = RobotInterface::kDds;
  /// a1-udp: the address and port the fake A1 binds (a real A1: 192.168.123.10:8007);
  /// it answers whoever sends it LowCmds.
  std::string a1_address = "127.0.0.1";
  int a1_port = 8007;
  /// unitree-dds: the DDS domain of rt/lowstate and rt/lowcmd; -1 = the sim's own.
  int unitree_domain = -1;
  /// The YAML file applied (ApplyYamlFile) and the line of each key it set, so that
  /// Validate()'s messages can name them (WithSourceLine).
  std::string source;
  std::map<std::string, int> source_lines;

  /// The plant's settings with the watchdog timeout this mode uses.
  PlantSettings plant_settings() const;
  /// One message per bad field (plant settings included); empty if valid.
  std::vector<std::string> Validate() const;
  /// Physics steps per control period (valid configs only).
  int steps_per_period() const;
};

/// Bounds of a push (SimConfig::Validate): |force| in N (7 times the A1's weight; the
/// strongest test mission pushes 150 N) and duration in s. Mission files use the same.
inline constexpr double kMaxPushForce = 1000.0;
inline constexpr double kMaxPushDuration = 10.0;

/// Parses "t=5.0,fy=60,duration=0.1" (keys t, fx, fy, fz, duration; force in world frame,
/// N; duration defaults to 0.1 s). Throws std::invalid_argument naming the bad part.
Push ParsePush(std::string_view text);

/// Parses "x_min=1.0,x_max=3.0,height=0.02" (all three keys; world x, m). Throws
/// std::invalid_argument naming the bad part. Validation is PlantSettings::Validate()'s.
Platform ParsePlatform(std::string_view text);

/// Applies a YAML file onto `config`. Throws std::runtime_error "FILE:LINE: ..." naming
/// the key for unknown or duplicate keys and bad values, "FILE: ..." for an unreadable
/// file or a directory. Records the file and its keys' lines in config->source*.
void ApplyYamlFile(const std::string& path, SimConfig* config);

/// `error` (from Validate()) prefixed with "FILE:LINE: " when the field it names was set
/// by the YAML file (and not replaced by a flag); otherwise `error` itself.
std::string WithSourceLine(const SimConfig& config, const std::string& error);

/// The A1 URDF: `path` if nonempty, else $QUADMPC_URDF, else
/// <executable dir>/../share/quadmpc/models/a1.urdf, else the source tree's models/a1.urdf.
std::string ResolveUrdfPath(const std::string& path);

/// Parses the command line into *config (YAML first, then flags). Returns -1 to go on,
/// otherwise the exit code (0 after --help, 2 after an error, which it prints).
int ParseCommandLine(int argc, char** argv, SimConfig* config);

}  // namespace quadmpc::sim
