// Every message type crosses a process boundary over real DDS (loopback profile):
// another process writes a sample whose every field is distinct, this one reads it back
// and compares field by field.
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>

#include <string>

#include <gtest/gtest.h>

#include "idl/dds/participant.h"
#include "tests/loopback/message_samples.h"
#include "tests/support/test_domain.h"

extern char** environ;

namespace quadmpc {
namespace {

/// The writer process, terminated when the test ends.
class Peer {
 public:
  Peer(const std::string& type, int domain, int seed) {
    const std::string domain_text = std::to_string(domain);
    const std::string seed_text = std::to_string(seed);
    const char* argv[] = {QUADMPC_ROUNDTRIP_PEER, type.c_str(), domain_text.c_str(),
                          seed_text.c_str(), nullptr};
    started_ = posix_spawn(&pid_, QUADMPC_ROUNDTRIP_PEER, nullptr, nullptr,
                           const_cast<char**>(argv), environ) == 0;
  }
  ~Peer() {
    if (!started_) return;
    kill(pid_, SIGTERM);
    int status = 0;
    waitpid(pid_, &status, 0);
  }
  bool started() const { return started_; }

 private:
  pid_t pid_ = 0;
  bool started_ = false;
};

template <class T>
void ExpectRoundTrip(const char* type_name) {
  const int seed = 7;
  dds::DdsOptions options;
  options.domain = testing::TestDomainId();
  options.profile = "loopback";
  dds::Participant participant(options, "roundtrip_reader");
  auto reader = participant.MakeReader<T>();
  Peer peer(type_name, options.domain, seed);
  ASSERT_TRUE(peer.started()) << "cannot start " << QUADMPC_ROUNDTRIP_PEER;

  T received;
  bool got = false;
  for (int i = 0; i < 100 && !got; ++i) {  // up to 10 s: discovery may miss a burst
    if (reader.WaitForData(std::chrono::milliseconds(100))) got = reader.Take(&received);
  }
  ASSERT_TRUE(got) << type_name << ": nothing received on domain " << options.domain
                   << " within 10 s (matched writers: " << reader.matched() << ")";
  const T expected = testing::MakeSample(static_cast<T*>(nullptr), seed);
  testing::ExpectFieldsEqual(received, expected);
  // The samples of two seeds differ in every field, so the comparison can fail.
  const T other = testing::MakeSample(static_cast<T*>(nullptr), seed + 1);
  EXPECT_FALSE(received == other);
}

TEST(RoundTrip, RobotState) { ExpectRoundTrip<msg::RobotState>("RobotState"); }
TEST(RoundTrip, SensorState) { ExpectRoundTrip<msg::SensorState>("SensorState"); }
TEST(RoundTrip, GaitCommand) { ExpectRoundTrip<msg::GaitCommand>("GaitCommand"); }
TEST(RoundTrip, JointCommand) { ExpectRoundTrip<msg::JointCommand>("JointCommand"); }
TEST(RoundTrip, FootForces) { ExpectRoundTrip<msg::FootForces>("FootForces"); }
TEST(RoundTrip, ControllerStatus) { ExpectRoundTrip<msg::ControllerStatus>("ControllerStatus"); }

}  // namespace
}  // namespace quadmpc
