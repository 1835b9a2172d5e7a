// quadmpc-teleop used as a person would: the real program runs in a tmux pane, keys go
// in with send-keys, the screen comes back with capture-pane; a test-side DDS reader
// checks the GaitCommands the keys produced, a test-side writer publishes the
// ControllerStatus the screen must show.
#include <signal.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cstdio>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "idl/dds/participant.h"
#include "tests/clients/child_process.h"
#include "tests/support/test_domain.h"

namespace quadmpc {
namespace {

using Clock = std::chrono::steady_clock;

/// Runs a shell command, returns its stdout.
std::string Shell(const std::string& command) {
  std::string out;
  FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return out;
  std::array<char, 4096> buffer;
  std::size_t n;
  while ((n = fread(buffer.data(), 1, buffer.size(), pipe)) > 0) out.append(buffer.data(), n);
  pclose(pipe);
  return out;
}

bool HaveTmux() { return Shell("command -v tmux").find("tmux") != std::string::npos; }

/// A private tmux server with one pane running `command`.
class TmuxPane {
 public:
  explicit TmuxPane(const std::string& command)
      : socket_("quadmpc_test_" + std::to_string(getpid())) {
    Shell(Tmux() + " -f /dev/null new-session -d -x 120 -y 40 '" + command + "'");
  }
  ~TmuxPane() { Shell(Tmux() + " kill-server 2>/dev/null"); }

  void SendKeys(const std::string& keys) { Shell(Tmux() + " send-keys " + keys); }
  std::string Capture() { return Shell(Tmux() + " capture-pane -p"); }
  /// Polls the screen until it contains `text`; returns the last screen.
  std::string WaitFor(const std::string& text, std::chrono::milliseconds timeout) {
    const auto deadline = Clock::now() + timeout;
    std::string screen;
    do {
      screen = Capture();
      if (screen.find(text) != std::string::npos) return screen;
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    } while (Clock::now() < deadline);
    return screen;
  }
  /// The pid of the pane's shell.
  int PanePid() { return std::atoi(Shell(Tmux() + " display -p '#{pane_pid}'").c_str()); }

 private:
  std::string Tmux() const { return "env -u TMUX tmux -L " + socket_; }
  std::string socket_;
};

/// The teleop, then `stty -a` to show whether the terminal came back in cooked mode.
std::string TeleopCommandLine(int domain) {
  return std::string("sh -c \"") + QUADMPC_TELEOP_BIN + " --domain " + std::to_string(domain) +
         " --profile loopback; echo TELEOP_EXIT=\\$?; stty -a; echo STTY_DONE; sleep 60\"";
}

bool TerminalRestored(const std::string& screen) {
  // After the teleop, stty -a must show canonical mode and echo on again.
  return screen.find(" icanon") != std::string::npos &&
         screen.find("-icanon") == std::string::npos &&
         screen.find(" echo ") != std::string::npos && screen.find("-echo ") == std::string::npos;
}

msg::ControllerStatus KnownStatus() {
  msg::ControllerStatus s;
  s.seq(1);
  s.state(msg::STATE_STANDING);
  s.mode(msg::MODE_STAND);
  s.gait(msg::GAIT_TROT);
  s.body_height(0.27);
  s.step_height(0.08);
  s.measured_vx(0.37);
  s.measured_height(0.269);
  s.mpc_status(msg::MPC_SOLVED);
  s.mpc_solve_time(0.00421);
  s.mpc_iterations(17);
  s.horizon_steps(16);
  s.mpc_dt(0.03);
  return s;
}

class TeleopTmux : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!HaveTmux()) GTEST_SKIP() << "tmux is not installed";
    options_.domain = testing::TestDomainId();
    options_.profile = "loopback";
    participant_ = std::make_unique<dds::Participant>(options_, "teleop_test");
    dds::EndpointOptions deep;
    deep.depth = 64;
    commands_ = participant_->MakeReader<msg::GaitCommand>(deep);
    status_writer_ = participant_->MakeWriter<msg::ControllerStatus>();
    ASSERT_TRUE(status_writer_.Write(KnownStatus()));
  }

  /// Every GaitCommand received until `done` is true for the latest one (or timeout).
  template <class Done>
  std::vector<msg::GaitCommand> CollectUntil(Done done, std::chrono::milliseconds timeout) {
    const auto deadline = Clock::now() + timeout;
    while (Clock::now() < deadline) {
      msg::GaitCommand c;
      if (commands_.WaitForData(std::chrono::milliseconds(100))) {
        // The teleop repeats its latest command every 0.1 s to keep its lease (same seq):
        // counted, kept once.
        while (commands_.Take(&c)) {
          if (!received_.empty() && c.seq() == received_.back().seq()) {
            ++refreshes_;
            continue;
          }
          received_.push_back(c);
        }
      }
      if (!received_.empty() && done(received_.back())) break;
    }
    return received_;
  }

  dds::DdsOptions options_;
  std::unique_ptr<dds::Participant> participant_;
  dds::Reader<msg::GaitCommand> commands_;
  int refreshes_ = 0;  ///< lease refreshes seen (the latest command again)
  dds::Writer<msg::ControllerStatus> status_writer_;
  std::vector<msg::GaitCommand> received_;
};

TEST_F(TeleopTmux, KeysProduceGaitCommandsAndTheScreenShowsTheStatus) {
  TmuxPane pane(TeleopCommandLine(options_.domain));
  // The status written by this test reaches the screen.
  std::string screen = pane.WaitFor("solve 4.21 ms", std::chrono::seconds(15));
  ASSERT_NE(screen.find("solve 4.21 ms"), std::string::npos) << screen;
  EXPECT_NE(screen.find("state standing"), std::string::npos) << screen;
  EXPECT_NE(screen.find("vx +0.37"), std::string::npos) << screen;
  EXPECT_NE(screen.find("17 iterations"), std::string::npos) << screen;
  ASSERT_TRUE(commands_.WaitForMatch(std::chrono::seconds(10)));

  // Standing (mirrored from the status): 1 selects trot locomotion, w w = 0.2 m/s,
  // a = 0.1 m/s left, q = 0.2 rad/s left, + raises the reported 0.27 m to 0.28 m.
  pane.SendKeys("1");
  auto got =
      CollectUntil([](const msg::GaitCommand& c) { return c.mode() == msg::MODE_LOCOMOTION; },
                   std::chrono::seconds(5));
  ASSERT_FALSE(got.empty()) << pane.Capture();
  EXPECT_EQ(got.back().mode(), msg::MODE_LOCOMOTION);
  EXPECT_EQ(got.back().gait(), msg::GAIT_TROT);
  EXPECT_EQ(got.back().vx(), 0.0);

  pane.SendKeys("w w a q +");
  got = CollectUntil([](const msg::GaitCommand& c) { return c.body_height() > 0.275; },
                     std::chrono::seconds(5));
  ASSERT_GE(got.size(), 6u) << pane.Capture();
  // One command per key, in order.
  EXPECT_DOUBLE_EQ(got[1].vx(), 0.1);
  EXPECT_DOUBLE_EQ(got[2].vx(), 0.2);
  EXPECT_DOUBLE_EQ(got[3].vy(), 0.1);
  EXPECT_DOUBLE_EQ(got[4].yaw_rate(), 0.2);
  EXPECT_DOUBLE_EQ(got[5].body_height(), 0.28);
  EXPECT_DOUBLE_EQ(got[5].vx(), 0.2);
  EXPECT_GT(got[5].seq(), got[4].seq());
  EXPECT_EQ(got[5].source(), msg::SOURCE_TELEOP);
  EXPECT_GT(got[5].lease(), 0.0);
  screen = pane.WaitFor("vx +0.20 m/s  vy +0.10 m/s  yaw +0.20", std::chrono::seconds(5));
  EXPECT_NE(screen.find("mode locomotion gait trot"), std::string::npos) << screen;
  EXPECT_NE(screen.find("body height 0.280 m"), std::string::npos) << screen;

  // space stops, j sits down.
  pane.SendKeys("Space j");
  got = CollectUntil([](const msg::GaitCommand& c) { return c.mode() == msg::MODE_SIT; },
                     std::chrono::seconds(5));
  ASSERT_EQ(got.back().mode(), msg::MODE_SIT) << pane.Capture();
  EXPECT_EQ(got.back().vx(), 0.0);
  EXPECT_EQ(got.back().vy(), 0.0);
  EXPECT_EQ(got.back().yaw_rate(), 0.0);
  std::this_thread::sleep_for(std::chrono::milliseconds(400));
  (void)CollectUntil([](const msg::GaitCommand&) { return false; }, std::chrono::milliseconds(200));
  EXPECT_GE(refreshes_, 2) << "the teleop keeps its lease: the latest command again every 0.1 s";
  screen = pane.WaitFor("mode sit", std::chrono::seconds(5));
  EXPECT_NE(screen.find("mode sit"), std::string::npos) << screen;

  // No status for more than a second (the service "crashed"): the screen says so.
  screen = pane.WaitFor("STALE", std::chrono::seconds(5));
  EXPECT_NE(screen.find("STALE"), std::string::npos) << screen;

  // Esc quits and gives the terminal back.
  pane.SendKeys("Escape");
  screen = pane.WaitFor("TELEOP_EXIT=", std::chrono::seconds(5));
  screen = pane.WaitFor("STTY_DONE", std::chrono::seconds(5));  // all of stty -a is out
  EXPECT_NE(screen.find("TELEOP_EXIT=0"), std::string::npos) << screen;
  EXPECT_TRUE(TerminalRestored(screen)) << screen;
}

TEST_F(TeleopTmux, SigtermRestoresTheTerminal) {
  TmuxPane pane(TeleopCommandLine(options_.domain));
  std::string screen = pane.WaitFor("quadmpc teleop", std::chrono::seconds(15));
  ASSERT_NE(screen.find("quadmpc teleop"), std::string::npos) << screen;
  const int shell = pane.PanePid();
  const int teleop = std::atoi(Shell("pgrep -P " + std::to_string(shell)).c_str());
  ASSERT_GT(teleop, 0);
  ASSERT_EQ(kill(teleop, SIGTERM), 0);
  screen = pane.WaitFor("TELEOP_EXIT=", std::chrono::seconds(5));
  screen = pane.WaitFor("STTY_DONE", std::chrono::seconds(5));  // all of stty -a is out
  EXPECT_NE(screen.find("TELEOP_EXIT=143"), std::string::npos) << screen;
  EXPECT_NE(screen.find("stopped by signal 15"), std::string::npos) << screen;
  EXPECT_TRUE(TerminalRestored(screen)) << screen;
}

TEST_F(TeleopTmux, CtrlCQuits) {
  TmuxPane pane(TeleopCommandLine(options_.domain));
  ASSERT_NE(pane.WaitFor("quadmpc teleop", std::chrono::seconds(15)).find("quadmpc teleop"),
            std::string::npos);
  pane.SendKeys("C-c");
  std::string screen = pane.WaitFor("TELEOP_EXIT=", std::chrono::seconds(5));
  screen = pane.WaitFor("STTY_DONE", std::chrono::seconds(5));  // all of stty -a is out
  EXPECT_NE(screen.find("TELEOP_EXIT=0"), std::string::npos) << screen;
  EXPECT_TRUE(TerminalRestored(screen)) << screen;
}

TEST_F(TeleopTmux, NotATerminalSaysSoAndFails) {
  const std::string dir = testing::MakeTempDir("teleop");
  testing::ChildProcess teleop(
      {QUADMPC_TELEOP_BIN, "--domain", std::to_string(options_.domain), "--profile", "loopback"},
      dir + "/out");
  EXPECT_EQ(teleop.Wait(std::chrono::seconds(10)), 2);
  const std::string out = testing::ReadFile(dir + "/out");
  EXPECT_NE(out.find("stdin is not a terminal"), std::string::npos) << out;
  EXPECT_NE(out.find("--send"), std::string::npos) << out;
}

TEST_F(TeleopTmux, SendPublishesOneCommandKeepingTheOtherFields) {
  const std::string dir = testing::MakeTempDir("teleop_send");
  testing::ChildProcess teleop(
      {QUADMPC_TELEOP_BIN, "--domain", std::to_string(options_.domain), "--profile", "loopback",
       "--send", "mode=locomotion", "gait=trot", "vx=0.4"},
      dir + "/out");
  const auto got =
      CollectUntil([](const msg::GaitCommand&) { return true; }, std::chrono::seconds(15));
  EXPECT_EQ(teleop.Wait(std::chrono::seconds(15)), 0) << testing::ReadFile(dir + "/out");
  ASSERT_EQ(got.size(), 1u) << testing::ReadFile(dir + "/out");
  EXPECT_EQ(got[0].mode(), msg::MODE_LOCOMOTION);
  EXPECT_EQ(got[0].gait(), msg::GAIT_TROT);
  EXPECT_DOUBLE_EQ(got[0].vx(), 0.4);
  // Left out: from the controller's status on the bus.
  EXPECT_DOUBLE_EQ(got[0].body_height(), 0.27);
  EXPECT_DOUBLE_EQ(got[0].step_height(), 0.08);
  const std::string out = testing::ReadFile(dir + "/out");
  EXPECT_NE(out.find("sent: mode locomotion gait trot vx 0.40"), std::string::npos) << out;
}

TEST_F(TeleopTmux, SendWithoutSubscriberFails) {
  // Another domain where nobody listens.
  const int domain = (options_.domain % 232) + 1;
  const std::string dir = testing::MakeTempDir("teleop_send_none");
  testing::ChildProcess teleop({QUADMPC_TELEOP_BIN, "--domain", std::to_string(domain), "--profile",
                                "loopback", "--wait", "1", "--send", "mode=stand"},
                               dir + "/out");
  EXPECT_EQ(teleop.Wait(std::chrono::seconds(15)), 3);
  EXPECT_NE(testing::ReadFile(dir + "/out").find("nobody subscribes"), std::string::npos);
}

}  // namespace
}  // namespace quadmpc
