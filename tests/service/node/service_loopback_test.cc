// quadmpc-service as a separate process over DDS (loopback profile, random domain); this
// test plays the lock-step sim: it publishes RobotStates and reads the JointCommands.
#include <chrono>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "idl/dds/participant.h"
#include "tests/support/child_process.h"
#include "tests/support/test_domain.h"

namespace quadmpc::node {
namespace {

using std::chrono::milliseconds;

/// The sim's side of the contract: a RobotState writer and a JointCommand reader.
class FakeSim {
 public:
  FakeSim()
      : participant_(Options(), "service_loopback_sim"),
        state_writer_(participant_.MakeWriter<msg::RobotState>()),
        command_reader_(participant_.MakeReader<msg::JointCommand>()) {}

  static dds::DdsOptions Options() {
    dds::DdsOptions o;
    o.domain = testing::TestDomainId();
    o.profile = "loopback";
    return o;
  }

  bool WaitForService(milliseconds timeout) {
    return state_writer_.WaitForMatch(timeout) && command_reader_.WaitForMatch(timeout);
  }

  /// Publishes `state`, then returns the first JointCommand answering it (state_seq ==
  /// its seq), or nullopt after `timeout`. Republishes every 50 ms meanwhile, as the sim
  /// does, so the first exchange does not depend on discovery having finished both ways.
  std::optional<msg::JointCommand> Exchange(const msg::RobotState& state, milliseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    msg::JointCommand c;
    while (std::chrono::steady_clock::now() < deadline) {
      if (!state_writer_.Write(state)) return std::nullopt;
      const auto resend_at = std::chrono::steady_clock::now() + milliseconds(50);
      while (std::chrono::steady_clock::now() < resend_at) {
        if (command_reader_.Take(&c) && c.state_seq() == state.seq()) return c;
        command_reader_.WaitForData(milliseconds(5));
      }
    }
    return std::nullopt;
  }

  /// Every JointCommand that arrives within `window`.
  std::vector<msg::JointCommand> Drain(milliseconds window) {
    std::vector<msg::JointCommand> out;
    const auto deadline = std::chrono::steady_clock::now() + window;
    msg::JointCommand c;
    while (std::chrono::steady_clock::now() < deadline) {
      while (command_reader_.Take(&c)) out.push_back(c);
      command_reader_.WaitForData(milliseconds(5));
    }
    return out;
  }

 private:
  dds::Participant participant_;
  dds::Writer<msg::RobotState> state_writer_;
  dds::Reader<msg::JointCommand> command_reader_;
};

/// The A1 lying on the ground at rest, at sim time t.
msg::RobotState LyingState(std::uint64_t seq, double t) {
  msg::RobotState s;
  s.seq(seq);
  s.stamp(t);
  s.sim_session(0x5eed);
  s.position({0.0, 0.0, 0.06});
  s.orientation({1.0, 0.0, 0.0, 0.0});
  s.q({0.0, 1.1, -2.7, 0.0, 1.1, -2.7, 0.0, 1.1, -2.7, 0.0, 1.1, -2.7});
  s.foot_contact({true, true, true, true});
  s.imu_accel({0.0, 0.0, 9.81});
  return s;
}

TEST(ServiceLoopback, AnswersARepeatedStateAgainWithoutStepping) {
  FakeSim sim;
  testing::ChildProcess service(
      {QUADMPC_SERVICE_BINARY, "--domain", std::to_string(testing::TestDomainId()), "--profile",
       "loopback", "--report-period", "0"},
      testing::EnvironmentWith({}, {"QUADMPC_DDS_DROP_PERCENT"}),
      ::testing::TempDir() + "service_loopback_service.log");
  ASSERT_TRUE(service.started());
  ASSERT_TRUE(sim.WaitForService(milliseconds(20000))) << service.Output();

  const std::optional<msg::JointCommand> first = sim.Exchange(LyingState(1, 0.0), milliseconds(20000));
  ASSERT_TRUE(first.has_value()) << "no answer to state 1\n" << service.Output();
  (void)sim.Drain(milliseconds(200));  // answers to the republished copies, if any

  // The same state again (a lock-step sim's resend): the same answer, not a new step.
  const std::optional<msg::JointCommand> again = sim.Exchange(LyingState(1, 0.0), milliseconds(5000));
  ASSERT_TRUE(again.has_value()) << "a repeated state must be answered again\n" << service.Output();
  EXPECT_EQ(again->seq(), first->seq()) << "the controller did not step for the repeat";
  EXPECT_EQ(again->q_des(), first->q_des());
  EXPECT_EQ(again->kp(), first->kp());
  EXPECT_EQ(again->kd(), first->kd());
  EXPECT_EQ(again->tau_ff(), first->tau_ff());
  (void)sim.Drain(milliseconds(200));

  // The next state is a new step: a new answer.
  const std::optional<msg::JointCommand> next = sim.Exchange(LyingState(2, 0.002), milliseconds(5000));
  ASSERT_TRUE(next.has_value()) << service.Output();
  EXPECT_GT(next->seq(), first->seq());

  // A state older than the last one is ignored: no answer for it.
  (void)sim.Drain(milliseconds(200));
  EXPECT_FALSE(sim.Exchange(LyingState(1, 0.0), milliseconds(500)).has_value());
}

}  // namespace
}  // namespace quadmpc::node
