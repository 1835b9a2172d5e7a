// quadmpc-service as a separate process over DDS (loopback profile, random domain); this
// test plays the lock-step sim: it publishes RobotStates and reads the JointCommands.
#include <algorithm>
#include <cmath>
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

/// The sim's side of the contract: a RobotState (or SensorState) writer and a
/// JointCommand reader.
class FakeSim {
 public:
  explicit FakeSim(bool sensors = false)
      : participant_(Options(), "service_loopback_sim"),
        command_reader_(participant_.MakeReader<msg::JointCommand>()) {
    if (sensors) {
      sensor_writer_ = participant_.MakeWriter<msg::SensorState>();
    } else {
      state_writer_ = participant_.MakeWriter<msg::RobotState>();
    }
  }

  static dds::DdsOptions Options() {
    dds::DdsOptions o;
    o.domain = testing::TestDomainId();
    o.profile = "loopback";
    return o;
  }

  bool WaitForService(milliseconds timeout) {
    const bool state = sensor_writer_.get() != nullptr ? sensor_writer_.WaitForMatch(timeout)
                                                       : state_writer_.WaitForMatch(timeout);
    return state && command_reader_.WaitForMatch(timeout);
  }

  /// Publishes `state`, then returns the first JointCommand answering it (state_seq ==
  /// its seq), or nullopt after `timeout`. Republishes every 50 ms meanwhile, as the sim
  /// does, so the first exchange does not depend on discovery having finished both ways.
  template <class State>
  std::optional<msg::JointCommand> Exchange(const State& state, milliseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    msg::JointCommand c;
    while (std::chrono::steady_clock::now() < deadline) {
      if (!Write(state)) return std::nullopt;
      const auto resend_at = std::chrono::steady_clock::now() + milliseconds(50);
      while (std::chrono::steady_clock::now() < resend_at) {
        if (command_reader_.Take(&c) && c.state_seq() == state.seq()) return c;
        command_reader_.WaitForData(milliseconds(5));
      }
    }
    return std::nullopt;
  }

  /// Publishes states seq first.. at 500 Hz (stamps 0.002 s apart, lying, as the real-time
  /// sim would) for `count` periods, taking the answers as they come; returns the largest
  /// kd of any answer (0 while the controller is passive, > 0 once it damps).
  double Stream(std::uint64_t first, int count, double kd_so_far,
                std::vector<msg::JointCommand>* got);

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
  bool Write(const msg::RobotState& s) { return state_writer_.Write(s); }
  bool Write(const msg::SensorState& s) { return sensor_writer_.Write(s); }

  dds::Participant participant_;
  dds::Writer<msg::RobotState> state_writer_;
  dds::Writer<msg::SensorState> sensor_writer_;
  dds::Reader<msg::JointCommand> command_reader_;
};

msg::RobotState LyingState(std::uint64_t seq, double t);

double FakeSim::Stream(std::uint64_t first, int count, double kd,
                       std::vector<msg::JointCommand>* got) {
  msg::JointCommand c;
  auto next = std::chrono::steady_clock::now();
  for (std::uint64_t seq = first; seq < first + count; ++seq) {
    EXPECT_TRUE(state_writer_.Write(LyingState(seq, 0.002 * static_cast<double>(seq))));
    next += milliseconds(2);
    std::this_thread::sleep_until(next);
    while (command_reader_.Take(&c)) {
      for (double k : c.kd()) kd = std::max(kd, k);
      got->push_back(c);
    }
  }
  return kd;
}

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

/// What the A1's sensors read lying on the ground at rest, at time t.
msg::SensorState LyingSensors(std::uint64_t seq, double t) {
  const msg::RobotState truth = LyingState(seq, t);
  msg::SensorState s;
  s.seq(seq);
  s.stamp(t);
  s.sim_session(truth.sim_session());
  s.imu_orientation(truth.orientation());
  // A real IMU is never bit-identical twice (a repeating one is stuck): a little noise.
  s.imu_gyro({1e-4 * static_cast<double>(seq % 7), 0.0, 0.0});
  s.imu_accel(truth.imu_accel());
  s.q(truth.q());
  s.foot_force_raw({100.0, 100.0, 100.0, 100.0});  // 20 N at the default 0.2 N/count
  return s;
}

/// The newest ControllerStatus answering state `seq`, waiting up to 5 s.
msg::ControllerStatus StatusOf(dds::Reader<msg::ControllerStatus>* reader, std::uint64_t seq) {
  msg::ControllerStatus status, latest;
  const auto deadline = std::chrono::steady_clock::now() + milliseconds(5000);
  while (std::chrono::steady_clock::now() < deadline && latest.state_seq() < seq) {
    while (reader->Take(&status)) latest = status;
    reader->WaitForData(milliseconds(10));
  }
  return latest;
}

// The default source: SensorState through the estimator. The estimate starts where the
// legs put the trunk, converges, and bad sensor samples are rejected and counted.
TEST(ServiceLoopback, SensorStateIsEstimatedAndBadSamplesAreRejected) {
  FakeSim sim(/*sensors=*/true);
  dds::Participant monitor(FakeSim::Options(), "service_loopback_monitor");
  auto status_reader = monitor.MakeReader<msg::ControllerStatus>();
  testing::ChildProcess service(
      {QUADMPC_SERVICE_BINARY, "--domain", std::to_string(testing::TestDomainId()), "--profile",
       "loopback", "--report-period", "0", "--estimation", "sensors"},
      testing::EnvironmentWith({}, {"QUADMPC_DDS_DROP_PERCENT"}),
      ::testing::TempDir() + "service_loopback_sensors.log");
  ASSERT_TRUE(service.started());
  ASSERT_TRUE(sim.WaitForService(milliseconds(20000))) << service.Output();
  std::uint64_t seq = 1;
  for (; seq <= 150; ++seq) {
    ASSERT_TRUE(
        sim.Exchange(LyingSensors(seq, 0.002 * static_cast<double>(seq)), milliseconds(20000))
            .has_value())
        << "no answer to sensor state " << seq << "\n"
        << service.Output();
  }
  msg::ControllerStatus status = StatusOf(&status_reader, seq - 1);
  ASSERT_EQ(status.state_seq(), seq - 1) << service.Output();
  EXPECT_EQ(status.estimation_source(), msg::ESTIMATION_SENSORS);
  EXPECT_EQ(status.estimator_health(), msg::ESTIMATOR_OK) << "0.3 s after the start";
  EXPECT_GT(status.estimated_position()[2], 0.0);
  EXPECT_LT(status.estimated_position()[2], 0.4);
  EXPECT_LT(std::abs(status.estimated_velocity()[0]), 0.01);
  EXPECT_TRUE(status.contact_believed()[0]) << "20 N on a foot the plan has down";

  msg::SensorState bad = LyingSensors(seq, 0.002 * static_cast<double>(seq));
  bad.imu_accel({std::nan(""), 0.0, 9.81});
  ASSERT_TRUE(sim.Exchange(bad, milliseconds(20000)).has_value())
      << "a rejected sample is answered";
  ++seq;
  bad = LyingSensors(seq, 0.002 * static_cast<double>(seq));
  bad.imu_orientation({0.5, 0.0, 0.0, 0.0});  // not a unit quaternion
  ASSERT_TRUE(sim.Exchange(bad, milliseconds(20000)).has_value());
  status = StatusOf(&status_reader, seq);
  EXPECT_EQ(status.rejections()[msg::REJECT_NON_FINITE], 1u);
  EXPECT_EQ(status.rejections()[msg::REJECT_BAD_QUATERNION], 1u);
  EXPECT_NE(service.Output().find("SensorState seq"), std::string::npos) << service.Output();
}

TEST(ServiceLoopback, AnswersARepeatedStateAgainWithoutStepping) {
  FakeSim sim;
  testing::ChildProcess service(
      {QUADMPC_SERVICE_BINARY, "--domain", std::to_string(testing::TestDomainId()), "--profile",
       "loopback", "--report-period", "0", "--estimation", "ground_truth"},
      testing::EnvironmentWith({}, {"QUADMPC_DDS_DROP_PERCENT"}),
      ::testing::TempDir() + "service_loopback_service.log");
  ASSERT_TRUE(service.started());
  ASSERT_TRUE(sim.WaitForService(milliseconds(20000))) << service.Output();

  const std::optional<msg::JointCommand> first =
      sim.Exchange(LyingState(1, 0.0), milliseconds(20000));
  ASSERT_TRUE(first.has_value()) << "no answer to state 1\n" << service.Output();
  (void)sim.Drain(milliseconds(200));  // answers to the republished copies, if any

  // The same state again (a lock-step sim's resend): the same answer, not a new step.
  const std::optional<msg::JointCommand> again =
      sim.Exchange(LyingState(1, 0.0), milliseconds(5000));
  ASSERT_TRUE(again.has_value()) << "a repeated state must be answered again\n" << service.Output();
  EXPECT_EQ(again->seq(), first->seq()) << "the controller did not step for the repeat";
  EXPECT_EQ(again->q_des(), first->q_des());
  EXPECT_EQ(again->kp(), first->kp());
  EXPECT_EQ(again->kd(), first->kd());
  EXPECT_EQ(again->tau_ff(), first->tau_ff());
  (void)sim.Drain(milliseconds(200));

  // The next state is a new step: a new answer.
  const std::optional<msg::JointCommand> next =
      sim.Exchange(LyingState(2, 0.002), milliseconds(5000));
  ASSERT_TRUE(next.has_value()) << service.Output();
  EXPECT_GT(next->seq(), first->seq());

  // A state older than the last one is ignored: no answer for it.
  (void)sim.Drain(milliseconds(200));
  EXPECT_FALSE(sim.Exchange(LyingState(1, 0.0), milliseconds(500)).has_value());
}

// The motor layer (sim, bridge) counts the JointCommands it refuses in RobotState: when
// that count keeps rising our commands do not take effect, which is a fault, and after 25
// in a row the controller damps.
TEST(ServiceLoopback, CommandsTheMotorLayerRefusesAreAFaultThenDamp) {
  FakeSim sim;
  dds::Participant monitor(FakeSim::Options(), "service_loopback_monitor");
  auto status_reader = monitor.MakeReader<msg::ControllerStatus>();
  testing::ChildProcess service(
      {QUADMPC_SERVICE_BINARY, "--domain", std::to_string(testing::TestDomainId()), "--profile",
       "loopback", "--report-period", "0", "--estimation", "ground_truth"},
      testing::EnvironmentWith({}, {"QUADMPC_DDS_DROP_PERCENT"}),
      ::testing::TempDir() + "service_loopback_refused.log");
  ASSERT_TRUE(service.started());
  ASSERT_TRUE(sim.WaitForService(milliseconds(20000))) << service.Output();
  double kd_accepted = 0.0, kd_refused = 0.0;
  for (std::uint64_t seq = 1; seq <= 60; ++seq) {
    msg::RobotState state = LyingState(seq, 0.002 * static_cast<double>(seq));
    state.rejected_commands(seq > 10 ? static_cast<uint32_t>(seq - 10) : 0);
    const std::optional<msg::JointCommand> c = sim.Exchange(state, milliseconds(20000));
    ASSERT_TRUE(c.has_value()) << "no answer to state " << seq << "\n" << service.Output();
    double& kd = seq <= 10 ? kd_accepted : kd_refused;
    for (double k : c->kd()) kd = std::max(kd, k);
  }
  EXPECT_EQ(kd_accepted, 0.0) << "passive while the commands are accepted";
  EXPECT_GT(kd_refused, 0.0) << "damping once the motor layer kept refusing";
  msg::ControllerStatus status, latest;
  bool any = false;
  const auto deadline = std::chrono::steady_clock::now() + milliseconds(5000);
  while (std::chrono::steady_clock::now() < deadline && !(any && latest.state_seq() == 60)) {
    while (status_reader.Take(&status)) {
      latest = status;
      any = true;
    }
    status_reader.WaitForData(milliseconds(10));
  }
  ASSERT_TRUE(any) << service.Output();
  EXPECT_EQ(latest.fault(), msg::FAULT_COMMANDS_REFUSED);
  EXPECT_GE(latest.commands_refused(), 49u);
  EXPECT_NE(service.Output().find("the motor layer refused our JointCommands"), std::string::npos)
      << service.Output();
}

// ControllerStatus reports the command as applied (after clamping), and counts each
// clamped command once, however many ticks it is in force.
TEST(ServiceLoopback, StatusShowsTheAppliedCommandAndCountsEachClampOnce) {
  FakeSim sim;
  dds::Participant operator_side(FakeSim::Options(), "service_loopback_operator");
  auto command_writer = operator_side.MakeWriter<msg::GaitCommand>();
  auto status_reader = operator_side.MakeReader<msg::ControllerStatus>();
  testing::ChildProcess service(
      {QUADMPC_SERVICE_BINARY, "--domain", std::to_string(testing::TestDomainId()), "--profile",
       "loopback", "--report-period", "0", "--estimation", "ground_truth"},
      testing::EnvironmentWith({}, {"QUADMPC_DDS_DROP_PERCENT"}),
      ::testing::TempDir() + "service_loopback_applied.log");
  ASSERT_TRUE(service.started());
  ASSERT_TRUE(sim.WaitForService(milliseconds(20000))) << service.Output();
  ASSERT_TRUE(command_writer.WaitForMatch(milliseconds(20000))) << service.Output();
  msg::GaitCommand command;
  command.seq(1);
  command.mode(msg::MODE_STAND);
  command.vx(0.3);
  command.yaw_rate(100.0);  // beyond the limit (2.5 rad/s): clamped
  command.body_height(0.27);
  ASSERT_TRUE(command_writer.Write(command));
  command_writer.get()->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(5, 0));
  for (std::uint64_t seq = 1; seq <= 20; ++seq) {
    ASSERT_TRUE(sim.Exchange(LyingState(seq, 0.002 * static_cast<double>(seq)), milliseconds(20000))
                    .has_value())
        << service.Output();
  }
  msg::ControllerStatus status, latest;
  const auto deadline = std::chrono::steady_clock::now() + milliseconds(5000);
  while (std::chrono::steady_clock::now() < deadline && latest.state_seq() != 20) {
    while (status_reader.Take(&status)) latest = status;
    status_reader.WaitForData(milliseconds(10));
  }
  ASSERT_EQ(latest.state_seq(), 20u) << service.Output();
  EXPECT_DOUBLE_EQ(latest.vx(), 0.3);
  EXPECT_DOUBLE_EQ(latest.body_height(), 0.27);
  EXPECT_GT(latest.yaw_rate(), 0.0);
  EXPECT_LT(latest.yaw_rate(), 100.0) << "clamped to the limit";
  EXPECT_TRUE(latest.command_clamped());
  EXPECT_EQ(latest.clamped_commands(), 1u) << "one command clamped, 20 ticks in force";
}

TEST(ServiceLoopback, RealTimeRidesThroughAShortGapAndDampsAfterTheStaleTimeout) {
  // Real time, default stale timeout (0.25 s): states stop for 0.1 s (the sim held up by
  // the OS) -> no damp; states stop for 1 s -> damp (kd only), said in the log.
  FakeSim sim;
  testing::ChildProcess service(
      {QUADMPC_SERVICE_BINARY, "--domain", std::to_string(testing::TestDomainId()), "--profile",
       "loopback", "--report-period", "0", "--realtime", "--estimation", "ground_truth"},
      testing::EnvironmentWith({}, {"QUADMPC_DDS_DROP_PERCENT"}),
      ::testing::TempDir() + "service_loopback_stale.log");
  ASSERT_TRUE(service.started());
  ASSERT_TRUE(sim.WaitForService(milliseconds(20000))) << service.Output();
  ASSERT_TRUE(sim.Exchange(LyingState(1, 0.002), milliseconds(20000)).has_value())
      << service.Output();
  EXPECT_NE(service.Output().find("stale after 0.250 s"), std::string::npos) << service.Output();

  std::vector<msg::JointCommand> answers;
  double kd = sim.Stream(2, 150, 0.0, &answers);
  std::this_thread::sleep_for(milliseconds(100));  // a short gap
  kd = sim.Stream(152, 150, kd, &answers);
  EXPECT_GT(answers.size(), 100u) << "the service answered the stream\n" << service.Output();
  EXPECT_EQ(kd, 0.0) << "a 0.1 s gap is ridden through: passive, never damped\n"
                     << service.Output();
  EXPECT_EQ(service.Output().find("damping"), std::string::npos) << service.Output();

  std::this_thread::sleep_for(milliseconds(1000));  // a long one
  const std::vector<msg::JointCommand> during = sim.Drain(milliseconds(200));
  double damp_kd = 0.0;
  for (const msg::JointCommand& c : during) {
    for (double k : c.kd()) damp_kd = std::max(damp_kd, k);
  }
  EXPECT_GT(damp_kd, 0.0) << "silence beyond the stale timeout: damp\n" << service.Output();
  EXPECT_NE(service.Output().find("no RobotState for 0.250 s: damping"), std::string::npos)
      << service.Output();
}

TEST(ServiceLoopback, RealTimeServiceHeldUpItselfDoesNotDamp) {
  // The OS holds the service up for 0.5 s (SIGSTOP), longer than its stale timeout, while
  // the states keep coming: when it runs again they are there, so it must not damp.
  FakeSim sim;
  testing::ChildProcess service(
      {QUADMPC_SERVICE_BINARY, "--domain", std::to_string(testing::TestDomainId()), "--profile",
       "loopback", "--report-period", "0", "--realtime", "--estimation", "ground_truth"},
      testing::EnvironmentWith({}, {"QUADMPC_DDS_DROP_PERCENT"}),
      ::testing::TempDir() + "service_loopback_held_up.log");
  ASSERT_TRUE(service.started());
  ASSERT_TRUE(sim.WaitForService(milliseconds(20000))) << service.Output();
  ASSERT_TRUE(sim.Exchange(LyingState(1, 0.002), milliseconds(20000)).has_value())
      << service.Output();

  std::vector<msg::JointCommand> answers;
  double kd = sim.Stream(2, 150, 0.0, &answers);
  kill(service.pid(), SIGSTOP);
  kd = sim.Stream(152, 250, kd, &answers);  // 0.5 s of states the service cannot take yet
  kill(service.pid(), SIGCONT);
  const std::size_t before_resume = answers.size();
  kd = sim.Stream(402, 150, kd, &answers);
  EXPECT_GT(answers.size(), before_resume) << "answering again after the stall\n"
                                           << service.Output();
  EXPECT_EQ(kd, 0.0) << "held up itself, the service did not damp\n" << service.Output();
  EXPECT_EQ(service.Output().find("damping"), std::string::npos) << service.Output();
}

}  // namespace
}  // namespace quadmpc::node
