// quadmpc-teleop: keyboard teleop of the quadmpc service over DDS, or, with
// `--send key=value ...`, one GaitCommand for scripts (kept alive with --keep), or, with
// `--estop engage|clear`, one EStop.
// Commands declare source teleop (the strongest operator) and carry a lease: the keyboard
// teleop refreshes it every 0.1 s (the latest command again, same seq), so when this
// process dies the service slows the robot to a stand within the lease.
// Exit status: 0 ok, 2 usage error or not a terminal, 3 (--send, --estop) nobody subscribed.
#include <unistd.h>

#include <csignal>

#include <chrono>
#include <cstdio>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <CLI/CLI.hpp>

#include "clients/common/msg_names.h"
#include "clients/teleop/status_view.h"
#include "clients/teleop/teleop_keys.h"
#include "clients/teleop/terminal.h"
#include "idl/dds/participant.h"

namespace {

namespace msg = quadmpc::msg;
using namespace quadmpc::clients;
using Clock = std::chrono::steady_clock;

/// Lease of our commands (s of sim time) and how often we refresh it (s of wall time).
constexpr double kDefaultLease = 1.0;
constexpr auto kRefreshPeriod = std::chrono::milliseconds(100);

volatile std::sig_atomic_t g_stop = 0;
void OnStop(int) { g_stop = 1; }

double WallStamp() {
  return std::chrono::duration<double>(Clock::now().time_since_epoch()).count();
}

msg::GaitCommand ToMessage(const TeleopCommand& c, uint64_t seq, double lease = kDefaultLease) {
  msg::GaitCommand m;
  m.source(msg::SOURCE_TELEOP);
  m.lease(lease);
  m.seq(seq);
  m.stamp(WallStamp());
  m.mode(c.mode);
  m.gait(c.gait);
  m.vx(c.vx);
  m.vy(c.vy);
  m.yaw_rate(c.yaw_rate);
  m.body_height(c.body_height);
  m.step_height(c.step_height);
  m.gait_period(c.gait_period);
  return m;
}

TeleopCommand FromCommand(const msg::GaitCommand& m) {
  TeleopCommand c;
  c.mode = m.mode();
  c.gait = m.gait();
  c.vx = m.vx();
  c.vy = m.vy();
  c.yaw_rate = m.yaw_rate();
  c.body_height = m.body_height();
  c.step_height = m.step_height();
  c.gait_period = m.gait_period();
  return c;
}

/// The controller's applied command as a starting point.
TeleopCommand FromStatus(const msg::ControllerStatus& s) {
  TeleopCommand c;
  c.mode = s.mode();
  c.gait = s.gait();
  c.vx = s.vx();
  c.vy = s.vy();
  c.yaw_rate = s.yaw_rate();
  c.body_height = s.body_height();
  c.step_height = s.step_height();
  return c;
}

std::string KeyName(int key) {
  switch (key) {
    case kKeyUp:
      return "Up";
    case kKeyDown:
      return "Down";
    case kKeyLeft:
      return "Left";
    case kKeyRight:
      return "Right";
    case ' ':
      return "space";
    default:
      break;
  }
  if (key >= 32 && key < 127) return std::string(1, static_cast<char>(key));
  return "0x" + std::to_string(key);
}

/// --send: start from the command on the bus (the latest GaitCommand of a live sender,
/// else the controller's applied command), apply the words, publish once, wait for it
/// to be acknowledged.
msg::EStop MakeEStop(uint64_t seq, bool engaged) {
  msg::EStop e;
  e.seq(seq);
  e.stamp(WallStamp());
  e.source("teleop");
  e.engaged(engaged);
  return e;
}

/// --estop: one EStop (engaged or not) from source "teleop", acknowledged.
int SendEStop(const quadmpc::dds::DdsOptions& options, bool engaged, double wait_s) {
  quadmpc::dds::Participant participant(options, "quadmpc-teleop-estop");
  auto writer = participant.MakeWriter<msg::EStop>();
  if (!writer.WaitForMatch(std::chrono::milliseconds(static_cast<int>(wait_s * 1000)))) {
    std::fprintf(stderr,
                 "quadmpc-teleop: nobody subscribes to quadmpc/estop on domain %d within "
                 "%g s: is quadmpc-service running? Nothing sent.\n",
                 options.domain, wait_s);
    return 3;
  }
  const msg::EStop e = MakeEStop(
      static_cast<uint64_t>(std::chrono::system_clock::now().time_since_epoch().count()), engaged);
  if (!writer.Write(e)) {
    std::fprintf(stderr, "quadmpc-teleop: the middleware refused the EStop\n");
    return 3;
  }
  const auto acked = writer.get()->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(2, 0));
  std::printf("sent: e-stop %s%s\n", engaged ? "engaged" : "cleared",
              acked == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK
                  ? ""
                  : " — not acknowledged within 2 s");
  return 0;
}

/// --keep: sends `message` again every kRefreshPeriod for keep_s s (< 0: until a signal).
void KeepAlive(quadmpc::dds::Writer<msg::GaitCommand>& writer, const msg::GaitCommand& message,
               double keep_s) {
  std::signal(SIGINT, OnStop);
  std::signal(SIGTERM, OnStop);
  const auto end = Clock::now() + std::chrono::milliseconds(static_cast<long long>(keep_s * 1000));
  size_t refreshes = 0;
  while (!g_stop && (keep_s < 0 || Clock::now() < end)) {
    std::this_thread::sleep_for(kRefreshPeriod);
    if (writer.Write(message)) ++refreshes;
  }
  std::printf("kept: %zu refreshes%s\n", refreshes, g_stop ? " (stopped by a signal)" : "");
}

int Send(const quadmpc::dds::DdsOptions& options, const std::vector<std::string>& words,
         double wait_s, double lease_s, double keep_s) {
  TeleopCommand command;
  std::string base = "defaults";
  {
    quadmpc::dds::Participant reader_participant(options, "quadmpc-teleop-send-base");
    auto command_reader = reader_participant.MakeReader<msg::GaitCommand>();
    auto status_reader = reader_participant.MakeReader<msg::ControllerStatus>();
    // Discovery first (up to 3 s), then up to 1 s for the latched (transient local)
    // samples of whoever matched.
    const auto match_deadline =
        Clock::now() + std::chrono::milliseconds(static_cast<int>(std::min(wait_s, 3.0) * 1000));
    std::optional<Clock::time_point> data_deadline;
    msg::GaitCommand latest_command;
    msg::ControllerStatus latest_status;
    bool have_command = false, have_status = false;
    while (!have_command) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      if (command_reader.TakeLatest(&latest_command)) have_command = true;
      if (status_reader.TakeLatest(&latest_status)) have_status = true;
      const auto now = Clock::now();
      const bool matched = command_reader.matched() > 0 || status_reader.matched() > 0;
      if (matched && !data_deadline) data_deadline = now + std::chrono::milliseconds(1000);
      if (!matched && now > match_deadline) break;
      if (data_deadline && now > *data_deadline) break;
      // The controller has spoken and no command writer is alive: its status will do.
      if (have_status && command_reader.matched() == 0 &&
          now > match_deadline - std::chrono::milliseconds(2500)) {
        break;
      }
    }
    if (have_command) {
      command = FromCommand(latest_command);
      base = "the latest GaitCommand on the bus";
    } else if (have_status) {
      command = FromStatus(latest_status);
      base = "the controller's applied command";
    }
  }
  const std::vector<std::string> errors = ApplyAssignments(words, &command);
  if (!errors.empty()) {
    for (const auto& e : errors) std::fprintf(stderr, "quadmpc-teleop: --send %s\n", e.c_str());
    return 2;
  }
  quadmpc::dds::Participant participant(options, "quadmpc-teleop-send");
  auto writer = participant.MakeWriter<msg::GaitCommand>();
  if (!writer.WaitForMatch(std::chrono::milliseconds(static_cast<int>(wait_s * 1000)))) {
    std::fprintf(stderr,
                 "quadmpc-teleop: nobody subscribes to quadmpc/gait_command on domain %d "
                 "(profile %s) within %g s: is quadmpc-service running? Nothing sent.\n",
                 options.domain, options.profile.c_str(), wait_s);
    return 3;
  }
  const uint64_t seq =
      static_cast<uint64_t>(std::chrono::system_clock::now().time_since_epoch().count());
  const msg::GaitCommand message = ToMessage(command, seq, lease_s);
  if (!writer.Write(message)) {
    std::fprintf(stderr, "quadmpc-teleop: the middleware refused the GaitCommand\n");
    return 3;
  }
  const auto acked = writer.get()->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(2, 0));
  std::printf("sent: %s (starting from %s)%s\n", Describe(command).c_str(), base.c_str(),
              acked == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK
                  ? ""
                  : " — not acknowledged within 2 s");
  std::fflush(stdout);
  if (keep_s != 0) KeepAlive(writer, message, keep_s);
  return 0;
}

/// Keeps our lease while we command: the latest command again every kRefreshPeriod (same
/// seq: the service only renews the lease).
void Refresh(quadmpc::dds::Writer<msg::GaitCommand>& writer, const msg::GaitCommand& last_sent,
             Clock::time_point* last_write, size_t* write_failures) {
  if (Clock::now() - *last_write < kRefreshPeriod) return;
  if (!writer.Write(last_sent)) ++*write_failures;
  *last_write = Clock::now();
}

int Interactive(const quadmpc::dds::DdsOptions& options, const TeleopSettings& settings) {
  quadmpc::dds::Participant participant(options, "quadmpc-teleop");
  auto writer = participant.MakeWriter<msg::GaitCommand>();
  auto estop_writer = participant.MakeWriter<msg::EStop>();
  auto status_reader = participant.MakeReader<msg::ControllerStatus>();

  Terminal terminal;
  StatusViewInput view;
  view.domain = options.domain;
  view.profile = options.profile;
  view.help = true;
  view.adopted = true;
  uint64_t seq = 0;
  Clock::time_point status_time = Clock::now();
  Clock::time_point last_draw = Clock::now() - std::chrono::seconds(1);
  msg::ControllerStatus status;
  msg::GaitCommand last_sent;
  Clock::time_point last_write = Clock::now();
  uint64_t estop_seq = 0;
  bool quit = false;
  while (!quit && !Terminal::StopRequested()) {
    const std::vector<int> keys = terminal.ReadKeys(50);
    if (seq > 0) Refresh(writer, last_sent, &last_write, &view.write_failures);
    if (status_reader.TakeLatest(&status)) {
      view.status = status;
      status_time = Clock::now();
      if (view.adopted) view.command = FromStatus(status);
    }
    const bool redraw = !keys.empty();
    for (int key : keys) {
      ReportedHeights reported;
      if (view.status) {
        reported.body_height = view.status->body_height();
        reported.step_height = view.status->step_height();
      }
      view.last_key = KeyName(key);
      const KeyEffect effect = ApplyKey(key, settings, reported, &view.command);
      switch (effect) {
        case KeyEffect::kChanged:
          // One GaitCommand per key, so every step is on the bus.
          view.adopted = false;
          last_sent = ToMessage(view.command, ++seq);
          last_write = Clock::now();
          if (writer.Write(last_sent)) {
            ++view.commands_sent;
          } else {
            ++view.write_failures;
          }
          break;
        case KeyEffect::kEStop:
        case KeyEffect::kEStopRelease:
          if (!estop_writer.Write(MakeEStop(++estop_seq, effect == KeyEffect::kEStop)))
            ++view.write_failures;
          if (effect == KeyEffect::kEStop) view.command.mode = msg::MODE_DAMP;
          break;
        case KeyEffect::kHelp:
          view.help = !view.help;
          break;
        case KeyEffect::kQuit:
          quit = true;
          break;
        case KeyEffect::kNone:
          break;
      }
      if (quit) break;
    }
    const auto now = Clock::now();
    if (redraw || now - last_draw > std::chrono::milliseconds(100)) {
      view.status_age_s = std::chrono::duration<double>(now - status_time).count();
      view.service_readers = writer.matched();
      terminal.Draw(RenderStatus(view));
      last_draw = now;
    }
  }
  Terminal::Restore();
  const int sig = Terminal::StopSignal();
  std::printf("quadmpc-teleop: %s; %zu commands sent; last: %s\n",
              sig ? ("stopped by signal " + std::to_string(sig)).c_str() : "quit",
              view.commands_sent, Describe(view.command).c_str());
  return sig ? 128 + sig : 0;
}

}  // namespace

int main(int argc, char** argv) {
  TeleopSettings settings;
  std::string help_text;
  for (const auto& line : KeyHelp()) help_text += line + "\n";
  CLI::App app{
      "quadmpc-teleop: drive the quadmpc service from the keyboard.\n" + help_text +
      "Script form: quadmpc-teleop --send mode=locomotion gait=trot vx=0.4 (keys: mode, "
      "gait, vx, vy, yaw_rate, height, step_height, gait_period; left-out fields keep "
      "the value on the bus).\nLease (dead-man): a command holds for its lease (--lease, s "
      "of sim time, default 1) after the sender falls silent; then the service slows the "
      "robot to a stand. A script keeps the robot moving with --keep S (this process "
      "re-sends the command every 0.1 s for S s of wall time; -1: until killed or "
      "Ctrl-C), or one long --lease (at most 600 s), or by calling --send again within "
      "the lease (a new --send takes over from one that has exited; one still alive "
      "keeps authority).\nE-stop: quadmpc-teleop --estop engage (the service damps and "
      "latches), --estop clear (it stays damped until the next command).\nExit: 0 ok, 2 "
      "usage error or not a terminal, 3 --send/--estop found no subscriber."};
  std::vector<std::string> send;
  std::string profile;
  int domain = -1;
  double wait_s = 5.0;
  app.add_option("--send", send, "publish one GaitCommand made of key=value words, then exit")
      ->expected(1, -1);
  double lease_s = kDefaultLease, keep_s = 0.0;
  std::string estop;
  app.add_option("--lease", lease_s,
                 "--send: the command's lease, s of sim time (default 1, max 600)")
      ->check(CLI::Range(0.0, 600.0));
  app.add_option("--keep", keep_s,
                 "--send: re-send every 0.1 s for S s (-1: until killed; default 0)");
  app.add_option("--estop", estop, "publish one EStop: engage or clear, then exit")
      ->check(CLI::IsMember({"engage", "clear"}));
  app.add_option("--wait", wait_s, "--send: s to wait for a subscriber (default 5)")
      ->check(CLI::PositiveNumber);
  app.add_option("--domain", domain, "DDS domain id 0..232 (default $QUADMPC_DOMAIN or 0)")
      ->check(CLI::Range(0, 232));
  app.add_option("--profile", profile,
                 "DDS profile: loopback|default|FILE.xml (default $QUADMPC_PROFILE or default)");
  app.add_option("--vx-step", settings.vx_step, "m/s per w/s press (default 0.1)");
  app.add_option("--vy-step", settings.vy_step, "m/s per a/d press (default 0.1)");
  app.add_option("--yaw-rate-step", settings.yaw_rate_step, "rad/s per q/e press (default 0.2)");
  app.add_option("--vx-max", settings.vx_max, "m/s, |vx| limit (default 2.0)");
  app.add_option("--vy-max", settings.vy_max, "m/s, |vy| limit (default 0.8)");
  app.add_option("--yaw-rate-max", settings.yaw_rate_max, "rad/s, |yaw rate| limit (default 2.5)");
  app.add_option("--height-step", settings.height_step, "m per +/- press (default 0.01)");
  app.add_option("--height-min", settings.height_min, "m (default 0.18)");
  app.add_option("--height-max", settings.height_max, "m (default 0.32)");
  app.add_option("--step-height-step", settings.step_height_step, "m per [ ] press (default 0.01)");
  app.add_option("--step-height-max", settings.step_height_max, "m (default 0.15)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) { return app.exit(e) == 0 ? 0 : 2; }
  const std::vector<std::string> errors = settings.Validate();
  if (!errors.empty()) {
    for (const auto& e : errors) std::fprintf(stderr, "quadmpc-teleop: %s\n", e.c_str());
    return 2;
  }
  quadmpc::dds::DdsOptions options;
  try {
    options = quadmpc::dds::DdsOptions::FromEnvironment("teleop");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "quadmpc-teleop: %s\n", e.what());
    return 2;
  }
  if (domain >= 0) options.domain = domain;
  if (!profile.empty()) options.profile = profile;

  try {
    if (!estop.empty()) return SendEStop(options, estop == "engage", wait_s);
    if (!send.empty()) return Send(options, send, wait_s, lease_s, keep_s);
    if (!isatty(STDIN_FILENO) || !isatty(STDOUT_FILENO)) {
      std::fprintf(stderr,
                   "quadmpc-teleop: %s is not a terminal; the keyboard teleop needs one. For "
                   "scripts use: quadmpc-teleop --send mode=locomotion gait=trot vx=0.4\n",
                   isatty(STDIN_FILENO) ? "stdout" : "stdin");
      return 2;
    }
    return Interactive(options, settings);
  } catch (const std::exception& e) {
    Terminal::Restore();
    std::fprintf(stderr, "quadmpc-teleop: %s\n", e.what());
    return 2;
  }
}
