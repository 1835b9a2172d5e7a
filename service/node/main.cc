// quadmpc-service: the MPC locomotion controller as a Fast DDS participant.
//   quadmpc-service [--domain N] [--profile P] [--config FILE] [--model FILE]
//                   [--realtime] [--formulation NAME] [--solver NAME] [--stale-timeout S]
//                   [--rt-priority N] [--mlockall] [--cpu N]
// Exit: 0 stopped by a signal; 2 a bad command line, settings file or URDF (every
// message printed, each settings error with its file and line), checked before any DDS
// participant exists; 1 any later failure.
#include <csignal>
#include <cstdio>
#include <exception>
#include <string>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>

#include "service/node/service_node.h"

namespace {
std::atomic<bool> g_stop{false};
void OnSignal(int) { g_stop = true; }

constexpr int kExitConfigError = 2;

}  // namespace

int main(int argc, char** argv) {
  quadmpc::node::ServiceOptions options;
  CLI::App app{"quadmpc-service: MPC locomotion controller for the Unitree A1 over DDS"};
  try {
    options.dds = quadmpc::dds::DdsOptions::FromEnvironment("service");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "quadmpc-service: %s\n", e.what());
    return 2;
  }
  options.config_file = QUADMPC_SOURCE_DIR "/deploy/config/a1.yaml";
  options.model_file = QUADMPC_SOURCE_DIR "/models/a1.urdf";
  app.add_option("--domain", options.dds.domain, "DDS domain id (env QUADMPC_DOMAIN)")
      ->check(CLI::Range(0, quadmpc::dds::kMaxDomainId));
  app.add_option("--profile", options.dds.profile,
                 "DDS profile: loopback, default or an XML file (env QUADMPC_PROFILE)");
  app.add_option("--config", options.config_file, "controller settings (YAML)")
      ->capture_default_str();
  app.add_option("--model", options.model_file, "robot URDF")->capture_default_str();
  app.add_flag("--realtime", options.realtime,
               "solve the MPC on a worker thread (for a real-time sim or robot)");
  app.add_option(
      "--formulation", options.formulation,
      "MPC formulation: condensed, sparse_all_legs, sparse_stance (overrides the config)");
  app.add_option("--estimation", options.estimation_source,
                 "state source: sensors (SensorState + estimator) or ground_truth (RobotState); "
                 "overrides estimation.source")
      ->check(CLI::IsMember({"sensors", "ground_truth"}));
  app.add_option("--solver", options.solver,
                 "QP solver: dual_active_set, admm, riccati_ipm (overrides the config)");
  app.add_option(
      "--stale-timeout", options.stale_timeout_s,
      "wall seconds without RobotState before damping (default 0.25 real-time, 5 lock-step)");
  app.add_option(
         "--rt-priority", options.scheduling.priority,
         "SCHED_FIFO priority 1-99 for the service's threads, the MPC worker one lower (0 = off)")
      ->check(CLI::Range(0, 99));
  app.add_flag("--mlockall", options.scheduling.lock_memory,
               "lock the service's memory (mlockall)");
  app.add_option("--cpu", options.scheduling.cpu, "run on this CPU only (affinity); -1 = any")
      ->check(CLI::Range(-1, 1023));
  app.add_option("--report-period", options.report_period_s, "console status period, s (0 = off)")
      ->capture_default_str();
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) { return app.exit(e) == 0 ? 0 : kExitConfigError; }
  quadmpc::node::ServiceConfiguration config = quadmpc::node::LoadServiceConfiguration(options);
  if (!config.errors.empty()) {
    for (const std::string& e : config.errors) {
      std::fprintf(stderr, "quadmpc-service: %s\n", e.c_str());
    }
    return kExitConfigError;
  }

  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  // Before the participant exists, so that the middleware's threads inherit it.
  for (const std::string& failure : quadmpc::dds::ApplyRealTime(options.scheduling)) {
    std::fprintf(stderr, "quadmpc-service: %s\n", failure.c_str());
  }
  try {
    quadmpc::node::ServiceNode node(options, std::move(config.settings), std::move(*config.robot));
    return node.Run(g_stop);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "quadmpc-service: %s\n", e.what());
    return 1;
  }
}
