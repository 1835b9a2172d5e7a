#include "bridge/node/bridge_options.h"

#include <CLI/CLI.hpp>

#include <cstdio>

#include "robot/a1_low_level.h"

namespace quadmpc::bridge {

SafetySettings BridgeOptions::Safety(const model::RobotDescription& robot) const {
  SafetySettings settings = SafetySettings::FromRobot(robot);
  settings.staleness_timeout = staleness_timeout;
  settings.soft_start_time = soft_start_time;
  settings.quick_resume_within = quick_resume_within;
  settings.damping_kd = damping_kd;
  return settings;
}

int ParseBridgeCommandLine(int argc, char** argv, BridgeOptions* o) {
  try {
    o->dds = dds::DdsOptions::FromEnvironment("bridge");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "quadmpc-bridge: %s\n", e.what());
    return 2;
  }
  o->robot_address = robot::a1::kRobotAddress;
  o->robot_port = robot::a1::kRobotPort;
  o->local_port = robot::a1::kLocalPort;
  CLI::App app{
      "quadmpc-bridge: SensorState/JointCommand over DDS <-> a robot's low-level interface, "
      "with a safety layer before the motors"};
  app.add_option("--robot-interface", o->robot_interface,
                 "a1-udp (legged_sdk 3.3 low-level UDP) or unitree-dds (rt/lowstate, rt/lowcmd)")
      ->check(CLI::IsMember({"a1-udp", "unitree-dds"}))
      ->capture_default_str();
  app.add_option("--robot-domain", o->robot_domain, "unitree-dds: the robot's DDS domain")
      ->check(CLI::Range(0, dds::kMaxDomainId))
      ->capture_default_str();
  app.add_option("--network-interface", o->network_interface,
                 "unitree-dds: IPv4 address of the robot's network to bind (\"any\": all)");
  app.add_option("--robot-address", o->robot_address, "robot's IPv4 address")
      ->capture_default_str();
  app.add_option("--robot-port", o->robot_port, "robot's UDP port")
      ->check(CLI::Range(1, 65535))
      ->capture_default_str();
  app.add_option("--local-address", o->local_address, "IPv4 address to bind")
      ->capture_default_str();
  app.add_option("--local-port", o->local_port, "local UDP port")
      ->check(CLI::Range(0, 65535))
      ->capture_default_str();
  app.add_option("--staleness-timeout", o->staleness_timeout,
                 "s without a JointCommand before damping (the robot's watchdog: 0.02)")
      ->capture_default_str();
  app.add_option("--soft-start", o->soft_start_time,
                 "s over which gains ramp in when control begins")
      ->capture_default_str();
  app.add_option("--quick-resume", o->quick_resume_within,
                 "s: commands back within this long after a stale trip resume without a soft "
                 "start (0 = always soft)")
      ->capture_default_str();
  app.add_option("--damping-kd", o->damping_kd, "kd of the damping command, N·m·s/rad")
      ->capture_default_str();
  app.add_flag("--dry-run", o->dry_run,
               "decode, check and log; only the passive (motors off) command reaches the robot");
  app.add_option("--rate", o->rate, "control rate, Hz (a command at least every 1.25 periods)")
      ->check(CLI::Range(50.0, 2000.0))
      ->capture_default_str();
  app.add_option("--duration", o->duration, "wall s to run; 0 = until SIGINT")
      ->capture_default_str();
  app.add_option("--status-period", o->status_period, "s between BridgeStatus messages")
      ->check(CLI::Range(0.01, 10.0))
      ->capture_default_str();
  app.add_option("--print-period", o->print_period, "s between console status lines; 0 = off")
      ->capture_default_str();
  app.add_option("--model", o->model_file, "robot URDF (joint limits)")->capture_default_str();
  app.add_option("--rt-priority", o->scheduling.priority, "SCHED_FIFO priority 1-99 (0 = off)")
      ->check(CLI::Range(0, 99));
  app.add_flag("--mlockall", o->scheduling.lock_memory, "lock the bridge's memory");
  app.add_option("--cpu", o->scheduling.cpu, "run on this CPU only; -1 = any")
      ->check(CLI::Range(-1, 1023));
  app.add_option("--domain", o->dds.domain, "DDS domain id (env QUADMPC_DOMAIN)")
      ->check(CLI::Range(0, dds::kMaxDomainId));
  app.add_option("--profile", o->dds.profile, "DDS profile (env QUADMPC_PROFILE)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) { return app.exit(e) == 0 ? 0 : 2; }
  return -1;
}

}  // namespace quadmpc::bridge
