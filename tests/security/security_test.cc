// The secure profile end to end, with material that `./quadmpc secure init` makes in a
// temporary directory: valid identities exchange data; a participant without security
// gets nothing; a role without the grant cannot write JointCommand; a known payload value
// never appears in plain on the loopback wire; missing files are clear errors. Also
// prints the round-trip cost of security (a figure, not an assertion).
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <tuple>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include <fastrtps/xmlparser/XMLProfileManager.h>

#include "idl/dds/participant.h"
#include "idl/dds/security.h"
#include "tests/security/wire_capture.h"
#include "tests/support/test_domain.h"

namespace quadmpc::dds {
namespace {
namespace fs = std::filesystem;
using std::chrono::milliseconds;

// Discovery plus the authentication handshake: well under a second here, generous for a
// loaded machine.
constexpr milliseconds kMatchTimeout{15000};

class SecureProfile : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    // Every sample goes through the transport, as between processes (Fast DDS would
    // otherwise deliver between participants of one process without the wire).
    eprosima::fastrtps::LibrarySettingsAttributes library;
    library.intraprocess_delivery = eprosima::fastrtps::INTRAPROCESS_OFF;
    eprosima::fastrtps::xmlparser::XMLProfileManager::library_settings(library);

    char pattern[] = "/tmp/quadmpc-security-XXXXXX";
    ASSERT_NE(mkdtemp(pattern), nullptr);
    temp_dir_ = new std::string(pattern);
    const std::string command =
        std::string(QUADMPC_SECURE_INIT) + " " + SecureDir() + " 2>" + *temp_dir_ + "/init.log";
    ASSERT_EQ(std::system(command.c_str()), 0) << command;
  }
  static void TearDownTestSuite() {
    if (temp_dir_ != nullptr) fs::remove_all(*temp_dir_);
    delete temp_dir_;
    temp_dir_ = nullptr;
  }
  static std::string SecureDir() { return *temp_dir_ + "/keys"; }

  static DdsOptions Secure(const std::string& role) {
    DdsOptions options;
    options.domain = testing::TestDomainId();
    options.profile = "secure";
    options.role = role;
    options.secure_dir = SecureDir();
    return options;
  }
  static DdsOptions Plain() {
    DdsOptions options;
    options.domain = testing::TestDomainId();
    options.profile = "loopback";
    return options;
  }

  static std::string* temp_dir_;
};
std::string* SecureProfile::temp_dir_ = nullptr;

// A RobotState whose x position is `marker` (the value looked for on the wire).
msg::RobotState StateWith(double marker, unsigned long long seq) {
  msg::RobotState state;
  state.seq(seq);
  state.position({marker, 0.0, 0.279});
  return state;
}

// Writes states with `marker` every 10 ms until `reader` has one or the timeout passes.
std::optional<msg::RobotState> Exchange(Writer<msg::RobotState>& writer,
                                        Reader<msg::RobotState>& reader, double marker,
                                        milliseconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  msg::RobotState got;
  for (unsigned long long seq = 1; std::chrono::steady_clock::now() < deadline; ++seq) {
    EXPECT_TRUE(writer.Write(StateWith(marker, seq)));
    if (reader.WaitForData(milliseconds(10)) && reader.TakeLatest(&got)) return got;
  }
  return std::nullopt;
}

std::string BytesOf(double value) {
  std::string bytes(sizeof(value), '\0');
  std::memcpy(bytes.data(), &value, sizeof(value));  // CDR little endian on x86
  return bytes;
}

// The 12 bytes that start every RTPS message this participant sends (after "RTPS",
// version and vendor).
std::string GuidPrefix(const Participant& participant) {
  const auto& prefix = participant.get()->guid().guidPrefix;
  return std::string(reinterpret_cast<const char*>(prefix.value), sizeof(prefix.value));
}

// 12345.678 plus a few µm of this process's own, so that a plain run of another test on
// the machine cannot be mistaken for ours.
double Marker() {
  std::random_device rd;
  return 12345.678 + 1e-6 * static_cast<double>(1 + rd() % 999);
}

TEST_F(SecureProfile, ValidIdentitiesExchangeRobotState) {
  Participant sim(Secure("sim"), "security_test_sim");
  Participant service(Secure("service"), "security_test_service");
  auto writer = sim.MakeWriter<msg::RobotState>();
  auto reader = service.MakeReader<msg::RobotState>();
  ASSERT_TRUE(writer.WaitForMatch(kMatchTimeout)) << "sim and service never matched";
  const double marker = Marker();
  const auto got = Exchange(writer, reader, marker, milliseconds(5000));
  ASSERT_TRUE(got.has_value());
  EXPECT_EQ(got->position()[0], marker);
}

TEST_F(SecureProfile, ParticipantWithoutSecurityReceivesNothing) {
  Participant sim(Secure("sim"), "security_test_sim");
  Participant service(Secure("service"), "security_test_service");
  Participant stranger(Plain(), "security_test_stranger");
  auto writer = sim.MakeWriter<msg::RobotState>();
  auto reader = service.MakeReader<msg::RobotState>();
  auto stranger_reader = stranger.MakeReader<msg::RobotState>();
  ASSERT_TRUE(writer.WaitForMatch(kMatchTimeout));
  // The authenticated reader gets the data, so the stranger had every chance to.
  ASSERT_TRUE(Exchange(writer, reader, Marker(), milliseconds(5000)).has_value());
  for (int i = 0; i < 100; ++i) {
    EXPECT_TRUE(writer.Write(StateWith(1.0, 1000 + i)));
    std::this_thread::sleep_for(milliseconds(10));
  }
  msg::RobotState got;
  EXPECT_EQ(stranger_reader.matched(), 0);
  EXPECT_FALSE(stranger_reader.TakeLatest(&got)) << "a participant without security got data";
  EXPECT_EQ(writer.matched(), 1) << "only the service's reader matches the sim's writer";
}

// The service's command reader hears the real teleop, but neither a plain participant nor
// a teleop whose certificate comes from another CA (another `secure init`): with the
// plain loopback profile a stranger cannot even find it, let alone command it.
TEST_F(SecureProfile, StrangersCannotCommandTheService) {
  const std::string other_ca = *temp_dir_ + "/other_ca";
  ASSERT_EQ(
      std::system((std::string(QUADMPC_SECURE_INIT) + " " + other_ca + " 2>/dev/null").c_str()), 0);
  DdsOptions forged = Secure("teleop");
  forged.secure_dir = other_ca;
  Participant service(Secure("service"), "security_test_service");
  Participant teleop(Secure("teleop"), "security_test_teleop");
  Participant plain(Plain(), "security_test_plain_teleop");
  Participant impostor(forged, "security_test_impostor");
  auto command_reader = service.MakeReader<msg::GaitCommand>();
  auto teleop_writer = teleop.MakeWriter<msg::GaitCommand>();
  auto plain_writer = plain.MakeWriter<msg::GaitCommand>();
  auto impostor_writer = impostor.MakeWriter<msg::GaitCommand>();
  ASSERT_TRUE(teleop_writer.WaitForMatch(kMatchTimeout));
  std::this_thread::sleep_for(milliseconds(1000));  // time for the strangers to try
  EXPECT_EQ(command_reader.matched(), 1) << "only the teleop's writer";
  EXPECT_EQ(plain_writer.matched(), 0);
  EXPECT_EQ(impostor_writer.matched(), 0);
  msg::GaitCommand command;
  command.seq(7);
  EXPECT_TRUE(plain_writer.Write(command));
  EXPECT_TRUE(impostor_writer.Write(command));
  command.seq(8);
  EXPECT_TRUE(teleop_writer.Write(command));
  ASSERT_TRUE(command_reader.WaitForData(milliseconds(5000)));
  std::this_thread::sleep_for(milliseconds(200));
  std::vector<unsigned long long> seen;
  while (command_reader.Take(&command)) seen.push_back(command.seq());
  EXPECT_EQ(seen, std::vector<unsigned long long>{8}) << "only the teleop's command";
}

// Fast DDS 2.9.1 checks the local grants when the endpoint is created: a teleop identity
// cannot create a JointCommand writer at all (create_datawriter returns null; its log says
// the topic is not in an allow rule). Should another Fast DDS version create it, the test
// fails (the documented behaviour changed) and also checks that the sim's reader does not
// match it.
TEST_F(SecureProfile, TeleopCannotWriteJointCommand) {
  Participant sim(Secure("sim"), "security_test_sim");
  Participant teleop(Secure("teleop"), "security_test_teleop");
  // The sim's reader is there for a writer to match (none must).
  [[maybe_unused]] auto sim_reader = sim.MakeReader<msg::JointCommand>();
  std::optional<Writer<msg::JointCommand>> writer;
  try {
    writer = teleop.MakeWriter<msg::JointCommand>();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("cannot create DDS writer on quadmpc/joint_command"),
              std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("role 'teleop' have the grant"), std::string::npos)
        << e.what();
    std::printf("Fast DDS refused the teleop's JointCommand writer at creation\n");
  }
  if (writer.has_value()) {
    ADD_FAILURE() << "Fast DDS created a JointCommand writer for the teleop identity";
    EXPECT_FALSE(writer->WaitForMatch(milliseconds(3000))) << "and the sim's reader matched it";
  }
  // The teleop's own job still works: it may write GaitCommand, which the service reads.
  Participant service(Secure("service"), "security_test_service");
  auto command_writer = teleop.MakeWriter<msg::GaitCommand>();
  [[maybe_unused]] auto command_reader = service.MakeReader<msg::GaitCommand>();  // to match
  EXPECT_TRUE(command_writer.WaitForMatch(kMatchTimeout));
  // And the e-stop: the teleop publishes it, the service subscribes.
  auto estop_writer = teleop.MakeWriter<msg::EStop>();
  [[maybe_unused]] auto estop_reader = service.MakeReader<msg::EStop>();  // to match
  EXPECT_TRUE(estop_writer.WaitForMatch(kMatchTimeout));
}

TEST_F(SecureProfile, MonitorOnlyReads) {
  Participant monitor(Secure("monitor"), "security_test_monitor");
  EXPECT_THROW((void)monitor.MakeWriter<msg::GaitCommand>(), std::runtime_error);
  EXPECT_THROW((void)monitor.MakeWriter<msg::RobotState>(), std::runtime_error);
  EXPECT_THROW((void)monitor.MakeWriter<msg::EStop>(), std::runtime_error);
  EXPECT_NO_THROW((void)monitor.MakeReader<msg::EStop>());
  EXPECT_NO_THROW((void)monitor.MakeReader<msg::JointCommand>());
  EXPECT_NO_THROW((void)monitor.MakeReader<msg::RobotState>());
}

// What each role may write and read, as DESIGN.md §4 and issue 21 say (the spec, written
// here by hand, not read from secure-init.sh): only the sim writes the ground truth; the
// sim or the robot bridge the sensors; only the service joint commands; only operators
// (teleop, mission) gait commands and the e-stop; a monitor only reads.
struct Grants {
  std::string role;
  std::vector<std::string> writes, reads;  // topic names without "quadmpc/"
};
const std::vector<Grants>& ExpectedGrants() {
  static const std::vector<Grants> grants{
      {"sim", {"robot_state", "sensor_state"}, {"joint_command", "estop"}},
      {"bridge", {"sensor_state", "bridge_status"}, {"joint_command", "estop"}},
      {"service",
       {"joint_command", "foot_forces", "controller_status"},
       {"robot_state", "sensor_state", "gait_command", "estop"}},
      {"teleop",
       {"gait_command", "estop"},
       {"robot_state", "controller_status", "foot_forces", "gait_command"}},
      {"mission",
       {"gait_command", "estop"},
       {"robot_state", "sensor_state", "joint_command", "foot_forces", "controller_status"}},
      {"monitor",
       {},
       {"robot_state", "sensor_state", "gait_command", "joint_command", "foot_forces",
        "controller_status", "estop", "bridge_status"}},
  };
  return grants;
}

// Whether the access-control plugin lets `participant` create a writer (reader) of T: it
// refuses, at creation, an endpoint the role's grant lacks.
template <class T>
std::pair<bool, bool> MayWriteAndRead(Participant& participant) {
  std::pair<bool, bool> may{true, true};
  try {
    (void)participant.MakeWriter<T>();
  } catch (const std::runtime_error& e) {
    may.first = false;
    EXPECT_NE(std::string(e.what()).find("have the grant"), std::string::npos) << e.what();
  }
  try {
    (void)participant.MakeReader<T>();
  } catch (const std::runtime_error&) { may.second = false; }
  return may;
}

template <class T>
void ExpectGrant(Participant& participant, const Grants& grants) {
  const std::string topic = std::string(TopicTraits<T>::kName).substr(sizeof("quadmpc/") - 1);
  const auto listed = [&topic](const std::vector<std::string>& topics) {
    return std::find(topics.begin(), topics.end(), topic) != topics.end();
  };
  const auto [may_write, may_read] = MayWriteAndRead<T>(participant);
  EXPECT_EQ(may_write, listed(grants.writes)) << "role " << grants.role << " writing " << topic;
  EXPECT_EQ(may_read, listed(grants.reads)) << "role " << grants.role << " reading " << topic;
}

// Every role against every quadmpc topic, asked of the plugin itself.
TEST_F(SecureProfile, EachRoleWritesAndReadsExactlyWhatItsJobNeeds) {
  for (const Grants& grants : ExpectedGrants()) {
    Participant participant(Secure(grants.role), "security_test_grants_" + grants.role);
    ExpectGrant<msg::RobotState>(participant, grants);
    ExpectGrant<msg::SensorState>(participant, grants);
    ExpectGrant<msg::GaitCommand>(participant, grants);
    ExpectGrant<msg::JointCommand>(participant, grants);
    ExpectGrant<msg::FootForces>(participant, grants);
    ExpectGrant<msg::ControllerStatus>(participant, grants);
    ExpectGrant<msg::EStop>(participant, grants);
    ExpectGrant<msg::BridgeStatus>(participant, grants);
  }
}

// The bridge's robot side, the robot's own DDS network, is plain DDS whatever our side's
// profile: a Go2 speaks no DDS Security.
TEST_F(SecureProfile, TheRobotNetworkIsPlain) {
  DdsOptions ours = Secure("bridge");
  ours.interfaces = "127.0.0.1";
  const DdsOptions robot = RobotNetworkOptions(ours, 7);
  EXPECT_EQ(robot.profile, "loopback");
  EXPECT_EQ(robot.domain, 7);
  EXPECT_EQ(robot.interfaces, "127.0.0.1");
  EXPECT_TRUE(robot.role.empty());
  EXPECT_TRUE(robot.secure_dir.empty());
  EXPECT_EQ(RobotNetworkOptions(Plain(), 3).profile, "loopback");
  Participant robot_side(RobotNetworkOptions(Secure("bridge"), testing::TestDomainId()),
                         "security_test_robot_network");
  EXPECT_FALSE(robot_side.secure());
}

TEST_F(SecureProfile, MissingFilesAndRolesAreClearErrors) {
  DdsOptions options = Secure("sim");
  options.secure_dir = *temp_dir_ + "/nothing_here";
  try {
    Participant p(options, "security_test_missing");
    ADD_FAILURE() << "a participant started without its certificate";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("nothing_here/ca_cert.pem, which does not exist"), std::string::npos)
        << what;
    EXPECT_NE(what.find("./quadmpc secure init"), std::string::npos) << what;
  }
  options = Secure("");
  try {
    Participant p(options, "security_test_no_role");
    ADD_FAILURE() << "a participant started without a role";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("the role must be"), std::string::npos) << e.what();
  }
  options = Secure("robot_bridge");  // no identity of that name
  try {
    Participant p(options, "security_test_unknown_role");
    ADD_FAILURE() << "a participant started with an unknown role";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("robot_bridge_cert.pem, which does not exist"),
              std::string::npos)
        << e.what();
  }
}

// Runs `command` with stderr into a file; returns {exit status, stderr}.
std::pair<int, std::string> RunCapturingStderr(const std::string& command, const std::string& log) {
  const int status = std::system((command + " 2>" + log).c_str());
  std::ifstream in(log);
  std::stringstream text;
  text << in.rdbuf();
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, text.str()};
}

TEST_F(SecureProfile, InitRefusesAnExistingDirAndNeedsOpenssl) {
  const std::string log = *temp_dir_ + "/init_errors.log";
  auto [status, err] =
      RunCapturingStderr(std::string(QUADMPC_SECURE_INIT) + " " + SecureDir(), log);
  EXPECT_NE(status, 0);
  EXPECT_NE(err.find("exists; refusing to overwrite its keys (add --force"), std::string::npos)
      << err;
  std::tie(status, err) = RunCapturingStderr(
      "PATH=/nonexistent /bin/bash " + std::string(QUADMPC_SECURE_INIT) + " " + *temp_dir_ + "/new",
      log);
  EXPECT_NE(status, 0);
  EXPECT_NE(err.find("needs openssl, which is not installed"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(*temp_dir_ + "/new")) << "nothing made without openssl";
}

// What a process on this machine with CAP_NET_RAW sees on lo: under the plain loopback
// profile the marker and the topic name are in the packets (the capture works); under the
// secure profile neither is. Only the messages our two participants send count (by GUID
// prefix): another program of this machine may use the same domain.
TEST_F(SecureProfile, PayloadIsNotInPlainOnTheWire) {
  const int domain = testing::TestDomainId();
  const std::string topic = "quadmpc/robot_state";
  struct Seen {
    int packets = 0, marker = 0, topic = 0, handshake = 0;
  };
  const auto run = [&](const DdsOptions& writer_options, const DdsOptions& reader_options) {
    testing::WireCapture capture(domain);
    if (!capture.ok()) return std::optional<Seen>();
    const double marker = Marker();
    {
      Participant sim(writer_options, "security_test_wire_sim");
      Participant service(reader_options, "security_test_wire_service");
      capture.KeepSenders({GuidPrefix(sim), GuidPrefix(service)});
      auto writer = sim.MakeWriter<msg::RobotState>();
      auto reader = service.MakeReader<msg::RobotState>();
      EXPECT_TRUE(writer.WaitForMatch(kMatchTimeout));
      EXPECT_TRUE(Exchange(writer, reader, marker, milliseconds(5000)).has_value());
      for (int i = 0; i < 20; ++i) EXPECT_TRUE(writer.Write(StateWith(marker, 100 + i)));
      std::this_thread::sleep_for(milliseconds(200));
    }
    capture.Stop();
    Seen seen;
    seen.packets = static_cast<int>(capture.packets().size());
    seen.marker = capture.CountContaining(BytesOf(marker));
    seen.topic = capture.CountContaining(topic);
    // The authentication handshake carries the permissions document (c.perm, signed, not
    // secret): its topic names are there by design. Count them apart.
    seen.handshake = capture.CountContaining("<permissions>");
    return std::optional<Seen>(seen);
  };
  {
    testing::WireCapture probe(domain);
    if (!probe.ok()) GTEST_SKIP() << "cannot capture on lo: " << probe.error();
  }
  const auto plain = run(Plain(), Plain());
  const auto secure = run(Secure("sim"), Secure("service"));
  ASSERT_TRUE(plain.has_value() && secure.has_value());
  std::printf(
      "wire (lo, domain %d): plain %d packets, marker in %d, topic name in %d; "
      "secure %d packets, marker in %d, topic name in %d (%d handshake packets "
      "carrying the permissions document)\n",
      domain, plain->packets, plain->marker, plain->topic, secure->packets, secure->marker,
      secure->topic, secure->handshake);
  EXPECT_GT(plain->marker, 0) << "the capture does not see the plain payload";
  EXPECT_GT(plain->topic, 0) << "the capture does not see plain discovery";
  EXPECT_GT(secure->packets, 0);
  EXPECT_EQ(secure->marker, 0) << "the payload value is in plain on the wire";
  EXPECT_EQ(secure->topic - secure->handshake, 0)
      << "the topic name is in plain on the wire outside the handshake (discovery)";
}

// RobotState → JointCommand answering it (state_seq), the control loop's path, between two
// participants of this process over UDP on lo. Prints p50/p99; asserts only that every
// state was answered.
TEST_F(SecureProfile, RoundTripCost) {
  constexpr int kSamples = 400;
  const auto measure = [](const DdsOptions& sim_options, const DdsOptions& service_options) {
    Participant sim(sim_options, "security_test_rt_sim");
    Participant service(service_options, "security_test_rt_service");
    auto state_writer = sim.MakeWriter<msg::RobotState>();
    auto command_reader = sim.MakeReader<msg::JointCommand>();
    auto state_reader = service.MakeReader<msg::RobotState>();
    auto command_writer = service.MakeWriter<msg::JointCommand>();
    EXPECT_TRUE(state_writer.WaitForMatch(kMatchTimeout));
    EXPECT_TRUE(command_writer.WaitForMatch(kMatchTimeout));
    std::atomic<bool> stop{false};
    std::thread echo([&] {
      msg::RobotState state;
      msg::JointCommand command;
      while (!stop) {
        if (!state_reader.WaitForData(milliseconds(20)) || !state_reader.TakeLatest(&state))
          continue;
        command.state_seq(state.seq());
        EXPECT_TRUE(command_writer.Write(command));
      }
    });
    std::vector<double> us;
    msg::JointCommand answer;
    for (unsigned long long seq = 1; seq <= kSamples + 20; ++seq) {  // 20 warm-up
      const auto start = std::chrono::steady_clock::now();
      EXPECT_TRUE(state_writer.Write(StateWith(1.0, seq)));
      bool answered = false;
      while (!answered && std::chrono::steady_clock::now() - start < std::chrono::seconds(2)) {
        if (command_reader.WaitForData(milliseconds(100))) {
          while (command_reader.Take(&answer)) answered |= answer.state_seq() == seq;
        }
      }
      const double elapsed =
          std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start)
              .count();
      EXPECT_TRUE(answered) << "state " << seq << " unanswered";
      if (seq > 20) us.push_back(elapsed);
    }
    stop = true;
    echo.join();
    std::sort(us.begin(), us.end());
    return std::pair{us[us.size() / 2], us[us.size() * 99 / 100]};
  };
  const auto [plain50, plain99] = measure(Plain(), Plain());
  const auto [secure50, secure99] = measure(Secure("sim"), Secure("service"));
  std::printf(
      "RobotState -> JointCommand round trip over lo, %d samples: plain p50 %.0f us "
      "p99 %.0f us; secure p50 %.0f us p99 %.0f us\n",
      kSamples, plain50, plain99, secure50, secure99);
  RecordProperty("plain_p50_us", std::to_string(plain50));
  RecordProperty("secure_p50_us", std::to_string(secure50));
}

}  // namespace
}  // namespace quadmpc::dds
