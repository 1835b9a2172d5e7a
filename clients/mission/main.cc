// quadmpc-mission FILE.yaml [--json FILE] [--csv FILE] [--out DIR]: runs a mission
// against whatever sim and service are on the domain, then writes the summary.
// Exit status: 0 completed without a fall, 1 the robot fell, 2 usage / file / DDS error,
// 3 no state / state stopped / never stood up, 130 interrupted.
#include <signal.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "clients/common/msg_names.h"
#include "clients/mission/mission_file.h"
#include "clients/mission/mission_runner.h"
#include "idl/dds/realtime.h"

namespace {

void OnSignal(int) { quadmpc::clients::RequestStop(); }

std::string SimArgs(const quadmpc::clients::Mission& mission) {
  std::string out = "--start-pose " + mission.start_pose;
  char buffer[160];
  for (const auto& push : mission.pushes) {
    std::snprintf(buffer, sizeof(buffer), " --push t=%g,fx=%g,fy=%g,fz=%g,duration=%g", push.t,
                  push.fx, push.fy, push.fz, push.duration);
    out += buffer;
  }
  return out;
}

/// The command line, parsed.
struct CommandLine {
  std::string file, json_path, csv_path, out_dir, progress = "auto", profile;
  int domain = -1;
  double duration = 0.0;
  bool check_only = false, print_sim_args = false;
  quadmpc::clients::RunnerOptions options;
  quadmpc::dds::RealTimeOptions scheduling;  ///< --rt-priority, --mlockall
};

/// Parses argv into *cl; returns the exit code when the program should stop (help, error).
std::optional<int> ParseCommandLine(int argc, char** argv, CommandLine* cl) {
  CLI::App app{
      "quadmpc-mission: publishes a mission's GaitCommands on sim time, records the run "
      "(CSV) and writes its summary (JSON).\nExit: 0 ok, 1 the robot fell, 2 usage/file/DDS "
      "error, 3 no state, state stopped or never stood up, 130 interrupted."};
  quadmpc::clients::RunnerOptions& options = cl->options;
  app.add_option("FILE", cl->file, "mission file (YAML; format in README.md)")->required();
  app.add_option("--json", cl->json_path, "write the summary JSON here");
  app.add_option("--csv", cl->csv_path, "write the CSV log here (one row per RobotState)");
  app.add_option("--out", cl->out_dir, "directory for summary.json and log.csv (created)");
  app.add_option("--duration", cl->duration, "override the mission's duration (s of sim time)")
      ->check(CLI::PositiveNumber);
  app.add_option("--domain", cl->domain, "DDS domain id 0..232 (default $QUADMPC_DOMAIN or 0)")
      ->check(CLI::Range(0, 232));
  app.add_option("--profile", cl->profile,
                 "DDS profile: loopback|default|FILE.xml (default $QUADMPC_PROFILE or default)");
  app.add_option("--progress", cl->progress, "progress output: auto|line|json|none (json: stdout)")
      ->check(CLI::IsMember({"auto", "line", "json", "none"}));
  app.add_option("--wait", options.first_state_timeout,
                 "s to wait for the first RobotState (default 60)")
      ->check(CLI::PositiveNumber);
  app.add_option("--state-timeout", options.state_timeout,
                 "abort when RobotState stops for this many s mid-run (default 10)")
      ->check(CLI::PositiveNumber);
  app.add_option("--settling", options.metrics.settling_time,
                 "s after each command change left out of the RMS errors (default 1)")
      ->check(CLI::NonNegativeNumber);
  quadmpc::dds::RealTimeOptions& scheduling = cl->scheduling;
  // The runner writes its summary in one burst at the end, without blocking (killed by
  // SIGXCPU at the loops' 0.5 s under load).
  scheduling.runaway_cpu_s = 5.0;
  app.add_option("--rt-priority", scheduling.priority,
                 "SCHED_FIFO priority 1-99 for the recorder's threads, below the sim's and the "
                 "service's (0 = off): a loaded machine then does not starve it")
      ->check(CLI::Range(0, 99));
  app.add_flag("--mlockall", scheduling.lock_memory, "lock the recorder's memory (mlockall)");
  app.add_flag("--check", cl->check_only, "only parse and check the file, print it resolved");
  app.add_flag("--print-sim-args", cl->print_sim_args,
               "print the quadmpc-sim flags for the mission's start pose and pushes, then exit");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) { return app.exit(e) == 0 ? 0 : 2; }
  return std::nullopt;
}

/// --check: the mission resolved, a line per command.
void PrintMission(const std::string& file, const quadmpc::clients::Mission& mission) {
  using namespace quadmpc::clients;
  std::printf("%s: %s, start_pose %s, duration %g s, %zu commands, %zu pushes\n", file.c_str(),
              mission.name.c_str(), mission.start_pose.c_str(), mission.duration,
              mission.commands.size(), mission.pushes.size());
  for (const auto& c : mission.commands) {
    std::printf(
        "  line %3d  t %7.2f  %-10s %-6s vx %5.2f vy %5.2f yaw_rate %5.2f height %.3f "
        "step_height %.3f gait_period %.3f\n",
        c.line, c.t, ToString(c.mode), ToString(c.gait), c.vx, c.vy, c.yaw_rate, c.height,
        c.step_height, c.gait_period);
  }
}

/// The runner's DDS, output and progress options from the command line; false (after
/// saying why) when they cannot be met.
bool CompleteRunnerOptions(CommandLine* cl) {
  using quadmpc::clients::RunnerOptions;
  RunnerOptions& options = cl->options;
  try {
    options.dds = quadmpc::dds::DdsOptions::FromEnvironment("mission");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "quadmpc-mission: %s\n", e.what());
    return false;
  }
  if (cl->domain >= 0) options.dds.domain = cl->domain;
  if (!cl->profile.empty()) options.dds.profile = cl->profile;
  if (!cl->out_dir.empty()) {
    std::error_code ec;
    std::filesystem::create_directories(cl->out_dir, ec);
    if (ec) {
      std::fprintf(stderr, "quadmpc-mission: cannot create --out %s: %s\n", cl->out_dir.c_str(),
                   ec.message().c_str());
      return false;
    }
    if (cl->json_path.empty()) cl->json_path = cl->out_dir + "/summary.json";
    if (cl->csv_path.empty()) cl->csv_path = cl->out_dir + "/log.csv";
  }
  options.csv_path = cl->csv_path;
  if (cl->progress == "auto") cl->progress = isatty(STDERR_FILENO) ? "line" : "none";
  options.progress = cl->progress == "line"   ? RunnerOptions::Progress::kLine
                     : cl->progress == "json" ? RunnerOptions::Progress::kJson
                                              : RunnerOptions::Progress::kNone;
  return true;
}

/// Prints the run's last line and returns the exit status for its outcome.
int Finish(const quadmpc::clients::Mission& mission, const quadmpc::clients::RunnerOptions& options,
           const std::string& json_path, quadmpc::clients::RunOutcome outcome,
           const nlohmann::json& summary) {
  using namespace quadmpc::clients;
  const bool fell = summary.value("fell", false);
  std::fprintf(stderr,
               "[mission] %s: %s after %.2f s of sim time; fell: %s; distance %.2f m; "
               "missed commands %u%s%s\n",
               mission.name.c_str(), ToString(outcome), summary.value("duration_s", 0.0),
               fell ? ("yes (" + summary.value("fall_reason", std::string()) + ")").c_str() : "no",
               summary.value("distance_m", 0.0), summary.value("missed_commands", 0u),
               json_path.empty() ? "" : "; summary: ", json_path.c_str());
  switch (outcome) {
    case RunOutcome::kCompleted:
      break;
    case RunOutcome::kNoState:
      std::fprintf(stderr,
                   "quadmpc-mission: no RobotState on domain %d (profile %s) within %g s: "
                   "is quadmpc-sim running there?\n",
                   options.dds.domain, options.dds.profile.c_str(), options.first_state_timeout);
      return 3;
    case RunOutcome::kStateStopped:
      std::fprintf(stderr, "quadmpc-mission: RobotState stopped for %g s at sim time %.2f s\n",
                   options.state_timeout, summary.value("duration_s", 0.0));
      return fell ? 1 : 3;
    case RunOutcome::kInterrupted:
      return fell ? 1 : 130;
  }
  if (fell) return 1;
  if (summary.value("stand_up_failed", false)) {
    std::fprintf(stderr, "quadmpc-mission: stand was commanded but the robot never stood up\n");
    return 3;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace quadmpc::clients;
  CommandLine cl;
  if (const std::optional<int> code = ParseCommandLine(argc, argv, &cl)) return *code;
  Mission mission;
  try {
    mission = LoadMission(cl.file);
  } catch (const MissionError& e) {
    std::fprintf(stderr, "quadmpc-mission: %s\n", e.what());
    return 2;
  }
  if (cl.duration > 0.0) mission.duration = cl.duration;
  if (cl.print_sim_args) {
    std::printf("%s\n", SimArgs(mission).c_str());
    return 0;
  }
  if (cl.check_only) {
    PrintMission(cl.file, mission);
    return 0;
  }
  if (!CompleteRunnerOptions(&cl)) return 2;

  struct sigaction action {};
  action.sa_handler = OnSignal;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
  // Before the participant exists, so that the middleware's threads inherit it.
  for (const std::string& failure : quadmpc::dds::ApplyRealTime(cl.scheduling)) {
    std::fprintf(stderr, "quadmpc-mission: %s\n", failure.c_str());
  }
  if (cl.scheduling.any()) {
    std::fprintf(stderr, "quadmpc-mission: %s\n", quadmpc::dds::DescribeRealTime().c_str());
  }
  nlohmann::json summary;
  RunOutcome outcome;
  try {
    outcome = RunMission(mission, cl.options, &summary);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "quadmpc-mission: %s\n", e.what());
    return 2;
  }
  summary["mission_file"] = cl.file;
  const std::string text = summary.dump(2) + "\n";
  if (!cl.json_path.empty()) {
    std::ofstream out(cl.json_path);
    out << text;
    if (!out) {
      std::fprintf(stderr, "quadmpc-mission: cannot write --json %s\n", cl.json_path.c_str());
      return 2;
    }
  } else if (cl.options.progress != RunnerOptions::Progress::kJson) {
    std::fputs(text.c_str(), stdout);
  }

  return Finish(mission, cl.options, cl.json_path, outcome, summary);
}
