// The real quadmpc-mission against a fake robot (tests/clients/fake_robot.cc) over DDS on
// loopback: the fake follows commands exactly, so the summary is known in advance.
#include <cmath>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/clients/child_process.h"
#include "tests/support/test_domain.h"

namespace quadmpc {
namespace {

using testing::ChildProcess;
using testing::ReadFile;

const std::string kMissions = std::string(QUADMPC_SOURCE_DIR) + "/missions/";

struct MissionRun {
  int exit_code = -1;
  nlohmann::json summary;
  std::string output;
  std::string csv;
};

MissionRun RunMission(const std::string& mission, const std::vector<std::string>& fake_args,
                      const std::vector<std::string>& mission_args = {}) {
  const std::string dir = testing::MakeTempDir("mission");
  const std::string domain = std::to_string(testing::TestDomainId());
  std::vector<std::string> argv = {QUADMPC_MISSION_BIN, mission,    "--domain", domain,
                                   "--profile",         "loopback", "--out",    dir,
                                   "--progress",        "none"};
  argv.insert(argv.end(), mission_args.begin(), mission_args.end());
  MissionRun run;
  ChildProcess runner(argv, dir + "/mission.out");
  EXPECT_TRUE(runner.started());
  std::vector<std::string> fake = {QUADMPC_FAKE_ROBOT_BIN, domain};
  fake.insert(fake.end(), fake_args.begin(), fake_args.end());
  std::optional<ChildProcess> robot;
  if (!fake_args.empty() && fake_args[0] == "none") {
    // no robot at all
  } else {
    robot.emplace(fake, dir + "/fake.out");
    EXPECT_TRUE(robot->started());
  }
  const auto code = runner.Wait(std::chrono::seconds(90));
  EXPECT_TRUE(code.has_value()) << "quadmpc-mission did not finish within 90 s";
  run.exit_code = code.value_or(-1);
  run.output = ReadFile(dir + "/mission.out");
  const std::string json = ReadFile(dir + "/summary.json");
  if (!json.empty()) run.summary = nlohmann::json::parse(json, nullptr, false);
  run.csv = ReadFile(dir + "/log.csv");
  return run;
}

TEST(MissionLoopback, TrotForwardSummaryMatchesTheFakeRobot) {
  const MissionRun run = RunMission(kMissions + "test_trot_forward.yaml", {"--missed", "3"});
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const nlohmann::json& s = run.summary;
  ASSERT_TRUE(s.is_object()) << run.output;
  EXPECT_EQ(s["outcome"], "completed");
  EXPECT_FALSE(s["fell"].get<bool>());
  EXPECT_TRUE(s["stood_up"].get<bool>());
  // Under load the first states may pass before the runner has matched.
  EXPECT_GE(s["duration_s"].get<double>(), 15.0);
  EXPECT_LE(s["duration_s"].get<double>(), 16.0);
  // 0.5 m/s from t = 4 to t = 14 s: 5 m straight ahead. The fake runs 4x faster than
  // real time without lock-step, so a command that is delivered 100 ms late on a loaded
  // machine lands 0.4 s of sim time late: allow 0.4 m (the path length itself is checked
  // exactly in the metrics unit test).
  EXPECT_NEAR(s["distance_m"].get<double>(), 5.0, 0.4);
  EXPECT_NEAR(s["displacement_m"].get<double>(), s["distance_m"].get<double>(), 1e-6);
  EXPECT_LT(s["vx_rms_error"].get<double>(), 1e-6);
  EXPECT_LT(s["vy_rms_error"].get<double>(), 1e-6);
  EXPECT_LT(s["height_rms_error"].get<double>(), 1e-6);
  EXPECT_LT(s["max_roll_deg"].get<double>(), 1e-6);
  // Solve times cycle 1, 2, 3 ms in the fake's status.
  EXPECT_NEAR(s["mpc_solve_ms"]["p50"].get<double>(), 2.0, 1e-9);
  EXPECT_NEAR(s["mpc_solve_ms"]["max"].get<double>(), 3.0, 1e-9);
  EXPECT_GT(s["mpc_solve_ms"]["count"].get<int>(), 100);
  // Every state answered: latencies are positive and well below a second.
  const auto& latency = s["control_latency_ms"];
  EXPECT_GT(latency["count"].get<int>(), 4000);
  EXPECT_GE(latency["p50"].get<double>(), 0.0);
  EXPECT_LT(latency["p99"].get<double>(), 1000.0);
  EXPECT_EQ(s["missed_commands"].get<int>(), 3);
  EXPECT_TRUE(s["faults"].is_array());
  EXPECT_TRUE(s["faults"].empty());
  // The trot segment: mean forward velocity as commanded.
  bool found = false;
  for (const auto& segment : s["segments"]) {
    if (segment["cmd_vx"].get<double>() == 0.5) {
      found = true;
      EXPECT_NEAR(segment["mean_vx"].get<double>(), 0.5, 1e-6);
      EXPECT_EQ(segment["gait"], "trot");
    }
  }
  EXPECT_TRUE(found);
  // The fake's estimate is the state it answers (ground-truth mode): no error at all.
  const nlohmann::json& e = s["estimation"];
  EXPECT_EQ(e["source"], "ground_truth");
  EXPECT_GT(e["samples"].get<int>(), 300);  // a status every 15th state, once standing up
  for (const char* key : {"velocity_rms_error", "height_rms_error", "xy_drift_per_m",
                          "yaw_drift_deg", "contact_delay_ms"}) {
    EXPECT_EQ(e[key].get<double>(), 0.0) << key;
  }
  EXPECT_NEAR(e["distance_walked_m"].get<double>(), s["distance_m"].get<double>(), 0.05);
  EXPECT_GT(e["matched_touchdowns"].get<int>(), 40);  // 10 s of a 0.4 s trot, 4 legs
  EXPECT_EQ(e["matched_touchdowns"], e["true_touchdowns"]);
  EXPECT_EQ(e["false_contacts"].get<int>(), 0);
  EXPECT_EQ(e["missed_contacts"].get<int>(), 0);
  // The CSV: a header and a row per state (most of 8000), with latency filled in.
  ASSERT_FALSE(run.csv.empty());
  const std::string header = run.csv.substr(0, run.csv.find('\n'));
  for (const char* column :
       {"t,seq,x,y,z", "cmd_vx", "force_FR_z", "foothold_RL_y", "mpc_solve_ms", "latency_ms",
        "est_x", "est_vy", "contact_believed_RL", "estimator_health"}) {
    EXPECT_NE(header.find(column), std::string::npos) << column;
  }
  const auto rows = std::count(run.csv.begin(), run.csv.end(), '\n') - 1;
  EXPECT_GT(rows, 4000);
}

TEST(MissionLoopback, FallGivesExitStatusOne) {
  const MissionRun run = RunMission(kMissions + "test_trot_forward.yaml", {"--fall-at", "6"});
  EXPECT_EQ(run.exit_code, 1) << run.output;
  ASSERT_TRUE(run.summary.is_object()) << run.output;
  EXPECT_TRUE(run.summary["fell"].get<bool>());
  EXPECT_NEAR(run.summary["fell_at"].get<double>(), 6.0, 0.01);
  EXPECT_GT(run.summary["max_roll_deg"].get<double>(), 35.0);
  EXPECT_NE(run.output.find("fell: yes"), std::string::npos) << run.output;
}

TEST(MissionLoopback, NoStateIsReportedPlainly) {
  const MissionRun run = RunMission(kMissions + "test_stand_hold.yaml", {"none"}, {"--wait", "1"});
  EXPECT_EQ(run.exit_code, 3) << run.output;
  EXPECT_NE(run.output.find("no RobotState on domain"), std::string::npos) << run.output;
  EXPECT_EQ(run.summary["outcome"], "no_state");
}

TEST(MissionLoopback, BadFileNamesLineAndField) {
  const std::string dir = testing::MakeTempDir("badmission");
  const std::string file = dir + "/bad.yaml";
  std::ofstream(file) << "duration: 5\ncommands:\n  - {t: 0, mode: stand}\n  - {t: 1, vxx: 1}\n";
  ChildProcess runner({QUADMPC_MISSION_BIN, file}, dir + "/out");
  EXPECT_EQ(runner.Wait(std::chrono::seconds(10)), 2);
  const std::string output = ReadFile(dir + "/out");
  EXPECT_NE(output.find("bad.yaml:4: field 'vxx': unknown key"), std::string::npos) << output;
}

}  // namespace
}  // namespace quadmpc
