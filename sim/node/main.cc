// quadmpc-sim: the Simbody A1 as a DDS participant. `quadmpc-sim --help` lists the flags.
// Exit: 0 done, 2 a bad command line, config file or URDF, 1 any later failure.
#include <signal.h>

#include <atomic>
#include <cstdio>
#include <exception>
#include <string>

#include "idl/dds/realtime.h"
#include "service/model/robot_description.h"
#include "sim/node/sim_config.h"
#include "sim/node/sim_node.h"

namespace {
std::atomic<bool> g_stop{false};
void OnSignal(int) { g_stop.store(true); }
}  // namespace

int main(int argc, char** argv) {
  quadmpc::sim::SimConfig config;
  const int parsed = quadmpc::sim::ParseCommandLine(argc, argv, &config);
  if (parsed >= 0) return parsed;
  // A URDF the shared loader refuses is a configuration error (exit 2, as a bad flag),
  // reported with the service's message for the same file.
  try {
    quadmpc::model::RobotDescription::FromUrdfFile(config.plant.urdf_path);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "quadmpc-sim: %s\n", e.what());
    return 2;
  }

  struct sigaction action {};
  action.sa_handler = OnSignal;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);

  // Before the participant exists, so that the middleware's threads inherit it.
  for (const std::string& failure : quadmpc::dds::ApplyRealTime(config.scheduling)) {
    std::fprintf(stderr, "quadmpc-sim: %s\n", failure.c_str());
  }
  try {
    const quadmpc::sim::Platform& platform = config.plant.platform;
    char platform_text[96] = "";
    if (platform.enabled()) {
      std::snprintf(platform_text, sizeof platform_text,
                    ", platform x [%.3f, %.3f] m height %.3f m", platform.x_min, platform.x_max,
                    platform.height);
    }
    std::printf(
        "quadmpc-sim: %s, %s start, %.0f Hz, step %.6f s, friction %.2f, watchdog %.3f s, "
        "%zu push(es)%s, robot interface %s, domain %d, profile %s, urdf %s; %s\n",
        std::string(quadmpc::sim::ToString(config.mode)).c_str(),
        std::string(quadmpc::sim::ToString(config.start_pose)).c_str(), config.rate,
        config.plant.step_size, config.plant.friction_coefficient,
        config.plant_settings().watchdog_timeout, config.plant.pushes.size(), platform_text,
        std::string(quadmpc::sim::ToString(config.robot_interface)).c_str(), config.dds.domain,
        config.dds.profile.c_str(), config.plant.urdf_path.c_str(),
        quadmpc::dds::DescribeRealTime().c_str());
    std::printf("quadmpc-sim: sensors %s\n", config.sensors.Describe().c_str());
    std::fflush(stdout);
    quadmpc::sim::SimNode node(config);
    const quadmpc::sim::SimSummary s = node.Run(g_stop);
    std::printf(
        "quadmpc-sim summary: session %08x, sim %.3f s in %.3f s wall (rtf %.2f), states %llu "
        "(write failures %llu), commands %llu (accepted %llu, rejected %llu, stale %llu), "
        "missed %llu (states resent %llu), watchdog trips %llu, overruns %llu, slips %llu "
        "(%.3f s), answer latency p50 %.3f p99 %.3f max %.3f ms, sensor states %llu%s\n",
        s.sim_session, s.sim_time, s.wall_time, s.real_time_factor(),
        static_cast<unsigned long long>(s.states_published),
        static_cast<unsigned long long>(s.write_failures),
        static_cast<unsigned long long>(s.commands_received),
        static_cast<unsigned long long>(s.plant.commands_accepted),
        static_cast<unsigned long long>(s.plant.commands_rejected),
        static_cast<unsigned long long>(s.stale_commands),
        static_cast<unsigned long long>(s.missed_commands),
        static_cast<unsigned long long>(s.states_resent),
        static_cast<unsigned long long>(s.plant.watchdog_trips),
        static_cast<unsigned long long>(s.overruns), static_cast<unsigned long long>(s.slips),
        s.slipped_time, s.answer_latency_p50 * 1e3, s.answer_latency_p99 * 1e3,
        s.answer_latency_max * 1e3, static_cast<unsigned long long>(s.sensor_states_published),
        s.stopped_by_signal ? " (stopped by signal)" : "");
    if (!s.robot_port.empty()) std::printf("quadmpc-sim robot port: %s\n", s.robot_port.c_str());
    std::fflush(stdout);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "quadmpc-sim: %s\n", e.what());
    return 1;
  }
  return 0;
}
