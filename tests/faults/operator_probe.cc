// An operator and a watcher for the authority fault tests: it records what the service
// and the sim report, and, on simulator time, acts as one more operator (one GaitCommand
// writer, one EStop writer: one identity for the service's command authority).
//
//   operator_probe DOMAIN LOG T_END [STEP ...]
//
// LOG gets one line per ControllerStatus that changes something the tests look at, and
// one every 0.1 s of sim time: "t=... state=... mode=... held=... source=... id=...
// ignored=... changes=... lease_expired=... lapses=... estop=... engaged=... cleared=...
// vx=... height=... rejected=... watchdog=... missed=... sent=...". T_END: s of sim time
// to run (or until SIGTERM); the last line is "done ...".
// "t" is the sim time (the newest RobotState or ControllerStatus stamp), "st" the status's.
// A STEP is "T:ACTION" (T in s of sim time, t):
//   T:cmd,KEY=VALUE,...   one GaitCommand (a new seq). Keys: mode (passive stand locomotion
//                         sit damp), gait (stand trot), vx, source (other mission teleop),
//                         lease (s), apply_at (s; "+S" = the current sim time + S)
//   T:refresh             from now on, the latest command again every 0.1 s of wall time
//   T:quiet               stop refreshing
//   T:estop / T:clear     one EStop, engaged / not
//   T:flood,N,HZ          N GaitCommands (each a new seq, mode stand, source other) at HZ
#include <signal.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>
#include <vector>

#include "idl/dds/participant.h"

namespace {
namespace msg = quadmpc::msg;
using Clock = std::chrono::steady_clock;
std::atomic<bool> g_stop{false};
void OnSignal(int) { g_stop = true; }

struct Step {
  double t = 0.0;
  std::string action;  // cmd, refresh, quiet, estop, clear, flood
  std::vector<std::pair<std::string, std::string>> fields;
};

Step ParseStep(const std::string& text) {
  Step s;
  const auto colon = text.find(':');
  s.t = std::atof(text.substr(0, colon).c_str());
  std::string rest = text.substr(colon + 1);
  std::size_t pos = 0;
  bool first = true;
  while (pos <= rest.size()) {
    const auto comma = rest.find(',', pos);
    const std::string word =
        rest.substr(pos, comma == std::string::npos ? std::string::npos : comma - pos);
    if (first) {
      s.action = word;
      first = false;
    } else {
      const auto eq = word.find('=');
      s.fields.emplace_back(word.substr(0, eq), eq == std::string::npos ? "" : word.substr(eq + 1));
    }
    if (comma == std::string::npos) break;
    pos = comma + 1;
  }
  return s;
}

msg::Mode ModeOf(const std::string& v) {
  if (v == "passive") return msg::MODE_PASSIVE;
  if (v == "locomotion") return msg::MODE_LOCOMOTION;
  if (v == "sit") return msg::MODE_SIT;
  if (v == "damp") return msg::MODE_DAMP;
  return msg::MODE_STAND;
}

msg::CommandSource SourceOf(const std::string& v) {
  if (v == "teleop") return msg::SOURCE_TELEOP;
  if (v == "mission") return msg::SOURCE_MISSION;
  return msg::SOURCE_OTHER;
}

msg::GaitCommand MakeCommand(const Step& step, double now, std::uint64_t seq) {
  msg::GaitCommand c;
  c.seq(seq);
  c.stamp(now);
  c.mode(msg::MODE_STAND);
  c.gait(msg::GAIT_STAND);
  for (const auto& [key, value] : step.fields) {
    const double x = std::atof(value.c_str());
    if (key == "mode")
      c.mode(ModeOf(value));
    else if (key == "gait")
      c.gait(value == "trot" ? msg::GAIT_TROT : msg::GAIT_STAND);
    else if (key == "vx")
      c.vx(x);
    else if (key == "source")
      c.source(SourceOf(value));
    else if (key == "lease")
      c.lease(x);
    else if (key == "apply_at")
      c.apply_at(!value.empty() && value[0] == '+' ? now + x : x);
  }
  return c;
}

struct Probe {
  quadmpc::dds::Participant participant;
  quadmpc::dds::Writer<msg::GaitCommand> command_writer;
  quadmpc::dds::Writer<msg::EStop> estop_writer;
  quadmpc::dds::Reader<msg::ControllerStatus> status_reader;
  quadmpc::dds::Reader<msg::RobotState> state_reader;
  msg::ControllerStatus status;
  msg::RobotState state;
  msg::GaitCommand latest;
  std::uint64_t seq = 0, sent = 0;
  bool refreshing = false;
  double now = 0.0;

  explicit Probe(int domain)
      : participant(Options(domain), "operator_probe"),
        command_writer(participant.MakeWriter<msg::GaitCommand>()),
        estop_writer(participant.MakeWriter<msg::EStop>()),
        status_reader(participant.MakeReader<msg::ControllerStatus>()) {
    // Our writers reach the service before the sim can start: the sim waits for its state
    // readers, and ours is made only once the service's readers matched our writers (on a
    // loaded machine discovery took seconds, and the first steps were acted on too late).
    if (!command_writer.WaitForMatch(std::chrono::seconds(60)) ||
        !estop_writer.WaitForMatch(std::chrono::seconds(60))) {
      std::fprintf(stderr, "operator_probe: no service reader matched within 60 s\n");
    }
    state_reader = participant.MakeReader<msg::RobotState>({true, 1, false});
  }

  static quadmpc::dds::DdsOptions Options(int domain) {
    quadmpc::dds::DdsOptions o = quadmpc::dds::DdsOptions::FromEnvironment("operator_probe");
    o.domain = domain;
    // The tests' profile: loopback, unless QUADMPC_PROFILE names another (secure).
    const char* profile = std::getenv("QUADMPC_PROFILE");
    if (profile == nullptr || *profile == '\0') o.profile = "loopback";
    return o;
  }

  void Write(const msg::GaitCommand& c) {
    if (command_writer.Write(c)) ++sent;
  }

  void Act(const Step& step) {
    if (step.action == "cmd") {
      latest = MakeCommand(step, now, ++seq);
      Write(latest);
    } else if (step.action == "refresh") {
      refreshing = true;
    } else if (step.action == "quiet") {
      refreshing = false;
    } else if (step.action == "estop" || step.action == "clear") {
      msg::EStop e;
      e.seq(++seq);
      e.stamp(now);
      e.source("operator_probe");
      e.engaged(step.action == "estop");
      if (estop_writer.Write(e)) ++sent;
    } else if (step.action == "flood") {
      Flood(step);
    }
  }

  void Flood(const Step& step) {
    const long n = step.fields.size() > 0 ? std::atol(step.fields[0].first.c_str()) : 10000;
    const double hz = step.fields.size() > 1 ? std::atof(step.fields[1].first.c_str()) : 10000.0;
    const auto period = std::chrono::duration<double>(1.0 / hz);
    const auto start = Clock::now();
    msg::GaitCommand c;
    c.mode(msg::MODE_STAND);
    for (long i = 0; i < n && !g_stop; ++i) {
      c.seq(++seq);
      Write(c);
      std::this_thread::sleep_until(start +
                                    std::chrono::duration_cast<Clock::duration>(period * (i + 1)));
    }
    const double wall = std::chrono::duration<double>(Clock::now() - start).count();
    std::printf("flood: %ld commands in %.3f s wall (%.0f Hz)\n", n, wall, n / wall);
    std::fflush(stdout);
  }
};

void PrintStatus(FILE* log, const Probe& p) {
  const msg::ControllerStatus& s = p.status;
  std::fprintf(log,
               "t=%.3f st=%.3f state=%d mode=%d held=%d source=%d id=%08x ignored=%u changes=%u "
               "lease_expired=%d lapses=%u estop=%d engaged=%u cleared=%u vx=%.3f height=%.3f "
               "rejected=%u watchdog=%u missed=%u sent=%llu\n",
               p.now, s.stamp(), static_cast<int>(s.state()), static_cast<int>(s.mode()),
               s.authority_held(), static_cast<int>(s.authority_source()), s.authority_id(),
               s.commands_ignored(), s.authority_changes(), s.lease_expired(),
               s.lease_expirations(), s.estop_latched(), s.estops_engaged(), s.estops_cleared(),
               s.measured_vx(), s.measured_height(), s.commands_rejected(),
               p.state.watchdog_trips(), p.state.missed_commands(),
               static_cast<unsigned long long>(p.sent));
  std::fflush(log);
}

/// The fields whose change is worth a line of its own.
std::string Key(const msg::ControllerStatus& s) {
  char buffer[128];
  std::snprintf(buffer, sizeof(buffer), "%d %d %d %d %08x %d %d", static_cast<int>(s.state()),
                static_cast<int>(s.mode()), s.authority_held(),
                static_cast<int>(s.authority_source()), s.authority_id(), s.lease_expired(),
                s.estop_latched());
  return buffer;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 4) {
    std::fprintf(stderr, "usage: operator_probe DOMAIN LOG T_END [T:ACTION ...]\n");
    return 2;
  }
  signal(SIGTERM, OnSignal);
  signal(SIGINT, OnSignal);
  const int domain = std::atoi(argv[1]);
  FILE* log = std::fopen(argv[2], "w");
  const double t_end = std::atof(argv[3]);
  std::vector<Step> steps;
  for (int i = 4; i < argc; ++i) steps.push_back(ParseStep(argv[i]));
  if (log == nullptr) return 2;
  Probe p(domain);
  std::size_t next = 0;
  std::string last_key;
  double last_line_t = -1.0;
  bool have_status = false;
  auto last_refresh = Clock::now();
  while (!g_stop && (!have_status || p.now < t_end)) {
    p.status_reader.WaitForData(std::chrono::milliseconds(2));
    if (p.state_reader.TakeLatest(&p.state) && p.state.stamp() > p.now) p.now = p.state.stamp();
    msg::ControllerStatus s;
    while (p.status_reader.Take(&s)) {
      p.status = s;
      have_status = true;
      if (s.stamp() > p.now || s.stamp() < p.now - 1.0) p.now = s.stamp();  // back: a new sim
      const std::string key = Key(s);
      if (key != last_key) {
        PrintStatus(log, p);
        last_key = key;
        last_line_t = p.now;
      }
    }
    if (have_status && (p.now - last_line_t >= 0.1 || p.now < last_line_t)) {
      PrintStatus(log, p);
      last_line_t = p.now;
    }
    while (have_status && next < steps.size() && p.now >= steps[next].t) {
      std::fprintf(log, "step t=%.3f %s\n", p.now, argv[4 + next]);
      p.Act(steps[next++]);
    }
    if (p.refreshing && Clock::now() - last_refresh > std::chrono::milliseconds(100)) {
      p.Write(p.latest);
      last_refresh = Clock::now();
    }
  }
  PrintStatus(log, p);
  std::fprintf(log, "done t=%.3f\n", p.now);
  std::fclose(log);
  return 0;
}
