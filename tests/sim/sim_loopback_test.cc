// quadmpc-sim as a separate process over DDS (loopback profile, random domain), driven by
// a tiny PD client in this test process: lock-step, counters, watchdog, restart, SIGTERM,
// and the SensorState that comes with every RobotState.
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "idl/dds/participant.h"
#include "sim/plant/a1_plant.h"
#include "sim/sensors/sensor_settings.h"
#include "tests/support/child_process.h"
#include "tests/support/test_domain.h"

extern char** environ;

namespace quadmpc::sim {
namespace {

using std::chrono::milliseconds;

std::string UrdfPath() {
  const char* override_path = std::getenv("QUADMPC_TEST_URDF");
  return override_path != nullptr ? override_path : QUADMPC_SOURCE_DIR "/models/a1.urdf";
}

/// One quadmpc-sim process; SIGTERM and reaped on destruction unless Wait()ed.
class SimProcess {
 public:
  explicit SimProcess(std::vector<std::string> extra) {
    std::vector<std::string> args = {
        QUADMPC_SIM_BINARY, "--domain",        std::to_string(testing::TestDomainId()),
        "--profile",        "loopback",        "--urdf",
        UrdfPath(),         "--status-period", "0"};
    args.insert(args.end(), extra.begin(), extra.end());
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    started_ = posix_spawn(&pid_, QUADMPC_SIM_BINARY, nullptr, nullptr, argv.data(), environ) == 0;
  }
  ~SimProcess() {
    if (!started_ || reaped_) return;
    kill(pid_, SIGKILL);
    int status = 0;
    waitpid(pid_, &status, 0);
  }
  bool started() const { return started_; }
  void Terminate() { kill(pid_, SIGTERM); }
  /// Exit code, or nullopt if it did not exit normally within the timeout.
  std::optional<int> Wait(std::chrono::seconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < deadline) {
      int status = 0;
      if (waitpid(pid_, &status, WNOHANG) == pid_) {
        reaped_ = true;
        if (WIFEXITED(status)) return WEXITSTATUS(status);
        return std::nullopt;
      }
      std::this_thread::sleep_for(milliseconds(10));
    }
    return std::nullopt;
  }

 private:
  pid_t pid_ = 0;
  bool started_ = false;
  bool reaped_ = false;
};

/// The controller side: reads RobotState, answers with a stand-pose PD JointCommand;
/// with read_sensors it reads SensorState too.
class PdClient {
 public:
  explicit PdClient(bool read_sensors = false)
      : participant_(Options(), "sim_loopback_client"),
        state_reader_(participant_.MakeReader<msg::RobotState>()),
        command_writer_(participant_.MakeWriter<msg::JointCommand>()) {
    if (read_sensors) sensor_reader_.emplace(participant_.MakeReader<msg::SensorState>());
  }

  /// The SensorState with this seq (older ones skipped), or nullopt after `timeout`. In
  /// lock-step the sim waits for the answer, so the newest SensorState is that of the
  /// state being answered.
  std::optional<msg::SensorState> SensorStateFor(std::uint64_t seq, milliseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    msg::SensorState s;
    while (std::chrono::steady_clock::now() < deadline) {
      while (sensor_reader_->Take(&s)) {
        if (s.seq() == seq) return s;
      }
      sensor_reader_->WaitForData(milliseconds(20));
    }
    return std::nullopt;
  }

  static dds::DdsOptions Options() {
    dds::DdsOptions o;
    o.domain = testing::TestDomainId();
    o.profile = "loopback";
    return o;
  }

  /// The next new state, or nullopt after `timeout`. A lock-step resend of the last state
  /// is skipped; when that state was answered, the answer is
  /// written again, as the service does (the first answer can be written before our
  /// writer has discovered the sim's reader, and is then lost).
  std::optional<msg::RobotState> NextState(milliseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (std::chrono::steady_clock::now() < deadline) {
      const std::optional<msg::RobotState> s =
          NextSample(deadline - std::chrono::steady_clock::now());
      if (!s) break;
      if (last_ && s->sim_session() == last_->sim_session() && s->seq() <= last_->seq()) {
        if (last_answer_ && last_answer_->state_seq() == s->seq()) {
          EXPECT_TRUE(command_writer_.Write(*last_answer_));
        }
        continue;
      }
      last_ = s;
      return s;
    }
    return std::nullopt;
  }
  /// The next sample as it arrives, repeats included, or nullopt after `timeout`.
  std::optional<msg::RobotState> NextSample(std::chrono::nanoseconds timeout) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    msg::RobotState s;
    while (std::chrono::steady_clock::now() < deadline) {
      if (state_reader_.Take(&s)) return s;
      state_reader_.WaitForData(milliseconds(20));
    }
    return std::nullopt;
  }

  /// Answers `state` with the PD hold (optionally spoiled).
  void Answer(const msg::RobotState& state, bool spoil_with_negative_gain = false) {
    msg::JointCommand c;
    c.seq(++seq_);
    c.state_seq(state.seq());
    c.stamp(state.stamp());
    const JointVector q = JointPoseFromLeg(kStandJointPose);
    for (int j = 0; j < kNumJoints; ++j) {
      c.q_des()[j] = q[j];
      c.kp()[j] = 300.0;
      c.kd()[j] = 5.0;
    }
    if (spoil_with_negative_gain) c.kd()[4] = -1.0;
    last_answer_ = c;
    ASSERT_TRUE(command_writer_.Write(c));
  }

 private:
  dds::Participant participant_;
  dds::Reader<msg::RobotState> state_reader_;
  dds::Writer<msg::JointCommand> command_writer_;
  std::optional<dds::Reader<msg::SensorState>> sensor_reader_;
  std::uint64_t seq_ = 0;
  std::optional<msg::RobotState> last_;
  std::optional<msg::JointCommand> last_answer_;
};

/// Lock-step with sensors, for `periods` periods: the next RobotState, the SensorState of
/// the same seq, each(state, sensors), the answer. A missing sample fails the test.
void ForEachPeriod(
    PdClient& client, int periods,
    const std::function<void(const msg::RobotState&, const msg::SensorState&)>& each) {
  for (int i = 0; i < periods; ++i) {
    const std::optional<msg::RobotState> s = client.NextState(milliseconds(i == 0 ? 20000 : 5000));
    ASSERT_TRUE(s.has_value()) << "no state " << i + 1;
    const std::optional<msg::SensorState> m = client.SensorStateFor(s->seq(), milliseconds(5000));
    ASSERT_TRUE(m.has_value()) << "no SensorState with seq " << s->seq();
    each(*s, *m);
    if (::testing::Test::HasFatalFailure()) return;
    client.Answer(*s);
  }
}

TEST(SimLoopbackTest, LockStepAnswersEveryStateFor2000Periods) {
  PdClient client;
  SimProcess sim({"--mode", "lockstep", "--duration", "4.0", "--rate", "500"});
  ASSERT_TRUE(sim.started());
  std::uint64_t expected_seq = 1;
  std::uint32_t session = 0;
  msg::RobotState last;
  for (int i = 0; i < 2000; ++i) {
    const std::optional<msg::RobotState> s = client.NextState(milliseconds(i == 0 ? 20000 : 5000));
    ASSERT_TRUE(s.has_value()) << "no state " << expected_seq;
    ASSERT_EQ(s->seq(), expected_seq) << "states arrive in order, none lost";
    if (i == 0) {
      session = s->sim_session();
      EXPECT_NE(session, 0u);
      EXPECT_EQ(s->stamp(), 0.0);
    }
    ASSERT_EQ(s->sim_session(), session);
    EXPECT_NEAR(s->stamp(), 0.002 * i, 1e-9);
    ++expected_seq;
    client.Answer(*s, /*spoil_with_negative_gain=*/i == 1000);
    last = *s;
  }
  // Every state was answered in time; the one spoiled command was rejected.
  EXPECT_EQ(last.missed_commands(), 0u);
  EXPECT_EQ(last.rejected_commands(), 1u);
  EXPECT_EQ(last.watchdog_trips(), 0u);
  const double expected_height = 2 * 0.2 * std::cos(0.8) + 0.02;
  EXPECT_NEAR(last.position()[2], expected_height, 0.01);
  for (int leg = 0; leg < kNumLegs; ++leg) EXPECT_TRUE(last.foot_contact()[leg]);
  EXPECT_NEAR(last.imu_accel()[2], 9.81, 0.1);
  EXPECT_EQ(sim.Wait(std::chrono::seconds(10)), std::optional<int>(0)) << "exits after --duration";
}

TEST(SimLoopbackTest, LockStepPublishesAnUnansweredStateAgain) {
  // A lost answer costs a resend period, not a miss: the sim publishes the same state
  // again (same seq, same content) until it is answered or the timeout passes.
  PdClient client(/*read_sensors=*/true);
  SimProcess sim({"--mode", "lockstep", "--rate", "500", "--resend-period", "0.05",
                  "--command-timeout", "30", "--wait-readers", "2"});
  ASSERT_TRUE(sim.started());
  const std::optional<msg::RobotState> first = client.NextState(milliseconds(20000));
  ASSERT_TRUE(first.has_value());
  ASSERT_EQ(first->seq(), 1u);
  const std::optional<msg::SensorState> first_sensors =
      client.SensorStateFor(1, milliseconds(5000));
  ASSERT_TRUE(first_sensors.has_value());
  // Not answered: the same state comes again, within a few resend periods.
  const std::optional<msg::RobotState> again = client.NextSample(std::chrono::seconds(10));
  ASSERT_TRUE(again.has_value()) << "an unanswered state is published again";
  EXPECT_EQ(again->seq(), first->seq());
  EXPECT_EQ(again->sim_session(), first->sim_session());
  EXPECT_EQ(again->stamp(), first->stamp());
  EXPECT_EQ(again->q(), first->q());
  EXPECT_EQ(again->position(), first->position());
  // The SensorState comes again too, unchanged (not measured again).
  const std::optional<msg::SensorState> sensors_again =
      client.SensorStateFor(1, milliseconds(10000));
  ASSERT_TRUE(sensors_again.has_value()) << "the SensorState is published again with the state";
  EXPECT_TRUE(*sensors_again == *first_sensors);
  client.Answer(*again);
  const std::optional<msg::RobotState> next = client.NextState(milliseconds(5000));
  ASSERT_TRUE(next.has_value());
  EXPECT_EQ(next->seq(), 2u) << "answered: the sim stepped on";
  EXPECT_EQ(next->missed_commands(), 0u) << "a resend is not a miss";
  sim.Terminate();
  EXPECT_EQ(sim.Wait(std::chrono::seconds(10)), std::optional<int>(0));
}

TEST(SimLoopbackTest, WatchdogDampsWhenTheClientStopsAndRecoversWhenItReturns) {
  // 100 Hz: 50 ms of sim time without a command is 5 periods. The lock-step timeout is
  // generous (0.25 s wall) so that a loaded machine never misses a period by accident.
  PdClient client;
  SimProcess sim({"--mode", "lockstep", "--rate", "100", "--command-timeout", "0.25"});
  ASSERT_TRUE(sim.started());
  std::optional<msg::RobotState> s;
  for (int i = 0; i < 50; ++i) {  // 0.5 s of normal lock-step
    s = client.NextState(milliseconds(i == 0 ? 20000 : 5000));
    ASSERT_TRUE(s.has_value());
    client.Answer(*s);
  }
  ASSERT_EQ(s->missed_commands(), 0u);
  EXPECT_EQ(s->watchdog_trips(), 0u);
  // Stop answering. The last command was applied at state k; the step at t_k + 50 ms is
  // the first in damping, during the period after state k + 5, so state k + 6 reports it.
  int silent = 0;
  while (silent < 50) {
    s = client.NextState(milliseconds(5000));
    ASSERT_TRUE(s.has_value());
    ++silent;
    if (s->watchdog_trips() > 0) break;
  }
  EXPECT_EQ(s->watchdog_trips(), 1u);
  EXPECT_EQ(silent, 6) << "the watchdog waits 50 ms of sim time";
  EXPECT_EQ(s->missed_commands(), 5u);
  // A few more silent periods under damping, then answer again.
  for (int i = 0; i < 3; ++i) ASSERT_TRUE((s = client.NextState(milliseconds(5000))).has_value());
  const std::uint32_t missed_before_return = s->missed_commands();
  EXPECT_EQ(missed_before_return, 8u);
  client.Answer(*s);
  for (int i = 0; i < 100; ++i) {
    s = client.NextState(milliseconds(5000));
    ASSERT_TRUE(s.has_value());
    client.Answer(*s);
  }
  EXPECT_EQ(s->watchdog_trips(), 1u) << "recovered: no further trips";
  EXPECT_EQ(s->missed_commands(), missed_before_return) << "every state answered again";
  const double expected_height = 2 * 0.2 * std::cos(0.8) + 0.02;
  EXPECT_NEAR(s->position()[2], expected_height, 0.01) << "standing again under PD";
  sim.Terminate();
  EXPECT_EQ(sim.Wait(std::chrono::seconds(10)), std::optional<int>(0)) << "clean exit on SIGTERM";
}

TEST(SimLoopbackTest, LockStepRunsAreBitIdentical) {
  auto run = [](std::vector<double>* out) {
    PdClient client;
    SimProcess sim(
        {"--mode", "lockstep", "--duration", "1.0", "--push", "t=0.3,fy=40,duration=0.1"});
    ASSERT_TRUE(sim.started());
    std::optional<msg::RobotState> s;
    for (int i = 0; i < 500; ++i) {
      s = client.NextState(milliseconds(i == 0 ? 20000 : 5000));
      ASSERT_TRUE(s.has_value());
      client.Answer(*s);
    }
    out->assign(s->q().begin(), s->q().end());
    out->insert(out->end(), s->position().begin(), s->position().end());
    out->insert(out->end(), s->tau().begin(), s->tau().end());
    EXPECT_EQ(sim.Wait(std::chrono::seconds(10)), std::optional<int>(0));
  };
  std::vector<double> a, b;
  run(&a);
  run(&b);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i], b[i]) << i;  // exact
  EXPECT_GT(std::abs(a[12 + 1]), 1e-3) << "the push moved the trunk sideways";
}

TEST(SimLoopbackTest, SensorStateComesWithEveryRobotStateOnePeriodLate) {
  // Default sensor model: the same seq, stamp, session and counters as the RobotState of
  // the period, the measurement of the period before (q within half an encoder step).
  PdClient client(/*read_sensors=*/true);
  SimProcess sim({"--mode", "lockstep", "--duration", "1.0", "--wait-readers", "2"});
  ASSERT_TRUE(sim.started());
  std::optional<msg::RobotState> previous;
  double max_q_error = 0.0, max_angle = 0.0;
  ForEachPeriod(client, 500, [&](const msg::RobotState& state, const msg::SensorState& sensors) {
    ASSERT_EQ(sensors.stamp(), state.stamp()) << "seq " << state.seq();
    ASSERT_EQ(sensors.sim_session(), state.sim_session());
    ASSERT_EQ(sensors.missed_commands(), state.missed_commands());
    ASSERT_EQ(sensors.rejected_commands(), state.rejected_commands());
    ASSERT_EQ(sensors.watchdog_trips(), state.watchdog_trips());
    const msg::RobotState& measured = previous ? *previous : state;  // the first carries its own
    for (int j = 0; j < kNumJoints; ++j) {
      max_q_error = std::max(max_q_error, std::abs(sensors.q()[j] - measured.q()[j]));
    }
    const Eigen::Quaterniond truth(measured.orientation()[0], measured.orientation()[1],
                                   measured.orientation()[2], measured.orientation()[3]);
    const Eigen::Quaterniond ahrs(sensors.imu_orientation()[0], sensors.imu_orientation()[1],
                                  sensors.imu_orientation()[2], sensors.imu_orientation()[3]);
    max_angle = std::max(
        max_angle, ((ahrs * truth.conjugate()).angularDistance(Eigen::Quaterniond::Identity())));
    for (int a = 0; a < 3; ++a) {
      ASSERT_NEAR(sensors.imu_accel()[a], measured.imu_accel()[a], 0.5)
          << "noise and bias, axis " << a;
      ASSERT_NEAR(sensors.imu_gyro()[a], measured.imu_gyro()[a], 0.05)
          << "noise and bias, axis " << a;
    }
    previous = state;
  });
  EXPECT_LE(max_q_error, 0.5 * SensorSettings{}.encoder_resolution + 1e-12)
      << "SensorState k carries the joints of period k - 1";
  EXPECT_GT(max_q_error, 0.0) << "quantized";
  EXPECT_LT(max_angle, 0.02) << "the AHRS is close to the truth";
  EXPECT_EQ(sim.Wait(std::chrono::seconds(10)), std::optional<int>(0));
}

TEST(SimLoopbackTest, PerfectSensorsWithoutDelayReportTheTruth) {
  PdClient client(/*read_sensors=*/true);
  SimProcess sim({"--mode", "lockstep", "--duration", "0.2", "--wait-readers", "2",
                  "--sensor-noise", "off", "--sensor-delay", "0"});
  ASSERT_TRUE(sim.started());
  ForEachPeriod(client, 100, [](const msg::RobotState& state, const msg::SensorState& sensors) {
    ASSERT_EQ(sensors.q(), state.q());
    ASSERT_EQ(sensors.qd(), state.qd());
    ASSERT_EQ(sensors.tau_est(), state.tau());
    ASSERT_EQ(sensors.imu_gyro(), state.imu_gyro());
    ASSERT_EQ(sensors.imu_accel(), state.imu_accel());
    for (int leg = 0; leg < 4; ++leg) {
      ASSERT_EQ(sensors.foot_force_raw()[leg],
                sim::SensorSettings{}.foot_force_gain * state.foot_normal_force()[leg])
          << "raw = the nominal gain × the normal force";
    }
    for (int c = 0; c < 4; ++c)
      ASSERT_NEAR(sensors.imu_orientation()[c], state.orientation()[c], 1e-12);  // imu_link = trunk
  });
  EXPECT_EQ(sim.Wait(std::chrono::seconds(10)), std::optional<int>(0));
}

TEST(SimLoopbackTest, SensorStreamRepeatsBitForBitForASeed) {
  auto run = [](const char* seed, std::vector<double>* out) {
    PdClient client(/*read_sensors=*/true);
    SimProcess sim(
        {"--mode", "lockstep", "--duration", "0.2", "--wait-readers", "2", "--sensor-seed", seed});
    ASSERT_TRUE(sim.started());
    ForEachPeriod(client, 100, [&](const msg::RobotState&, const msg::SensorState& m) {
      out->insert(out->end(), m.imu_orientation().begin(), m.imu_orientation().end());
      out->insert(out->end(), m.imu_gyro().begin(), m.imu_gyro().end());
      out->insert(out->end(), m.q().begin(), m.q().end());
      out->insert(out->end(), m.tau_est().begin(), m.tau_est().end());
      out->insert(out->end(), m.foot_force_raw().begin(), m.foot_force_raw().end());
    });
    EXPECT_EQ(sim.Wait(std::chrono::seconds(10)), std::optional<int>(0));
  };
  std::vector<double> a, b, c;
  run("5", &a);
  run("5", &b);
  run("6", &c);
  ASSERT_EQ(a.size(), b.size());
  ASSERT_EQ(a.size(), c.size());
  std::size_t same_as_a = 0, differ_from_a = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    same_as_a += a[i] == b[i];
    differ_from_a += a[i] != c[i];
  }
  EXPECT_EQ(same_as_a, a.size()) << "the same seed: bit-identical";
  EXPECT_GT(differ_from_a, a.size() / 2) << "another seed: another stream";
}

TEST(SimLoopbackTest, WaitReadersCountsRobotStateAndSensorStateReadersTogether) {
  // Two readers wanted: the client's RobotState reader alone does not start the sim; a
  // SensorState reader in another participant makes two.
  PdClient client;
  SimProcess sim({"--mode", "lockstep", "--duration", "0.1", "--wait-readers", "2"});
  ASSERT_TRUE(sim.started());
  EXPECT_FALSE(client.NextState(milliseconds(3000)).has_value())
      << "one reader of two: no stepping";
  dds::Participant sensors(PdClient::Options(), "sim_loopback_sensor_reader");
  // Only its being there matters (the sim's writer matching it), not what it reads.
  [[maybe_unused]] const auto sensor_reader = sensors.MakeReader<msg::SensorState>();
  for (int i = 0; i < 50; ++i) {
    const std::optional<msg::RobotState> s = client.NextState(milliseconds(i == 0 ? 20000 : 5000));
    ASSERT_TRUE(s.has_value()) << "a SensorState reader makes two: stepping, state " << i + 1;
    client.Answer(*s);
  }
  EXPECT_EQ(sim.Wait(std::chrono::seconds(10)), std::optional<int>(0));
}

TEST(SimLoopbackTest, EachStartHasANewSession) {
  std::vector<std::uint32_t> sessions;
  for (int run = 0; run < 2; ++run) {
    PdClient client;
    SimProcess sim({"--mode", "lockstep", "--duration", "0.01"});
    ASSERT_TRUE(sim.started());
    for (int i = 0; i < 5; ++i) {
      const std::optional<msg::RobotState> s =
          client.NextState(milliseconds(i == 0 ? 20000 : 5000));
      ASSERT_TRUE(s.has_value());
      if (i == 0) sessions.push_back(s->sim_session());
      client.Answer(*s);
    }
    EXPECT_EQ(sim.Wait(std::chrono::seconds(10)), std::optional<int>(0));
  }
  ASSERT_EQ(sessions.size(), 2u);
  EXPECT_NE(sessions[0], sessions[1]);
}

TEST(SimLoopbackTest, RealTimeModeRunsOnTheWallClock) {
  PdClient client;
  const auto t0 = std::chrono::steady_clock::now();
  SimProcess sim({"--mode", "realtime", "--duration", "1.0"});
  ASSERT_TRUE(sim.started());
  std::optional<msg::RobotState> s, last;
  while ((s = client.NextState(milliseconds(5000))).has_value()) {
    client.Answer(*s);
    last = s;
    if (s->stamp() >= 0.998 - 1e-9) break;
  }
  ASSERT_TRUE(last.has_value());
  EXPECT_EQ(sim.Wait(std::chrono::seconds(10)), std::optional<int>(0));
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_GE(wall, 1.0) << "1 s of sim time takes at least 1 s of wall time";
  EXPECT_NEAR(last->stamp(), 0.998, 1e-9);
}

TEST(SimLoopbackTest, RealTimeCountsUnansweredStatesAndHoldsThroughAShortSilence) {
  // Real time: a period that ends without an answer to its state is counted (as a
  // lock-step timeout is); a silence of 60 ms keeps the last command in force (the
  // watchdog's real-time default is 0.25 s), a silence of 0.6 s damps.
  PdClient client;
  SimProcess sim({"--mode", "realtime", "--duration", "3.0"});
  ASSERT_TRUE(sim.started());
  std::optional<msg::RobotState> s;
  // Answers until `until` (sim time); returns the last state.
  auto answer_until = [&](double until) {
    while ((s = client.NextState(milliseconds(20000))).has_value()) {
      client.Answer(*s);
      if (s->stamp() >= until) return true;
    }
    return false;
  };
  // Ignores states for `span` of sim time; returns how many it ignored.
  auto ignore_for = [&](double span) {
    int ignored = 0;
    const double from = s->stamp();
    while ((s = client.NextState(milliseconds(5000))).has_value()) {
      if (s->stamp() >= from + span) break;
      ++ignored;
    }
    return ignored;
  };
  ASSERT_TRUE(answer_until(0.4));
  const std::uint32_t missed_before = s->missed_commands();
  const int ignored = ignore_for(0.06);
  ASSERT_TRUE(s.has_value());
  client.Answer(*s);
  EXPECT_GE(ignored, 10) << "states arrived during 60 ms of sim time";
  EXPECT_GE(s->missed_commands() - missed_before, static_cast<std::uint32_t>(ignored))
      << "every state left unanswered is counted";
  ASSERT_TRUE(answer_until(1.0));
  EXPECT_EQ(s->watchdog_trips(), 0u) << "60 ms without a command: the last one held";
  EXPECT_GE(ignore_for(0.6), 10);
  ASSERT_TRUE(s.has_value());
  EXPECT_EQ(s->watchdog_trips(), 1u) << "0.6 s without a command: damped";
  ASSERT_TRUE(answer_until(2.99));
  EXPECT_EQ(sim.Wait(std::chrono::seconds(10)), std::optional<int>(0));
}

TEST(SimLoopbackTest, RealTimeSimThatWasHeldUpSlipsItsClockInsteadOfBursting) {
  // SIGSTOP holds the sim up for 0.3 s, as an OS stall would. It must not run the lost
  // 150 periods back to back (states nobody could answer in time): its clock moves on,
  // counted, so 1 s of sim time takes at least the 1.3 s of wall time.
  PdClient client;
  testing::ChildProcess sim(
      {QUADMPC_SIM_BINARY, "--domain", std::to_string(testing::TestDomainId()), "--profile",
       "loopback", "--urdf", UrdfPath(), "--status-period", "0", "--mode", "realtime", "--duration",
       "1.0"},
      testing::EnvironmentWith({}, {"QUADMPC_DDS_DROP_PERCENT"}),
      ::testing::TempDir() + "sim_loopback_slip.log");
  ASSERT_TRUE(sim.started());
  std::optional<msg::RobotState> s;
  bool stopped = false;
  // The first state waits for the sim to start (seconds on a loaded machine).
  while ((s = client.NextState(milliseconds(20000))).has_value()) {
    client.Answer(*s);
    if (!stopped && s->stamp() >= 0.3) {
      stopped = true;
      kill(sim.pid(), SIGSTOP);
      std::this_thread::sleep_for(milliseconds(300));
      kill(sim.pid(), SIGCONT);
    }
    if (s->stamp() >= 0.998 - 1e-9) break;
  }
  ASSERT_TRUE(stopped) << sim.Output();
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (!sim.Exited() && std::chrono::steady_clock::now() < deadline)
    std::this_thread::sleep_for(milliseconds(20));
  ASSERT_TRUE(sim.Exited());
  EXPECT_EQ(sim.exit_code(), 0) << sim.Output();
  const std::string out = sim.Output();
  double sim_time = 0, wall = 0, slipped = 0;
  unsigned long long slips = 0;
  const std::size_t at = out.find("quadmpc-sim summary:");
  ASSERT_NE(at, std::string::npos) << out;
  ASSERT_EQ(
      std::sscanf(out.c_str() + at, "quadmpc-sim summary: session %*x, sim %lf s in %lf s wall",
                  &sim_time, &wall),
      2)
      << out;
  const std::size_t slips_at = out.find("slips ", at);
  ASSERT_NE(slips_at, std::string::npos) << out;
  ASSERT_EQ(std::sscanf(out.c_str() + slips_at, "slips %llu (%lf s)", &slips, &slipped), 2) << out;
  EXPECT_NEAR(sim_time, 1.0, 1e-6);
  EXPECT_GE(slips, 1u) << out;
  EXPECT_GE(slipped, 0.25) << out;
  EXPECT_GE(wall, 1.25) << "the stall was not caught up by a burst\n" << out;
}

}  // namespace
}  // namespace quadmpc::sim
