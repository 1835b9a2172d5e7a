// Vendor interop: the C client on Cyclone DDS (clients/c, types from the same idl/ files
// compiled by idlc) against this process on Fast DDS (quadmpc_dds, loopback profile).
//
// Fast DDS -> Cyclone: this process publishes RobotState, SensorState and ControllerStatus samples
// whose every field is distinct; the client prints every field of the first one it
// receives (--dump, %.17g, exact for doubles), and the test compares them one by one.
// Cyclone -> Fast DDS: the client runs its script (stand, trot, stop) on the simulator
// time of the states published here; the test records every GaitCommand and checks the
// sequence, the values and the timing against the script.
#include <unistd.h>

#include <chrono>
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
#include "tests/loopback/message_samples.h"
#include "tests/support/test_domain.h"

namespace quadmpc {
namespace {

using Fields = std::map<std::string, std::string>;

constexpr double kStateDt = 0.01;  // s of sim time per published state (published at 100 Hz)

/// "prefix.name=value" lines of the client's --dump output.
Fields ParseDump(const std::string& output, const std::string& prefix) {
  Fields fields;
  std::istringstream in(output);
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind(prefix + ".", 0) != 0) continue;
    const auto eq = line.find('=');
    if (eq == std::string::npos) continue;
    // Keep the first occurrence: the dump of the first sample.
    fields.emplace(line.substr(prefix.size() + 1, eq - prefix.size() - 1), line.substr(eq + 1));
  }
  return fields;
}

/// The line starting with "summary:" (empty when there is none).
std::string SummaryLine(const std::string& output) {
  std::istringstream in(output);
  std::string line, summary;
  while (std::getline(in, line)) {
    if (line.rfind("summary:", 0) == 0) summary = line;
  }
  return summary;
}

class Expect {
 public:
  Expect(const Fields& fields, const std::string& what) : fields_(fields), what_(what) {}

  void Number(const std::string& name, double expected) {
    const auto it = fields_.find(name);
    if (it == fields_.end()) {
      ADD_FAILURE() << what_ << "." << name << " missing from the client's dump";
      return;
    }
    EXPECT_EQ(std::strtod(it->second.c_str(), nullptr), expected) << what_ << "." << name;
    ++checked_;
  }
  template <std::size_t N>
  void Array(const std::string& name, const std::array<double, N>& a) {
    for (std::size_t i = 0; i < N; ++i) Number(name + "[" + std::to_string(i) + "]", a[i]);
  }
  template <std::size_t N>
  void Counts(const std::string& name, const std::array<uint32_t, N>& a) {
    for (std::size_t i = 0; i < N; ++i) Number(name + "[" + std::to_string(i) + "]", a[i]);
  }
  template <std::size_t N>
  void Bools(const std::string& name, const std::array<bool, N>& a) {
    for (std::size_t i = 0; i < N; ++i) Number(name + "[" + std::to_string(i) + "]", a[i]);
  }
  int checked() const { return checked_; }

 private:
  const Fields& fields_;
  std::string what_;
  int checked_ = 0;
};

/// The state published as number k: MakeSample(seed) with seq k and stamp k·dt.
msg::RobotState StateNumber(unsigned long long k) {
  msg::RobotState s = testing::MakeSample(static_cast<msg::RobotState*>(nullptr), 7);
  s.seq(k);
  s.stamp(static_cast<double>(k) * kStateDt);
  return s;
}

/// The SensorState published with state number k: MakeSample(seed 5), seq k, stamp k·dt.
msg::SensorState SensorStateNumber(unsigned long long k) {
  msg::SensorState s = testing::MakeSample(static_cast<msg::SensorState*>(nullptr), 5);
  s.seq(k);
  s.stamp(static_cast<double>(k) * kStateDt);
  return s;
}

struct ClientRun {
  int exit_code = -1;
  std::string output;
  std::vector<msg::GaitCommand> commands;  // every GaitCommand received, in order
  unsigned long long states_published = 0;
};

enum class StatusWrites {
  kEvery100ms,  // as the service does
  kOnceAtStart  // before the client exists: it must get it as a late joiner
};

/// Runs the C client with `args` against a Fast DDS peer that publishes states (100 Hz,
/// sim time advancing kStateDt each) and a ControllerStatus, and records GaitCommands.
ClientRun RunClient(const std::vector<std::string>& args, const char* log_name,
                    StatusWrites status_writes = StatusWrites::kEvery100ms) {
  dds::DdsOptions options;
  options.domain = testing::TestDomainId();
  options.profile = "loopback";
  dds::Participant participant(options, "interop_fast_peer");
  auto state_writer = participant.MakeWriter<msg::RobotState>();
  auto sensor_writer = participant.MakeWriter<msg::SensorState>();
  auto status_writer = participant.MakeWriter<msg::ControllerStatus>();
  auto command_reader = participant.MakeReader<msg::GaitCommand>({false, 1000});
  const msg::ControllerStatus status =
      testing::MakeSample(static_cast<msg::ControllerStatus*>(nullptr), 3);
  EXPECT_TRUE(status_writer.Write(status));

  std::vector<std::string> argv = {QUADMPC_C_CLIENT, "--domain", std::to_string(options.domain),
                                   "--profile", "loopback"};
  argv.insert(argv.end(), args.begin(), args.end());
  const std::string log =
      (std::filesystem::temp_directory_path() /
       (std::string("quadmpc_interop_") + log_name + "_" + std::to_string(getpid()) + ".log"))
          .string();
  testing::ChildProcess client(
      argv, testing::EnvironmentWith({}, {"CYCLONEDDS_URI", "QUADMPC_DOMAIN", "QUADMPC_PROFILE"}),
      log);
  EXPECT_TRUE(client.started()) << "cannot start " << QUADMPC_C_CLIENT;

  ClientRun run;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(40);
  auto next_state = std::chrono::steady_clock::now();
  auto next_status = next_state;
  while (client.started() && !client.Exited() && std::chrono::steady_clock::now() < deadline) {
    if (status_writes == StatusWrites::kEvery100ms &&
        std::chrono::steady_clock::now() >= next_status) {
      EXPECT_TRUE(status_writer.Write(status));
      next_status += std::chrono::milliseconds(100);
    }
    if (std::chrono::steady_clock::now() >= next_state) {
      // Only once the client's reader is there, so the first sample it sees is early.
      if (state_writer.matched() > 0) {
        EXPECT_TRUE(state_writer.Write(StateNumber(++run.states_published)));
        if (sensor_writer.matched() > 0) {
          EXPECT_TRUE(sensor_writer.Write(SensorStateNumber(run.states_published)));
        }
      }
      next_state += std::chrono::milliseconds(10);
    }
    msg::GaitCommand command;
    if (command_reader.WaitForData(std::chrono::milliseconds(2))) {
      while (command_reader.Take(&command)) run.commands.push_back(command);
    }
  }
  client.Stop();
  // The last command (stop) may still be on its way.
  msg::GaitCommand command;
  for (int i = 0; i < 50 && command_reader.WaitForData(std::chrono::milliseconds(10)); ++i) {
    while (command_reader.Take(&command)) run.commands.push_back(command);
  }
  run.exit_code = client.exit_code();
  run.output = client.Output();
  std::filesystem::remove(log);
  return run;
}

TEST(CycloneClient, ReadsEveryFieldFastDdsWrites) {
  const ClientRun run = RunClient({"--dump", "--stand", "0.3", "--trot", "0.1", "--stop", "0.1",
                                   "--wait", "20", "--print-hz", "0"},
                                  "dump");
  ASSERT_EQ(run.exit_code, 0) << run.output;

  const Fields state = ParseDump(run.output, "robot_state");
  ASSERT_FALSE(state.empty()) << "no robot_state dump:\n" << run.output;
  // Which sample was first depends on discovery: its seq tells which one to expect.
  const unsigned long long seq = std::strtoull(state.at("seq").c_str(), nullptr, 10);
  ASSERT_GE(seq, 1u);
  ASSERT_LE(seq, run.states_published);
  const msg::RobotState s = StateNumber(seq);
  Expect e(state, "robot_state");
  e.Number("stamp", s.stamp());
  e.Number("sim_session", s.sim_session());
  e.Array("position", s.position());
  e.Array("orientation", s.orientation());
  e.Array("linear_velocity", s.linear_velocity());
  e.Array("angular_velocity_body", s.angular_velocity_body());
  e.Array("angular_velocity_world", s.angular_velocity_world());
  e.Array("q", s.q());
  e.Array("qd", s.qd());
  e.Array("tau", s.tau());
  e.Bools("foot_contact", s.foot_contact());
  e.Array("foot_normal_force", s.foot_normal_force());
  e.Array("imu_gyro", s.imu_gyro());
  e.Array("imu_accel", s.imu_accel());
  e.Number("missed_commands", s.missed_commands());
  e.Number("rejected_commands", s.rejected_commands());
  e.Number("watchdog_trips", s.watchdog_trips());
  EXPECT_EQ(e.checked() + 1, static_cast<int>(state.size())) << "fields not compared";

  const Fields sensors = ParseDump(run.output, "sensor_state");
  ASSERT_FALSE(sensors.empty()) << "no sensor_state dump:\n" << run.output;
  const unsigned long long sensor_seq = std::strtoull(sensors.at("seq").c_str(), nullptr, 10);
  ASSERT_GE(sensor_seq, 1u);
  ASSERT_LE(sensor_seq, run.states_published);
  const msg::SensorState m = SensorStateNumber(sensor_seq);
  Expect g(sensors, "sensor_state");
  g.Number("stamp", m.stamp());
  g.Number("sim_session", m.sim_session());
  g.Array("imu_orientation", m.imu_orientation());
  g.Array("imu_gyro", m.imu_gyro());
  g.Array("imu_accel", m.imu_accel());
  g.Array("q", m.q());
  g.Array("qd", m.qd());
  g.Array("tau_est", m.tau_est());
  g.Array("foot_force_raw", m.foot_force_raw());
  g.Number("missed_commands", m.missed_commands());
  g.Number("rejected_commands", m.rejected_commands());
  g.Number("watchdog_trips", m.watchdog_trips());
  EXPECT_EQ(g.checked() + 1, static_cast<int>(sensors.size())) << "fields not compared";
  // Seed 5 against seed 6 differs in every field (a misread field cannot pass by accident),
  // and the SensorState's values are not the RobotState's (seed 7).
  const msg::SensorState other_sensors =
      testing::MakeSample(static_cast<msg::SensorState*>(nullptr), 6);
  EXPECT_NE(m.imu_orientation(), other_sensors.imu_orientation());
  EXPECT_NE(m.tau_est(), other_sensors.tau_est());
  EXPECT_NE(m.foot_force_raw(), other_sensors.foot_force_raw());
  EXPECT_NE(m.q(), s.q());

  const Fields status = ParseDump(run.output, "controller_status");
  ASSERT_FALSE(status.empty()) << "no controller_status dump:\n" << run.output;
  const msg::ControllerStatus c =
      testing::MakeSample(static_cast<msg::ControllerStatus*>(nullptr), 3);
  Expect f(status, "controller_status");
  f.Number("seq", static_cast<double>(c.seq()));
  f.Number("state_seq", static_cast<double>(c.state_seq()));
  f.Number("stamp", c.stamp());
  f.Number("state", c.state());
  f.Number("mode", c.mode());
  f.Number("gait", c.gait());
  f.Number("phase", c.phase());
  f.Bools("stance", c.stance());
  f.Bools("early_contact", c.early_contact());
  f.Bools("late_contact", c.late_contact());
  f.Number("vx", c.vx());
  f.Number("vy", c.vy());
  f.Number("yaw_rate", c.yaw_rate());
  f.Number("body_height", c.body_height());
  f.Number("step_height", c.step_height());
  f.Number("command_clamped", c.command_clamped());
  f.Number("measured_vx", c.measured_vx());
  f.Number("measured_vy", c.measured_vy());
  f.Number("measured_yaw_rate", c.measured_yaw_rate());
  f.Number("measured_height", c.measured_height());
  f.Number("mpc_status", c.mpc_status());
  f.Number("mpc_solve_time", c.mpc_solve_time());
  f.Number("mpc_iterations", c.mpc_iterations());
  f.Number("horizon_steps", c.horizon_steps());
  f.Number("mpc_dt", c.mpc_dt());
  f.Number("mpc_solves", static_cast<double>(c.mpc_solves()));
  f.Number("qp_status", c.qp_status());
  f.Number("ik_failures", c.ik_failures());
  f.Number("fault", c.fault());
  f.Number("rejected_states", c.rejected_states());
  f.Number("stale_state_events", c.stale_state_events());
  f.Number("clamped_commands", c.clamped_commands());
  f.Number("mpc_failures", c.mpc_failures());
  f.Number("mpc_late", c.mpc_late());
  f.Number("early_contacts", c.early_contacts());
  f.Number("late_contacts", c.late_contacts());
  f.Number("rejection", c.rejection());
  f.Counts("rejections", c.rejections());
  f.Number("commands_refused", c.commands_refused());
  f.Number("commands_rejected", c.commands_rejected());
  f.Number("estimation_source", c.estimation_source());
  f.Number("estimator_health", c.estimator_health());
  f.Array("estimated_position", c.estimated_position());
  f.Array("estimated_orientation", c.estimated_orientation());
  f.Array("estimated_velocity", c.estimated_velocity());
  f.Bools("contact_believed", c.contact_believed());
  f.Number("innovation_position", c.innovation_position());
  f.Number("innovation_velocity", c.innovation_velocity());
  f.Number("estimator_resets", c.estimator_resets());
  f.Number("authority_held", c.authority_held());
  f.Number("authority_source", c.authority_source());
  f.Number("authority_id", c.authority_id());
  f.Number("authority_changes", c.authority_changes());
  f.Number("commands_ignored", c.commands_ignored());
  f.Number("lease_expired", c.lease_expired());
  f.Number("lease_expirations", c.lease_expirations());
  f.Number("estop_latched", c.estop_latched());
  f.Number("estops_engaged", c.estops_engaged());
  f.Number("estops_cleared", c.estops_cleared());
  EXPECT_EQ(f.checked(), static_cast<int>(status.size())) << "fields not compared";
  // The expected sample differs from the sample of another seed in every field, so a
  // misread field cannot pass by accident.
  const msg::ControllerStatus other =
      testing::MakeSample(static_cast<msg::ControllerStatus*>(nullptr), 4);
  EXPECT_NE(c.mpc_dt(), other.mpc_dt());
  EXPECT_NE(c.mpc_solves(), other.mpc_solves());
  EXPECT_NE(c.rejection(), other.rejection());
  EXPECT_NE(c.rejections(), other.rejections());
  EXPECT_NE(c.commands_refused(), other.commands_refused());
  EXPECT_NE(c.commands_rejected(), other.commands_rejected());
  EXPECT_NE(c.estimated_velocity(), other.estimated_velocity());
  EXPECT_NE(c.estimator_resets(), other.estimator_resets());
  EXPECT_NE(c.authority_source(), other.authority_source());
  EXPECT_NE(c.commands_ignored(), other.commands_ignored());
  EXPECT_NE(c.estops_cleared(), other.estops_cleared());
}

TEST(CycloneClient, ItsGaitCommandsReachFastDds) {
  const double stand = 0.5, trot = 0.8, stop = 0.4;
  const ClientRun run = RunClient(
      {"--stand", "0.5", "--trot", "0.8", "--stop", "0.4", "--vx", "0.25", "--vy", "-0.125",
       "--yaw-rate", "0.375", "--body-height", "0.27", "--wait", "20", "--print-hz", "0"},
      "commands");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const std::string summary = SummaryLine(run.output);
  EXPECT_NE(summary.find("result=ok"), std::string::npos) << run.output;
  EXPECT_NE(summary.find("controller_states=LOCOMOTION"), std::string::npos)
      << "the ControllerStatus published here says LOCOMOTION (seed 3): " << summary;
  ASSERT_FALSE(run.commands.empty()) << "no GaitCommand reached Fast DDS:\n" << run.output;

  // Phases in order: stand, trot, stand (stop); every field as the script says.
  enum Phase { kStand, kTrot, kStop };
  int phase = kStand;
  double trot_start = -1, stop_start = -1, first_stamp = run.commands.front().stamp();
  for (std::size_t i = 0; i < run.commands.size(); ++i) {
    const msg::GaitCommand& c = run.commands[i];
    SCOPED_TRACE("command " + std::to_string(i) + " seq " + std::to_string(c.seq()));
    if (i > 0) {
      EXPECT_GT(c.seq(), run.commands[i - 1].seq());
      EXPECT_GE(c.stamp(), run.commands[i - 1].stamp());
    }
    const bool trotting = c.mode() == msg::MODE_LOCOMOTION;
    if (phase == kStand && trotting) {
      phase = kTrot;
      trot_start = c.stamp();
    }
    if (phase == kTrot && !trotting) {
      phase = kStop;
      stop_start = c.stamp();
    }
    EXPECT_FALSE(phase == kStop && trotting) << "trot again after the stop";
    EXPECT_EQ(c.body_height(), 0.27);
    EXPECT_EQ(c.source(), msg::SOURCE_OTHER) << "the C client declares itself an other client";
    EXPECT_EQ(c.lease(), 0.0) << "the default lease, kept by re-sending at 10 Hz";
    EXPECT_EQ(c.step_height(), 0.0);
    EXPECT_EQ(c.gait_period(), 0.0);
    if (trotting) {
      EXPECT_EQ(c.gait(), msg::GAIT_TROT);
      EXPECT_EQ(c.vx(), 0.25);
      EXPECT_EQ(c.vy(), -0.125);
      EXPECT_EQ(c.yaw_rate(), 0.375);
    } else {
      EXPECT_EQ(c.mode(), msg::MODE_STAND);
      EXPECT_EQ(c.gait(), msg::GAIT_STAND);
      EXPECT_EQ(c.vx(), 0.0);
      EXPECT_EQ(c.vy(), 0.0);
      EXPECT_EQ(c.yaw_rate(), 0.0);
    }
    // Stamps are the sim times of the states published here: multiples of kStateDt.
    EXPECT_NEAR(c.stamp() / kStateDt, std::round(c.stamp() / kStateDt), 1e-6);
  }
  ASSERT_EQ(phase, kStop) << "not every phase was seen";
  // Phase lengths in sim time, to a few state periods (the client acts on the newest state
  // it has, and may take several at once on a loaded machine).
  EXPECT_NEAR(trot_start - first_stamp, stand, 5 * kStateDt);
  EXPECT_NEAR(stop_start - trot_start, trot, 5 * kStateDt);
  EXPECT_GE(run.commands.back().stamp() - stop_start, stop - 2 * kStateDt);
}

// ControllerStatus is transient local: a client that joins late still gets the latest.
// Across vendors the historical sample can wait for the Fast DDS writer's next periodic
// heartbeat when it discovered the Cyclone reader first (10 ms for quadmpc's writers,
// 3 s by Fast DDS's default); the client runs for 5 s of sim time here all the same.
TEST(CycloneClient, LateJoinerGetsTheLatestControllerStatus) {
  const ClientRun run = RunClient(
      {"--stand", "5", "--trot", "0.1", "--stop", "0.1", "--wait", "20", "--print-hz", "0"},
      "late_joiner", StatusWrites::kOnceAtStart);
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const std::string summary = SummaryLine(run.output);
  EXPECT_NE(summary.find("statuses=1 "), std::string::npos) << summary;
  EXPECT_NE(summary.find("controller_states=LOCOMOTION "), std::string::npos) << summary;
  EXPECT_NE(run.output.find("controller: LOCOMOTION (mode DAMP, gait PACE, fault FALLEN)"),
            std::string::npos)
      << run.output;
}

// --probe (the container health check) exits 0 once a ControllerStatus arrives.
TEST(CycloneClient, ProbeSeesTheControllerStatus) {
  const ClientRun run = RunClient({"--probe", "--wait", "20"}, "probe");
  EXPECT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("controller: LOCOMOTION mode=DAMP gait=PACE fault=FALLEN mpc=LATE"),
            std::string::npos)
      << run.output;
  EXPECT_TRUE(run.commands.empty()) << "the probe publishes nothing";
}

TEST(CycloneClient, ProbeFailsWithoutService) {
  const std::string log = (std::filesystem::temp_directory_path() /
                           ("quadmpc_interop_noservice_" + std::to_string(getpid()) + ".log"))
                              .string();
  testing::ChildProcess client(
      {QUADMPC_C_CLIENT, "--domain", std::to_string(testing::TestDomainId()), "--profile",
       "loopback", "--probe", "--wait", "0.5"},
      testing::EnvironmentWith({}, {"CYCLONEDDS_URI"}), log);
  ASSERT_TRUE(client.started());
  for (int i = 0; i < 500 && !client.Exited(); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  const std::string output = client.Output();
  std::filesystem::remove(log);
  EXPECT_EQ(client.exit_code(), 1) << output;
  EXPECT_NE(output.find("no quadmpc/controller_status within 0.5 s"), std::string::npos) << output;
}

TEST(CycloneClient, FailsClearlyWithoutRobotState) {
  const std::string log = (std::filesystem::temp_directory_path() /
                           ("quadmpc_interop_nostate_" + std::to_string(getpid()) + ".log"))
                              .string();
  testing::ChildProcess client(
      {QUADMPC_C_CLIENT, "--domain", std::to_string(testing::TestDomainId()), "--profile",
       "loopback", "--wait", "0.5"},
      testing::EnvironmentWith({}, {"CYCLONEDDS_URI"}), log);
  ASSERT_TRUE(client.started());
  for (int i = 0; i < 500 && !client.Exited(); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  const std::string output = client.Output();
  std::filesystem::remove(log);
  EXPECT_EQ(client.exit_code(), 1) << output;
  EXPECT_NE(output.find("no robot state received"), std::string::npos) << output;
  EXPECT_NE(output.find("CYCLONEDDS_URI set to 127.0.0.1"), std::string::npos) << output;
}

}  // namespace
}  // namespace quadmpc

namespace quadmpc {
namespace {

// The C client's e-stop call: one EStop (engaged, then cleared) reaches a Fast DDS reader
// with every field as sent, and the client exits 0 once it is acknowledged.
TEST(CycloneClient, ItsEStopReachesFastDds) {
  dds::DdsOptions options;
  options.domain = testing::TestDomainId();
  options.profile = "loopback";
  dds::Participant participant(options, "interop_estop_reader");
  auto estop_reader = participant.MakeReader<msg::EStop>();
  for (const char* action : {"engage", "clear"}) {
    SCOPED_TRACE(action);
    testing::ChildProcess client(
        {QUADMPC_C_CLIENT, "--domain", std::to_string(options.domain), "--profile", "loopback",
         "--estop", action, "--wait", "20"},
        testing::EnvironmentWith({}, {"CYCLONEDDS_URI", "QUADMPC_DOMAIN", "QUADMPC_PROFILE"}),
        (std::filesystem::temp_directory_path() /
         ("quadmpc_interop_estop_" + std::string(action) + "_" + std::to_string(getpid()) + ".log"))
            .string());
    ASSERT_TRUE(client.started());
    msg::EStop e;
    bool got = false;
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
    while (!got && std::chrono::steady_clock::now() < deadline) {
      if (estop_reader.WaitForData(std::chrono::milliseconds(50))) got = estop_reader.Take(&e);
    }
    ASSERT_TRUE(got) << client.Output();
    EXPECT_EQ(e.engaged(), std::string(action) == "engage");
    EXPECT_EQ(e.source().to_string(), "c-client");
    EXPECT_GT(e.seq(), 0u);
    for (int i = 0; i < 500 && !client.Exited(); ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    client.Stop();
    EXPECT_EQ(client.exit_code(), 0) << client.Output();
  }
}

}  // namespace
}  // namespace quadmpc
