#include "clients/mission/mission_runner.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <deque>
#include <memory>
#include <stdexcept>
#include <vector>

#include <fastdds/dds/core/condition/WaitSet.hpp>

#include "clients/common/msg_names.h"
#include "idl/dds/foreign_sessions.h"
#include "idl/dds/participant.h"

namespace quadmpc::clients {
namespace {

namespace fdds = eprosima::fastdds::dds;
using Clock = std::chrono::steady_clock;

std::atomic<bool> g_stop{false};

constexpr const char* kLegs[4] = {"FR", "FL", "RR", "RL"};

/// Wall-clock receipt time of a sample in s: the middleware's reception timestamp, or
/// now when it has none.
double ReceiptTime(const fdds::SampleInfo& info) {
  const auto& ts = info.reception_timestamp;
  if (ts.seconds() > 0) return ts.seconds() + ts.nanosec() * 1e-9;
  const auto now = std::chrono::system_clock::now().time_since_epoch();
  return std::chrono::duration<double>(now).count();
}

/// Takes the next valid sample with its receipt time; false when none is left.
template <class T>
bool TakeTimed(dds::Reader<T>& reader, T* sample, double* receipt) {
  fdds::SampleInfo info;
  while (reader.get()->take_next_sample(sample, &info) ==
         eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
    if (info.valid_data) {
      *receipt = ReceiptTime(info);
      return true;
    }
  }
  return false;
}

/// Receipt times of recent RobotStates and JointCommands by (state) seq. The two may be
/// taken in either order (separate readers), so each side keeps its receipt time until
/// the other arrives; the latency uses the middleware's reception timestamps, not the
/// time of the take.
class LatencyTracker {
 public:
  /// Latency in ms when the JointCommand for `seq` was already received, else negative.
  double StateReceived(uint64_t seq, double time) {
    Put(&states_, seq, time);
    return Match(&commands_, seq, time, +1.0);
  }
  /// Latency in ms when the RobotState `state_seq` was already received, else negative.
  double CommandReceived(uint64_t state_seq, double time) {
    Put(&commands_, state_seq, time);
    return Match(&states_, state_seq, time, -1.0);
  }
  /// JointCommands whose state was never seen (within the ring).
  std::size_t unmatched_commands() const { return unmatched_; }

 private:
  struct Entry {
    uint64_t seq = ~0ull;
    double time = 0.0;
    bool used = false;
  };
  using Ring = std::vector<Entry>;
  void Put(Ring* ring, uint64_t seq, double time) {
    Entry& e = (*ring)[seq % ring->size()];
    if (e.seq != ~0ull && !e.used && ring == &commands_) ++unmatched_;
    e = Entry{seq, time, false};
  }
  /// sign +1: `time` is the state's, the other the command's; -1: the reverse.
  double Match(Ring* other, uint64_t seq, double time, double sign) {
    Entry& e = (*other)[seq % other->size()];
    if (e.seq != seq || e.used) return -1.0;
    e.used = true;
    Entry& mine = (sign > 0 ? states_ : commands_)[seq % states_.size()];
    mine.used = true;
    return sign * (e.time - time) * 1e3;
  }
  Ring states_ = Ring(4096);
  Ring commands_ = Ring(4096);
  std::size_t unmatched_ = 0;
};

/// The CSV log: one row per RobotState; a row waits (briefly) for its JointCommand's
/// latency before it is written.
class CsvLog {
 public:
  explicit CsvLog(const std::string& path) {
    if (path.empty()) return;
    file_ = std::fopen(path.c_str(), "w");
    if (file_ == nullptr) throw std::runtime_error("cannot write the CSV log '" + path + "'");
    std::string header =
        "t,seq,x,y,z,roll_deg,pitch_deg,yaw_deg,vx,vy,vz,yaw_rate,"
        "cmd_mode,cmd_gait,cmd_vx,cmd_vy,cmd_yaw_rate,cmd_height,target_height,active";
    for (const char* leg : kLegs) header += std::string(",contact_") + leg;
    for (const char* leg : kLegs) header += std::string(",normal_force_") + leg;
    header += ",ctrl_state,ctrl_gait,phase,mpc_status,mpc_solve_ms,mpc_iterations,fault,ctrl_height";
    for (const char* leg : kLegs) {
      for (const char* axis : {"x", "y", "z"}) header += std::string(",force_") + leg + "_" + axis;
    }
    for (const char* leg : kLegs) header += std::string(",stance_") + leg;
    for (const char* leg : kLegs) {
      for (const char* axis : {"x", "y", "z"}) {
        header += std::string(",foothold_") + leg + "_" + axis;
      }
    }
    header += ",missed_commands,latency_ms\n";
    std::fputs(header.c_str(), file_);
  }
  ~CsvLog() {
    Flush(0);
    if (file_ != nullptr) std::fclose(file_);
  }
  bool enabled() const { return file_ != nullptr; }
  void Add(uint64_t seq, std::string row) { pending_.push_back({seq, std::move(row), -1.0}); }
  void SetLatency(uint64_t seq, double ms) {
    for (auto it = pending_.rbegin(); it != pending_.rend(); ++it) {
      if (it->seq == seq) {
        it->latency_ms = ms;
        break;
      }
    }
    Flush(kMaxPending);
  }
  /// Writes rows from the front until at most `keep` rows without latency remain.
  void Flush(std::size_t keep) {
    while (!pending_.empty() && (pending_.front().latency_ms >= 0.0 || pending_.size() > keep)) {
      const Row& row = pending_.front();
      if (file_ != nullptr) {
        std::fputs(row.text.c_str(), file_);
        if (row.latency_ms >= 0.0) std::fprintf(file_, "%.4f", row.latency_ms);
        std::fputc('\n', file_);
      }
      pending_.pop_front();
    }
  }

 private:
  static constexpr std::size_t kMaxPending = 50;
  struct Row {
    uint64_t seq;
    std::string text;
    double latency_ms;
  };
  std::FILE* file_ = nullptr;
  std::deque<Row> pending_;
};

void AppendF(std::string* out, const char* format, double value) {
  char buffer[48];
  std::snprintf(buffer, sizeof(buffer), format, value);
  *out += buffer;
}

// How far ahead of its time a command is published (s of sim time); see apply_at.
constexpr double kCommandLead = 0.1;
/// A new sim_session counts as a sim restart only after this long (s, wall) without a
/// state of ours; before that it is a second simulator, ignored and counted. (The service
/// waits for its stale timeout, 5 s in lock-step; 1 s here rides out a loaded machine.)
constexpr double kRestartSilence = 1.0;

msg::GaitCommand ToMessage(const MissionCommand& c, uint64_t seq) {
  msg::GaitCommand m;
  m.seq(seq);
  m.stamp(c.t);
  // Commands at the very start wait for kCommandLead: the first state samples race the
  // command's delivery, and a defined tick is the point.
  m.apply_at(std::max(c.t, kCommandLead));
  m.mode(c.mode);
  m.gait(c.gait);
  m.vx(c.vx);
  m.vy(c.vy);
  m.yaw_rate(c.yaw_rate);
  m.body_height(c.height);
  m.step_height(c.step_height);
  m.gait_period(c.gait_period);
  return m;
}

double Seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

}  // namespace

const char* ToString(RunOutcome outcome) {
  switch (outcome) {
    case RunOutcome::kCompleted: return "completed";
    case RunOutcome::kNoState: return "no_state";
    case RunOutcome::kStateStopped: return "state_stopped";
    case RunOutcome::kInterrupted: return "interrupted";
  }
  return "unknown";
}

void RequestStop() { g_stop.store(true); }

RunOutcome RunMission(const Mission& mission, const RunnerOptions& options,
                      nlohmann::json* summary_out) {
  dds::Participant participant(options.dds, "quadmpc-mission");
  auto command_writer = participant.MakeWriter<msg::GaitCommand>();
  // Match the service's command reader before subscribing the state: a lock-step sim that
  // waits for our state reader then starts only once our commands can reach the service,
  // so even the first command is applied on its tick (apply_at). Bounded: without a
  // service the run goes on (and the first-state timeout reports what is missing).
  const double match_wait = std::min(options.first_state_timeout, 10.0);
  if (!command_writer.WaitForMatch(std::chrono::milliseconds(static_cast<int>(match_wait * 1000)))) {
    std::fprintf(stderr, "quadmpc-mission: no GaitCommand reader (service) matched within %.0f s; going on\n",
                 match_wait);
  }
  // A first command due before kCommandLead goes out now, before the state reader exists
  // (so before a waiting lock-step sim can start): it is at the service in time for its tick.
  std::size_t next_published = 0;
  uint64_t command_seq = 0;
  std::size_t commands_sent = 0;
  if (!mission.commands.empty() && mission.commands[0].t < kCommandLead &&
      command_writer.Write(ToMessage(mission.commands[0], ++command_seq))) {
    ++commands_sent;
    next_published = 1;
    // Matched is not delivered: wait until the service's reader has acknowledged it.
    command_writer.get()->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(2, 0));
  }
  dds::EndpointOptions deep;
  deep.depth = 256;   // record every state sample even when this process lags briefly
  auto state_reader = participant.MakeReader<msg::RobotState>(deep);
  auto joint_reader = participant.MakeReader<msg::JointCommand>(deep);
  auto forces_reader = participant.MakeReader<msg::FootForces>();
  dds::EndpointOptions status_depth;
  status_depth.depth = 64;
  auto status_reader = participant.MakeReader<msg::ControllerStatus>(status_depth);

  fdds::WaitSet waitset;
  for (fdds::DataReader* r : {state_reader.get(), joint_reader.get(), forces_reader.get(),
                              status_reader.get()}) {
    r->get_statuscondition().set_enabled_statuses(fdds::StatusMask::data_available());
    waitset.attach_condition(r->get_statuscondition());
  }

  CsvLog csv(options.csv_path);
  MissionMetrics metrics(options.metrics);
  LatencyTracker latency;

  msg::RobotState state;
  msg::JointCommand joint;
  msg::FootForces forces;
  msg::ControllerStatus status;
  bool have_forces = false, have_status = false;
  ControllerSnapshot snapshot;
  double last_solve_time = -1.0;
  uint32_t last_iterations = 0;
  msg::Fault last_fault = msg::FAULT_NONE;
  nlohmann::json faults = nlohmann::json::array();

  std::size_t next_command = 0;
  const MissionCommand* current = nullptr;
  std::size_t write_failures = 0;
  std::size_t states_received = 0, states_repeated = 0, joint_commands_received = 0;
  std::size_t status_received = 0, forces_received = 0, sim_restarts = 0;
  dds::ForeignSessions foreign;  // states of a second simulator while ours is live
  uint64_t last_state_seq = 0;
  uint32_t sim_session = 0;
  bool have_state = false;
  uint32_t missed = 0, rejected = 0, watchdog = 0;
  double sim_t = 0.0;

  const Clock::time_point start = Clock::now();
  Clock::time_point last_state_wall = start, first_state_wall = start;
  Clock::time_point last_progress = start - std::chrono::seconds(1);
  RunOutcome outcome = RunOutcome::kCompleted;
  bool done = false;

  auto progress = [&](bool final_line) {
    if (options.progress == RunnerOptions::Progress::kNone) return;
    const msg::Mode mode = current ? current->mode : msg::MODE_PASSIVE;
    const msg::Gait gait = current ? current->gait : msg::GAIT_STAND;
    const double speed = have_state ? std::hypot(state.linear_velocity()[0],
                                                 state.linear_velocity()[1])
                                    : 0.0;
    if (options.progress == RunnerOptions::Progress::kJson) {
      nlohmann::json line = {{"event", "progress"},
                             {"t", sim_t},
                             {"duration", mission.duration},
                             {"mode", ToString(mode)},
                             {"gait", ToString(gait)},
                             {"cmd_vx", current ? current->vx : 0.0},
                             {"cmd_vy", current ? current->vy : 0.0},
                             {"cmd_yaw_rate", current ? current->yaw_rate : 0.0},
                             {"speed", speed},
                             {"height", have_state ? state.position()[2] : 0.0},
                             {"state", have_status ? ToString(status.state()) : "none"},
                             {"fault", have_status ? ToString(status.fault()) : "none"},
                             {"fell", metrics.fell()},
                             {"wall", Seconds(Clock::now() - start)}};
      std::printf("%s\n", line.dump().c_str());
      std::fflush(stdout);
    } else {
      std::fprintf(stderr, "\r[mission] t %6.2f / %.1f s  mode %-10s gait %-6s speed %4.2f m/s  %s",
                   sim_t, mission.duration, ToString(mode), ToString(gait), speed,
                   have_status ? ToString(status.state()) : "(no controller status)");
      if (final_line) std::fputc('\n', stderr);
      std::fflush(stderr);
    }
  };

  while (!done) {
    if (g_stop.load()) {
      outcome = RunOutcome::kInterrupted;
      break;
    }
    fdds::ConditionSeq active;
    (void)waitset.wait(active, eprosima::fastrtps::Duration_t(0, 100'000'000));
    const Clock::time_point now = Clock::now();

    double receipt = 0.0;
    while (status_reader.Take(&status)) {
      have_status = true;
      ++status_received;
      snapshot.state = status.state();
      snapshot.body_height = status.body_height();
      if (status.mpc_status() != msg::MPC_NOT_RUN &&
          (status.mpc_solve_time() != last_solve_time ||
           status.mpc_iterations() != last_iterations)) {
        last_solve_time = status.mpc_solve_time();
        last_iterations = status.mpc_iterations();
        metrics.AddSolveTime(status.mpc_solve_time() * 1e3);
      }
      if (status.fault() != last_fault && status.fault() != msg::FAULT_NONE) {
        faults.push_back({{"t", status.stamp()},
                          {"fault", ToString(status.fault())},
                          {"state", ToString(status.state())}});
      }
      last_fault = status.fault();
    }
    while (forces_reader.Take(&forces)) {
      have_forces = true;
      ++forces_received;
    }
    while (TakeTimed(state_reader, &state, &receipt)) {
      if (have_state && state.sim_session() == sim_session && state.seq() <= last_state_seq) {
        ++states_repeated;  // a lock-step sim's resend of an unanswered state
        continue;
      }
      if (have_state && state.sim_session() != sim_session &&
          Seconds(now - last_state_wall) < kRestartSilence) {
        // As the service does: a restarted sim comes after a silence; a session that
        // publishes while ours is live is a second simulator on the domain.
        if (foreign.Count(state.sim_session())) {
          std::fprintf(stderr,
                       "\nquadmpc-mission: RobotState from another simulator (session %u) while "
                       "session %u is live: ignored (is a second sim on domain %d?)\n",
                       state.sim_session(), sim_session, options.dds.domain);
        }
        continue;
      }
      ++states_received;
      const double state_latency_ms = latency.StateReceived(state.seq(), receipt);
      if (state_latency_ms >= 0.0) metrics.AddLatency(state_latency_ms);
      if (!have_state) {
        have_state = true;
        first_state_wall = now;
        sim_session = state.sim_session();
      } else if (state.sim_session() != sim_session) {
        ++sim_restarts;
        sim_session = state.sim_session();
      }
      last_state_wall = now;
      last_state_seq = state.seq();
      sim_t = state.stamp();
      missed = state.missed_commands();
      rejected = state.rejected_commands();
      watchdog = state.watchdog_trips();

      // Publish each command kCommandLead s of sim time ahead of its t, with apply_at = t:
      // the service applies it on the tick that reaches t (reproducible in lock-step). At
      // most one is in flight: the next goes out once the previous one's time has come.
      while (next_published < mission.commands.size() &&
             mission.commands[next_published].t - kCommandLead <= sim_t &&
             (next_published == 0 || mission.commands[next_published - 1].t <= sim_t)) {
        if (command_writer.Write(ToMessage(mission.commands[next_published], ++command_seq))) {
          ++commands_sent;
        } else {
          ++write_failures;
        }
        ++next_published;
      }
      while (next_command < mission.commands.size() && mission.commands[next_command].t <= sim_t) {
        current = &mission.commands[next_command++];
      }

      StateSample sample;
      sample.t = sim_t;
      for (int i = 0; i < 3; ++i) {
        sample.position[i] = state.position()[i];
        sample.velocity_world[i] = state.linear_velocity()[i];
      }
      for (int i = 0; i < 4; ++i) sample.orientation[i] = state.orientation()[i];
      sample.yaw_rate = state.angular_velocity_world()[2];
      metrics.AddState(sample, current, have_status ? &snapshot : nullptr);

      if (csv.enabled()) {
        const auto rpy = RollPitchYaw(sample.orientation);
        const double c = std::cos(rpy[2]), s = std::sin(rpy[2]);
        const double vx = c * sample.velocity_world[0] + s * sample.velocity_world[1];
        const double vy = -s * sample.velocity_world[0] + c * sample.velocity_world[1];
        std::string row;
        row.reserve(1024);
        AppendF(&row, "%.4f", sim_t);
        row += "," + std::to_string(state.seq());
        for (double v : {sample.position[0], sample.position[1], sample.position[2]}) {
          AppendF(&row, ",%.5f", v);
        }
        for (double v : rpy) AppendF(&row, ",%.4f", v * 180.0 / M_PI);
        AppendF(&row, ",%.5f", vx);
        AppendF(&row, ",%.5f", vy);
        AppendF(&row, ",%.5f", sample.velocity_world[2]);
        AppendF(&row, ",%.5f", sample.yaw_rate);
        row += std::string(",") + (current ? ToString(current->mode) : "") + "," +
               (current ? ToString(current->gait) : "");
        for (double v : {current ? current->vx : 0.0, current ? current->vy : 0.0,
                         current ? current->yaw_rate : 0.0, current ? current->height : 0.0}) {
          AppendF(&row, ",%.4f", v);
        }
        AppendF(&row, ",%.4f", metrics.TargetHeight(current, have_status ? &snapshot : nullptr));
        row += metrics.active() ? ",1" : ",0";
        for (int i = 0; i < 4; ++i) row += state.foot_contact()[i] ? ",1" : ",0";
        for (int i = 0; i < 4; ++i) AppendF(&row, ",%.2f", state.foot_normal_force()[i]);
        if (have_status) {
          row += std::string(",") + ToString(status.state()) + "," + ToString(status.gait());
          AppendF(&row, ",%.4f", status.phase());
          row += std::string(",") + ToString(status.mpc_status());
          AppendF(&row, ",%.4f", status.mpc_solve_time() * 1e3);
          row += "," + std::to_string(status.mpc_iterations()) + "," + ToString(status.fault());
          AppendF(&row, ",%.4f", status.measured_height());
        } else {
          row += ",,,,,,,,";
        }
        if (have_forces) {
          for (int i = 0; i < 4; ++i) {
            for (int k = 0; k < 3; ++k) AppendF(&row, ",%.2f", forces.force()[i][k]);
          }
          for (int i = 0; i < 4; ++i) row += forces.stance()[i] ? ",1" : ",0";
          for (int i = 0; i < 4; ++i) {
            for (int k = 0; k < 3; ++k) AppendF(&row, ",%.4f", forces.foothold()[i][k]);
          }
        } else {
          row += std::string(12 + 4 + 12, ',');
        }
        row += "," + std::to_string(missed) + ",";
        csv.Add(state.seq(), std::move(row));
        if (state_latency_ms >= 0.0) csv.SetLatency(state.seq(), state_latency_ms);
      }
      if (sim_t >= mission.duration) {
        done = true;
        break;
      }
    }
    while (TakeTimed(joint_reader, &joint, &receipt)) {
      ++joint_commands_received;
      const double ms = latency.CommandReceived(joint.state_seq(), receipt);
      if (ms >= 0.0) {
        metrics.AddLatency(ms);
        csv.SetLatency(joint.state_seq(), ms);
      }
    }

    if (!have_state && Seconds(now - start) > options.first_state_timeout) {
      outcome = RunOutcome::kNoState;
      break;
    }
    if (have_state && !done && Seconds(now - last_state_wall) > options.state_timeout) {
      outcome = RunOutcome::kStateStopped;
      break;
    }
    if (Seconds(now - last_progress) >= 0.2 || done) {
      last_progress = now;
      progress(done);
    }
  }
  if (outcome != RunOutcome::kCompleted && options.progress == RunnerOptions::Progress::kLine) {
    std::fputc('\n', stderr);
  }
  // The JointCommand answering the last state may still be in flight: give it 50 ms.
  {
    double receipt = 0.0;
    const Clock::time_point until = Clock::now() + std::chrono::milliseconds(50);
    while (Clock::now() < until && outcome == RunOutcome::kCompleted) {
      if (joint_reader.WaitForData(std::chrono::milliseconds(10)) &&
          TakeTimed(joint_reader, &joint, &receipt)) {
        ++joint_commands_received;
        const double ms = latency.CommandReceived(joint.state_seq(), receipt);
        if (ms >= 0.0) {
          metrics.AddLatency(ms);
          csv.SetLatency(joint.state_seq(), ms);
        }
        if (joint.state_seq() >= last_state_seq) break;
      }
    }
  }
  csv.Flush(0);

  const MissionSummary summary = metrics.Summarize();
  nlohmann::json out = ToJson(summary);
  out["mission"] = mission.name;
  out["start_pose"] = mission.start_pose;
  out["mission_duration_s"] = mission.duration;
  out["outcome"] = ToString(outcome);
  out["missed_commands"] = missed;
  out["rejected_commands"] = rejected;
  out["watchdog_trips"] = watchdog;
  out["faults"] = faults;
  out["fault_counters"] = nlohmann::json::object();
  if (have_status) {
    out["fault_counters"] = {{"rejected_states", status.rejected_states()},
                             {"stale_state_events", status.stale_state_events()},
                             {"clamped_commands", status.clamped_commands()},
                             {"mpc_failures", status.mpc_failures()},
                             {"mpc_late", status.mpc_late()},
                             {"early_contacts", status.early_contacts()},
                             {"late_contacts", status.late_contacts()}};
    out["formulation_horizon_steps"] = status.horizon_steps();
    out["mpc_dt"] = status.mpc_dt();
  }
  const double wall = have_state ? Seconds(last_state_wall - first_state_wall) : 0.0;
  out["run"] = {{"domain", options.dds.domain},
                {"profile", options.dds.profile},
                {"states_received", states_received},
                {"states_repeated", states_repeated},
                {"joint_commands_received", joint_commands_received},
                {"joint_commands_unmatched", latency.unmatched_commands()},
                {"status_received", status_received},
                {"foot_forces_received", forces_received},
                {"commands_sent", commands_sent},
                {"command_write_failures", write_failures},
                {"sim_restarts", sim_restarts},
                {"states_foreign", foreign.states()},
                {"wall_time_s", wall},
                {"realtime_factor", wall > 0 ? summary.duration_s / wall : 0.0}};
  *summary_out = out;
  return outcome;
}

}  // namespace quadmpc::clients
