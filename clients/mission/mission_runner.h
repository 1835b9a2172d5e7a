// The mission runner's DDS side: publishes a mission's GaitCommands on sim time (taken
// from RobotState.stamp), records what it receives (RobotState, FootForces,
// ControllerStatus, JointCommand latency) to CSV, and feeds MissionMetrics and, with the
// controller's state estimate, EstimationMetrics.
//
// Control latency: the sim writing RobotState seq k -> the service writing the
// JointCommand with state_seq k, from the middleware's source timestamps (the machine's
// wall clock), so this process's own lag does not enter it. Every state is recorded with
// the answer to it (clients/mission/state_records.h).
// Single-threaded: Run() blocks until the mission's duration of sim time has passed,
// the state stream stops, or RequestStop() (async-signal-safe) is called.
#pragma once

#include <atomic>
#include <cstdio>
#include <string>

#include <nlohmann/json.hpp>

#include "clients/mission/estimation_metrics.h"
#include "clients/mission/mission_file.h"
#include "clients/mission/mission_metrics.h"
#include "idl/dds/options.h"

namespace quadmpc::clients {

struct RunnerOptions {
  dds::DdsOptions dds;                ///< Domain and profile.
  std::string csv_path;               ///< CSV log; empty = none.
  double first_state_timeout = 60.0;  ///< s of wall time to wait for the first RobotState.
  double state_timeout = 10.0;        ///< s of wall time without RobotState mid-run: abort.
  enum class Progress { kNone, kLine, kJson } progress = Progress::kNone;
  MetricsSettings metrics;        ///< Thresholds of the summary.
  EstimationSettings estimation;  ///< Windows of the `estimation` summary.
};

/// How a run ended.
enum class RunOutcome {
  kCompleted,     ///< The mission's duration of sim time passed.
  kNoState,       ///< No RobotState arrived within first_state_timeout.
  kStateStopped,  ///< RobotState stopped mid-run for state_timeout.
  kInterrupted,   ///< RequestStop() (SIGINT/SIGTERM).
};
const char* ToString(RunOutcome outcome);

/// Runs a mission; returns the outcome and fills *summary (the JSON of issue 6 plus
/// run information). Throws std::runtime_error when DDS or the CSV cannot be set up.
RunOutcome RunMission(const Mission& mission, const RunnerOptions& options,
                      nlohmann::json* summary);

/// Makes a running RunMission() return soon (kInterrupted). Async-signal-safe.
void RequestStop();

}  // namespace quadmpc::clients
