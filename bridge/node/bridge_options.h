// Command line of quadmpc-bridge (`quadmpc-bridge --help`):
//
//   quadmpc-bridge --robot-interface a1-udp [--robot-address 192.168.123.10]
//       [--robot-port 8007] [--local-address 0.0.0.0] [--local-port 8080]
//   quadmpc-bridge --robot-interface unitree-dds [--robot-domain 0] [--network-interface IP]
//       [--staleness-timeout 0.02] [--soft-start 1.0] [--damping-kd 2.0] [--dry-run]
//       [--rate 500] [--duration S] [--domain N] [--profile NAME|FILE] [--model a1.urdf]
//
// Address and port defaults are the A1's wired network as legged_sdk v3.3 uses it
// (robot/a1_low_level.h kRobotAddress, kRobotPort, kLocalPort; udp.h of the SDK).
#pragma once

#include <string>

#include "bridge/core/safety_settings.h"
#include "idl/dds/options.h"
#include "idl/dds/realtime.h"

namespace quadmpc::bridge {

struct BridgeOptions {
  std::string robot_interface = "a1-udp";        ///< a1-udp or unitree-dds
  std::string robot_address = "192.168.123.10";  ///< the A1's low-level board
  int robot_port = 8007;                         ///< its low-level UDP port
  std::string local_address = "0.0.0.0";         ///< where we bind
  int local_port = 8080;                         ///< the SDK's local port
  int robot_domain = 0;                          ///< unitree-dds: the robot's DDS domain (Go2: 0)
  std::string
      network_interface;  ///< unitree-dds: IPv4 address(es) to bind, "any"; empty = the profile's
  double staleness_timeout = 0.020;  ///< s, SafetySettings::staleness_timeout
  double soft_start_time = 1.0;      ///< s, SafetySettings::soft_start_time
  double quick_resume_within = 0.25;  ///< s, SafetySettings::quick_resume_within
  double damping_kd = 2.0;           ///< N·m·s/rad, SafetySettings::damping_kd
  bool dry_run = false;              ///< send only the passive (motors off) command
  double rate = 500.0;               ///< Hz: a command at least every 1.25 / rate s
  double duration = 0.0;             ///< wall s to run; 0 = until SIGINT/SIGTERM
  double status_period = 0.1;        ///< s between BridgeStatus messages
  double print_period = 1.0;         ///< s between console status lines; 0 = off
  std::string model_file;            ///< robot URDF (joint limits)
  dds::RealTimeOptions scheduling;   ///< SCHED_FIFO, mlockall, CPU
  dds::DdsOptions dds;

  /// The URDF's limits with the three timing/damping fields above.
  SafetySettings Safety(const model::RobotDescription& robot) const;
};

/// Parses argv into *options. Returns −1 to go on, else the exit code (0 after --help,
/// 2 after an error, printed).
int ParseBridgeCommandLine(int argc, char** argv, BridgeOptions* options);

}  // namespace quadmpc::bridge
