// quadmpc-bridge: our SensorState / JointCommand ⇄ a robot's low-level interface, with
// the safety layer before the motors (bridge/core/safety_layer.h). `--help` lists flags.
// Exit: 0 done, 2 a bad command line or URDF, 1 any later failure.
#include <signal.h>

#include <atomic>
#include <cstdio>
#include <exception>
#include <memory>
#include <string>
#include <utility>

#include "bridge/node/bridge_node.h"
#include "bridge/node/bridge_options.h"
#include "service/model/robot_description.h"

namespace {
std::atomic<bool> g_stop{false};
void OnSignal(int) { g_stop.store(true); }
}  // namespace

int main(int argc, char** argv) {
  quadmpc::bridge::BridgeOptions options;
  options.model_file = QUADMPC_SOURCE_DIR "/models/a1.urdf";
  const int parsed = quadmpc::bridge::ParseBridgeCommandLine(argc, argv, &options);
  if (parsed >= 0) return parsed;
  quadmpc::bridge::SafetySettings safety;
  try {
    safety = options.Safety(quadmpc::model::RobotDescription::FromUrdfFile(options.model_file));
    const std::vector<std::string> errors = safety.Validate();
    for (const std::string& e : errors) std::fprintf(stderr, "quadmpc-bridge: %s\n", e.c_str());
    if (!errors.empty()) return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "quadmpc-bridge: %s\n", e.what());
    return 2;
  }
  struct sigaction action {};
  action.sa_handler = OnSignal;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
  for (const std::string& failure : quadmpc::dds::ApplyRealTime(options.scheduling)) {
    std::fprintf(stderr, "quadmpc-bridge: %s\n", failure.c_str());
  }
  try {
    std::unique_ptr<quadmpc::bridge::RobotLink> link = quadmpc::bridge::MakeRobotLink(options);
    std::printf(
        "quadmpc-bridge: %s%s, staleness %.3f s, quick resume within %.2f s, soft start %.2f s, "
        "damping kd %.2f, domain %d, profile %s\n",
        link->Describe().c_str(), options.dry_run ? ", DRY RUN (motors off)" : "",
        safety.staleness_timeout, safety.quick_resume_within, safety.soft_start_time,
        safety.damping_kd, options.dds.domain, options.dds.profile.c_str());
    std::fflush(stdout);
    quadmpc::bridge::BridgeNode bridge(options, safety, std::move(link));
    const quadmpc::bridge::BridgeSummary s = bridge.Run(g_stop);
    std::printf(
        "quadmpc-bridge summary: states %llu, packets dropped %llu, commands %llu, sent %llu "
        "(damping %llu), stale trips %u, latency state received -> command sent p50 %.3f p99 %.3f "
        "ms\n",
        static_cast<unsigned long long>(s.states_received),
        static_cast<unsigned long long>(s.packets_dropped),
        static_cast<unsigned long long>(s.commands_received),
        static_cast<unsigned long long>(s.commands_sent),
        static_cast<unsigned long long>(s.damping_sent), s.stale_trips, s.latency_p50 * 1e3,
        s.latency_p99 * 1e3);
    std::fflush(stdout);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "quadmpc-bridge: %s\n", e.what());
    return 1;
  }
  return 0;
}
