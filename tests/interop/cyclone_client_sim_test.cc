// The C client on Cyclone DDS against the real participants (Fast DDS), each in its own
// process on the loopback profile and a random domain:
//  - with quadmpc-sim and a silent controller (real time, the motors' watchdog damps the
//    joints): the client decodes the simulated robot (a unit quaternion, a trunk above
//    the ground, ...);
//  - with quadmpc-sim and quadmpc-service (lock-step): the client's commands make the
//    controller stand the robot up and trot it forward, and the client sees it move.
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "idl/dds/participant.h"
#include "tests/support/child_process.h"
#include "tests/support/test_domain.h"

namespace quadmpc {
namespace {

std::string LogFile(const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          ("quadmpc_interop_" + name + "_" + std::to_string(getpid()) + ".log"))
      .string();
}

/// "key=value" pairs of the client's last "summary:" line.
std::map<std::string, std::string> Summary(const std::string& output) {
  std::istringstream in(output);
  std::string line, summary;
  while (std::getline(in, line)) {
    if (line.rfind("summary:", 0) == 0) summary = line;
  }
  std::map<std::string, std::string> fields;
  std::istringstream words(summary);
  std::string word;
  while (words >> word) {
    const auto eq = word.find('=');
    if (eq != std::string::npos) fields[word.substr(0, eq)] = word.substr(eq + 1);
  }
  return fields;
}

double Number(const std::map<std::string, std::string>& fields, const std::string& key) {
  const auto it = fields.find(key);
  return it == fields.end() ? std::nan("") : std::strtod(it->second.c_str(), nullptr);
}

/// "PREFIX.NAME=value" of the client's --dump.
double Dumped(const std::string& output, const std::string& name,
              const std::string& prefix = "robot_state") {
  const std::string key = prefix + "." + name + "=";
  const auto at = output.find(key);
  return at == std::string::npos ? std::nan("")
                                 : std::strtod(output.c_str() + at + key.size(), nullptr);
}

/// Runs the client to its end (or `timeout`), returns its exit code; output in *output.
int RunClient(const std::vector<std::string>& args, std::chrono::seconds timeout,
              std::string* output) {
  std::vector<std::string> argv = {QUADMPC_C_CLIENT, "--domain",
                                   std::to_string(testing::TestDomainId()), "--profile",
                                   "loopback"};
  argv.insert(argv.end(), args.begin(), args.end());
  const std::string log = LogFile("client");
  testing::ChildProcess client(
      argv, testing::EnvironmentWith({}, {"CYCLONEDDS_URI", "QUADMPC_DOMAIN", "QUADMPC_PROFILE"}),
      log);
  EXPECT_TRUE(client.started());
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (!client.Exited() && std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  client.Stop();
  *output = client.Output();
  std::filesystem::remove(log);
  return client.exit_code();
}

std::vector<std::string> DdsArgs() {
  return {"--domain", std::to_string(testing::TestDomainId()), "--profile", "loopback"};
}

std::vector<std::string> Concat(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

TEST(CycloneClientWithSim, DecodesTheSimulatedRobot) {
  // The sim starts once a controller is there: stand in for one with a JointCommand
  // writer that sends nothing (the sim's motor watchdog then damps the joints).
  dds::DdsOptions options;
  options.domain = testing::TestDomainId();
  options.profile = "loopback";
  dds::Participant controller(options, "interop_silent_controller");
  const auto command_writer = controller.MakeWriter<msg::JointCommand>();
  const std::string sim_log = LogFile("sim");
  testing::ChildProcess sim(
      Concat({QUADMPC_SIM_BINARY, "--mode", "realtime", "--status-period", "0"}, DdsArgs()),
      testing::EnvironmentWith({}, {}), sim_log);
  ASSERT_TRUE(sim.started());
  std::string output;
  const int code = RunClient({"--dump", "--stand", "0.3", "--trot", "0.3", "--stop", "0.3",
                              "--wait", "30", "--print-hz", "2"},
                             std::chrono::seconds(60), &output);
  sim.Stop();
  const std::string sim_output = sim.Output();
  std::filesystem::remove(sim_log);
  ASSERT_EQ(code, 0) << output << "\n--- sim:\n"
                     << sim_output << "\n(JointCommand readers: " << command_writer.matched()
                     << ")";

  // Real data from the Simbody plant, decoded by Cyclone: physically sensible values.
  const double w = Dumped(output, "orientation[0]"), x = Dumped(output, "orientation[1]"),
               y = Dumped(output, "orientation[2]"), z = Dumped(output, "orientation[3]");
  EXPECT_NEAR(w * w + x * x + y * y + z * z, 1.0, 1e-6) << output;
  EXPECT_GT(Dumped(output, "position[2]"), 0.03) << "trunk above the ground";  // lying: ~0.056
  EXPECT_LT(Dumped(output, "position[2]"), 0.6);
  EXPECT_GE(Dumped(output, "seq"), 1.0);
  EXPECT_GE(Dumped(output, "stamp"), 0.0);
  // The first sample may be from the first milliseconds, in free fall onto the ground
  // (the IMU then reads ~0), or at rest (+g along body z): bounded either way.
  EXPECT_GT(Dumped(output, "imu_accel[2]"), -1.0) << output;
  EXPECT_LT(Dumped(output, "imu_accel[2]"), 50.0) << output;
  // The sensor model's view of the same robot: a unit AHRS quaternion, raw foot counts.
  const double sw = Dumped(output, "imu_orientation[0]", "sensor_state"),
               sx = Dumped(output, "imu_orientation[1]", "sensor_state"),
               sy = Dumped(output, "imu_orientation[2]", "sensor_state"),
               sz = Dumped(output, "imu_orientation[3]", "sensor_state");
  EXPECT_NEAR(sw * sw + sx * sx + sy * sy + sz * sz, 1.0, 1e-6) << output;
  EXPECT_GE(Dumped(output, "seq", "sensor_state"), 1.0) << output;
  const double raw = Dumped(output, "foot_force_raw[0]", "sensor_state");
  EXPECT_EQ(raw, std::round(raw)) << "whole counts: " << output;

  const auto summary = Summary(output);
  EXPECT_EQ(summary.at("result"), "ok");
  EXPECT_GT(Number(summary, "states"), 10);
  EXPECT_GT(Number(summary, "sensor_states"), 10);
  EXPECT_GT(Number(summary, "last_seq"), Number(summary, "first_seq"));
  EXPECT_GT(Number(summary, "t1"), Number(summary, "t0"));
}

// The C client drives the service through PASSIVE -> STANDING_UP -> STANDING -> LOCOMOTION
// over Cyclone <-> Fast DDS, against the real sim.
TEST(CycloneClientDrivesService, TheRobotStandsAndTrotsForward) {
  const std::string sim_log = LogFile("sim"), service_log = LogFile("service");
  testing::ChildProcess sim(
      Concat({QUADMPC_SIM_BINARY, "--mode", "lockstep", "--status-period", "0"}, DdsArgs()),
      testing::EnvironmentWith({}, {}), sim_log);
  testing::ChildProcess service(Concat({QUADMPC_SERVICE_BINARY}, DdsArgs()),
                                testing::EnvironmentWith({}, {}), service_log);
  ASSERT_TRUE(sim.started());
  ASSERT_TRUE(service.started());
  std::string output;
  const double trot_s = 3.0, vx = 0.3;
  const int code = RunClient({"--stand", "2", "--trot", "3", "--vx", "0.3", "--stop", "1.5",
                              "--wait", "60", "--print-hz", "1"},
                             std::chrono::seconds(240), &output);
  service.Stop();
  sim.Stop();
  const std::string logs = "\n--- service:\n" + service.Output() + "\n--- sim:\n" + sim.Output();
  std::filesystem::remove(sim_log);
  std::filesystem::remove(service_log);
  ASSERT_EQ(code, 0) << output << logs;

  const auto summary = Summary(output);
  EXPECT_EQ(summary.at("result"), "ok");
  // The controller reported standing (from the client's commands), then locomotion.
  const std::string states = summary.at("controller_states");
  EXPECT_NE(states.find("STANDING"), std::string::npos) << output << logs;
  EXPECT_NE(states.find("LOCOMOTION"), std::string::npos) << output << logs;
  EXPECT_EQ(states.find("FAULT"), std::string::npos) << output << logs;
  // The trunk moved forward (+x: it starts facing +x) by a fair part of vx * trot time,
  // and stands at the end.
  const double dx = Number(summary, "x1") - Number(summary, "x0");
  EXPECT_GT(dx, 0.3 * vx * trot_s) << output;
  EXPECT_LT(dx, 3.0 * vx * trot_s) << output;
  EXPECT_GT(Number(summary, "z1"), 0.2) << "not standing at the end: " << output;
}

}  // namespace
}  // namespace quadmpc
