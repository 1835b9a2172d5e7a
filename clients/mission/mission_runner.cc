#include "clients/mission/mission_runner.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include <fastdds/dds/core/condition/WaitSet.hpp>

#include "clients/common/msg_names.h"
#include "clients/mission/estimation_metrics.h"
#include "clients/mission/state_records.h"
#include "idl/dds/foreign_sessions.h"
#include "idl/dds/participant.h"

namespace quadmpc::clients {
namespace {

namespace fdds = eprosima::fastdds::dds;
using Clock = std::chrono::steady_clock;

std::atomic<bool> g_stop{false};

constexpr const char* kLegs[4] = {"FR", "FL", "RR", "RL"};

/// Wall-clock time in s at which a sample was written (the middleware's source
/// timestamp), or now when it has none.
double WriteTime(const fdds::SampleInfo& info) {
  const auto& ts = info.source_timestamp;
  if (ts.seconds() > 0) return ts.seconds() + ts.nanosec() * 1e-9;
  const auto now = std::chrono::system_clock::now().time_since_epoch();
  return std::chrono::duration<double>(now).count();
}

/// Takes the next valid sample with its write time; false when none is left.
template <class T>
bool TakeTimed(dds::Reader<T>& reader, T* sample, double* written) {
  fdds::SampleInfo info;
  while (reader.get()->take_next_sample(sample, &info) ==
         eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
    if (info.valid_data) {
      *written = WriteTime(info);
      return true;
    }
  }
  return false;
}

/// The CSV log: a header, then one row per StateRecord.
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
    header +=
        ",answer_seq,ctrl_state,ctrl_gait,phase,mpc_status,qp_status,mpc_solve_ms,"
        "mpc_iterations,mpc_solves,fault,ctrl_height";
    for (const char* leg : kLegs) {
      for (const char* axis : {"x", "y", "z"}) header += std::string(",force_") + leg + "_" + axis;
    }
    for (const char* leg : kLegs) header += std::string(",stance_") + leg;
    for (const char* leg : kLegs) {
      for (const char* axis : {"x", "y", "z"}) {
        header += std::string(",foothold_") + leg + "_" + axis;
      }
    }
    header += ",missed_commands,latency_ms";
    // The estimate the controller stepped on (its answer to this very state).
    header += ",est_x,est_y,est_z,est_vx,est_vy,est_yaw_deg";
    for (const char* leg : kLegs) header += std::string(",contact_believed_") + leg;
    header += ",estimator_health\n";
    std::fputs(header.c_str(), file_);
  }
  ~CsvLog() {
    if (file_ != nullptr) std::fclose(file_);
  }
  CsvLog(const CsvLog&) = delete;
  CsvLog& operator=(const CsvLog&) = delete;
  bool enabled() const { return file_ != nullptr; }
  void Write(const std::string& row) {
    std::fputs(row.c_str(), file_);
    std::fputc('\n', file_);
  }

 private:
  std::FILE* file_ = nullptr;
};

void AppendF(std::string* out, const char* format, double value) {
  char buffer[48];
  std::snprintf(buffer, sizeof(buffer), format, value);
  *out += buffer;
}

/// The earliest apply_at of a command (s of sim time): commands at the very start wait
/// for it, since the first state samples race the command's delivery.
constexpr double kCommandLead = 0.1;
/// Bounds on one step of the state stream (as the service's StateGate, more generous):
/// a sample beyond them is counted as implausible and not recorded.
constexpr double kMaxStampJump = 1.0;   // s of sim time
constexpr uint64_t kMaxSeqJump = 1000;  // states (the writers' repair depth)
/// Commands published ahead of their time: the service queues them by apply_at, so each
/// takes effect on its tick however far this process lags (half the service's queue).
constexpr std::size_t kCommandsAhead = dds::kCommandQueueDepth / 2;
/// The lease our commands carry (s of sim time, the service's time base) and how often we
/// refresh it: the service slows to a stand when we fall silent longer (a killed runner
/// leaves no robot trotting). Refreshes are the latest published command again, same seq:
/// the service only renews the lease with them, so the schedule (apply_at) stays exact
/// and a lock-step run stays reproducible.
constexpr double kCommandLease = 2.0;
constexpr double kLeaseRefresh = 0.1;
/// A new sim_session counts as a sim restart only after this long (s, wall) without a
/// state of ours; before that it is a second simulator, ignored and counted. (The service
/// waits for its stale timeout, 5 s in lock-step; 1 s here rides out a loaded machine.)
constexpr double kRestartSilence = 1.0;

/// The fields the metrics use are finite and the trunk is where a robot can be (the
/// bounds of the service's StateGate): a broken sample is not scored.
bool Plausible(const msg::RobotState& s) {
  auto finite = [](const auto& a) {
    for (double v : a) {
      if (!std::isfinite(v)) return false;
    }
    return true;
  };
  if (!std::isfinite(s.stamp()) || !finite(s.position()) || !finite(s.orientation()) ||
      !finite(s.linear_velocity()) || !finite(s.angular_velocity_world())) {
    return false;
  }
  const auto& p = s.position();
  const auto& q = s.orientation();
  const double norm = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  return std::abs(p[0]) <= 1e4 && std::abs(p[1]) <= 1e4 && p[2] >= -1.0 && p[2] <= 5.0 &&
         std::abs(norm - 1.0) <= 0.1;
}

msg::GaitCommand ToMessage(const MissionCommand& c, uint64_t seq) {
  msg::GaitCommand m;
  m.seq(seq);
  m.stamp(c.t);
  m.apply_at(std::max(c.t, kCommandLead));
  m.mode(c.mode);
  m.gait(c.gait);
  m.vx(c.vx);
  m.vy(c.vy);
  m.yaw_rate(c.yaw_rate);
  m.body_height(c.height);
  m.step_height(c.step_height);
  m.gait_period(c.gait_period);
  m.source(msg::SOURCE_MISSION);
  m.lease(kCommandLease);
  return m;
}

double Seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

/// The truth of `state` and the estimate in `status`, the controller's answer to it.
EstimationSample ToEstimationSample(const msg::RobotState& state,
                                    const msg::ControllerStatus& status) {
  EstimationSample s;
  s.t = state.stamp();
  for (int k = 0; k < 3; ++k) {
    s.truth.position[k] = state.position()[k];
    s.truth.velocity_world[k] = state.linear_velocity()[k];
    s.estimate.position[k] = status.estimated_position()[k];
    s.estimate.velocity_world[k] = status.estimated_velocity()[k];
  }
  for (int k = 0; k < 4; ++k) {
    s.truth.orientation[k] = state.orientation()[k];
    s.estimate.orientation[k] = status.estimated_orientation()[k];
    s.truth.contact[k] = state.foot_contact()[k];
    s.estimate.contact[k] = status.contact_believed()[k];
  }
  s.controller_state = status.state();
  s.source = status.estimation_source();
  s.health = status.estimator_health();
  s.estimator_resets = status.estimator_resets();
  return s;
}

/// One mission run: the DDS endpoints, the record of what arrives and the metrics.
/// Run() takes what the readers hold, publishes commands ahead of their time, and turns
/// each completed StateRecord into metrics and a CSV row.
class MissionRun {
 public:
  MissionRun(const Mission& mission, const RunnerOptions& options);
  /// Runs the mission to its end (or a timeout, or RequestStop()); every state received
  /// is recorded before it returns.
  RunOutcome Run();
  nlohmann::json Summary(RunOutcome outcome) const;

 private:
  RunOutcome Loop();
  void PublishFirstCommands();
  void PublishDueCommands(double sim_t);
  /// Takes every sample the readers hold; sets done_ when the mission's time has come.
  void TakeSamples(Clock::time_point now);
  /// A state of ours (or of a restarted sim); false when it is another sim's or a repeat.
  bool AcceptState(const msg::RobotState& state, Clock::time_point now);
  /// Lists a new fault of the service's (each change to a fault other than none).
  void NoteFault(const msg::ControllerStatus& status);
  /// Hands every ready record to Record(); all of them when `flush`.
  void DrainRecords(bool flush);
  void Record(const StateRecord& record);
  std::string CsvRow(const StateRecord& record, const StateSample& sample,
                     const msg::ControllerStatus* status) const;
  /// The estimate columns of the CSV row: from the record's own answer, else empty.
  static void AppendEstimate(const StateRecord& record, std::string* row);
  void WaitForLastAnswers();
  void Progress(bool final_line) const;

  const Mission& mission_;
  const RunnerOptions& options_;
  dds::Participant participant_;
  dds::Writer<msg::GaitCommand> command_writer_;
  dds::Reader<msg::RobotState> state_reader_;
  dds::Reader<msg::JointCommand> joint_reader_;
  dds::Reader<msg::FootForces> forces_reader_;
  dds::Reader<msg::ControllerStatus> status_reader_;
  fdds::WaitSet waitset_;

  CsvLog csv_;
  MissionMetrics metrics_;
  EstimationMetrics estimation_;
  StateRecords records_;

  // Commands.
  std::size_t next_published_ = 0;
  uint64_t command_seq_ = 0;
  std::size_t commands_sent_ = 0, write_failures_ = 0;
  msg::GaitCommand last_published_;  // sent again to keep the lease
  double last_refresh_t_ = 0.0;      // sim time of the latest command or refresh
  std::size_t lease_refreshes_ = 0;
  std::size_t next_command_ = 0;             // in record (sim time) order
  const MissionCommand* current_ = nullptr;  // in force at the latest record

  // The raw streams, as they arrive.
  msg::RobotState state_;
  msg::JointCommand joint_;
  msg::FootForces forces_;
  msg::ControllerStatus status_;
  bool have_state_ = false;
  uint32_t sim_session_ = 0;
  uint64_t last_state_seq_ = 0;
  double sim_t_ = 0.0;
  std::size_t states_received_ = 0, states_repeated_ = 0, joint_commands_received_ = 0;
  std::size_t status_received_ = 0, forces_received_ = 0, sim_restarts_ = 0;
  std::size_t states_implausible_ = 0;
  bool have_candidate_ = false;  // the last state was out of order only (a gap, or a lie)
  uint64_t candidate_seq_ = 0;
  double candidate_stamp_ = 0.0;
  uint64_t states_published_ = 0;  // the sim's seqs seen, over every session
  dds::ForeignSessions foreign_;   // states of a second simulator while ours is live
  Clock::time_point start_, last_state_wall_, first_state_wall_;
  bool done_ = false;

  // What the records said, in record order.
  bool have_record_status_ = false;
  msg::ControllerStatus record_status_;  // the latest answer recorded
  msg::ControllerStatus latest_status_;  // the newest status received (by its seq)
  uint64_t last_solves_ = 0;
  msg::Fault last_fault_ = msg::FAULT_NONE;
  nlohmann::json faults_ = nlohmann::json::array();
  uint32_t missed_ = 0, rejected_ = 0, watchdog_ = 0;
};

dds::EndpointOptions KeepAll() {
  dds::EndpointOptions options;
  options.keep_all = true;
  return options;
}

dds::EndpointOptions CommandQueueDepth() {
  dds::EndpointOptions options;
  options.depth = dds::kCommandQueueDepth;
  return options;
}

MissionRun::MissionRun(const Mission& mission, const RunnerOptions& options)
    : mission_(mission),
      options_(options),
      participant_(options.dds, "quadmpc-mission"),
      command_writer_(participant_.MakeWriter<msg::GaitCommand>(CommandQueueDepth())),
      csv_(options.csv_path),
      metrics_(options.metrics),
      estimation_(options.estimation) {
  PublishFirstCommands();
  // Every sample recorded, however far this process lags (idl/dds/topics.h). The
  // service's streams are matched before the state reader exists, so the sim (which
  // waits for that reader) starts only when the answers to its first states reach us.
  joint_reader_ = participant_.MakeReader<msg::JointCommand>(KeepAll());
  forces_reader_ = participant_.MakeReader<msg::FootForces>(KeepAll());
  status_reader_ = participant_.MakeReader<msg::ControllerStatus>(KeepAll());
  const auto match_wait = std::chrono::milliseconds(
      static_cast<int>(std::min(options_.first_state_timeout, 10.0) * 1000));
  if (!joint_reader_.WaitForMatch(match_wait) || !forces_reader_.WaitForMatch(match_wait) ||
      !status_reader_.WaitForMatch(match_wait)) {
    std::fprintf(stderr,
                 "quadmpc-mission: the service's JointCommand, FootForces or "
                 "ControllerStatus writer not matched; going on\n");
  }
  state_reader_ = participant_.MakeReader<msg::RobotState>(KeepAll());
  for (fdds::DataReader* r :
       {state_reader_.get(), joint_reader_.get(), forces_reader_.get(), status_reader_.get()}) {
    r->get_statuscondition().set_enabled_statuses(fdds::StatusMask::data_available());
    waitset_.attach_condition(r->get_statuscondition());
  }
}

void MissionRun::PublishFirstCommands() {
  // Match the service's command reader before subscribing the state: a lock-step sim that
  // waits for our state reader then starts only once our commands can reach the service,
  // so even the first command is applied on its tick (apply_at). Bounded: without a
  // service the run goes on (and the first-state timeout reports what is missing).
  const double match_wait = std::min(options_.first_state_timeout, 10.0);
  if (!command_writer_.WaitForMatch(
          std::chrono::milliseconds(static_cast<int>(match_wait * 1000)))) {
    std::fprintf(
        stderr,
        "quadmpc-mission: no GaitCommand reader (service) matched within %.0f s; going on\n",
        match_wait);
  }
  // The first commands go out now, before the state reader exists (so before a waiting
  // lock-step sim can start). Matched is not delivered: wait until the service's reader
  // has acknowledged them.
  PublishDueCommands(0.0);
  if (commands_sent_ > 0) {
    command_writer_.get()->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(2, 0));
  }
}

void MissionRun::PublishDueCommands(double sim_t) {
  // Command i goes out once command i - kCommandsAhead has taken effect: the service's
  // queue never holds more than it can, and each command is there long before its tick.
  const auto& commands = mission_.commands;
  while (
      next_published_ < commands.size() &&
      (next_published_ < kCommandsAhead || commands[next_published_ - kCommandsAhead].t <= sim_t)) {
    last_published_ = ToMessage(commands[next_published_], ++command_seq_);
    if (command_writer_.Write(last_published_)) {
      ++commands_sent_;
    } else {
      ++write_failures_;
    }
    ++next_published_;
    last_refresh_t_ = sim_t;
  }
  // Keep the lease: the latest command again (the service renews the lease, applies nothing).
  if (next_published_ > 0 &&
      (sim_t - last_refresh_t_ >= kLeaseRefresh || sim_t < last_refresh_t_)) {
    if (!command_writer_.Write(last_published_)) ++write_failures_;
    ++lease_refreshes_;
    last_refresh_t_ = sim_t;
  }
}

bool MissionRun::AcceptState(const msg::RobotState& state, Clock::time_point now) {
  if (have_state_ && state.sim_session() == sim_session_ && state.seq() <= last_state_seq_) {
    ++states_repeated_;  // a lock-step sim's resend of an unanswered state
    return false;
  }
  const bool plausible = Plausible(state);
  const bool in_order = !have_state_ || state.sim_session() != sim_session_ ||
                        (state.stamp() > sim_t_ && state.stamp() <= sim_t_ + kMaxStampJump &&
                         state.seq() <= last_state_seq_ + kMaxSeqJump);
  // As the service's border does: one sample from the future (or the past) is not the new
  // normal and cannot end the mission early; a real gap is told apart by the sample after
  // it, which continues the one rejected.
  const bool continues_candidate = have_candidate_ && state.seq() == candidate_seq_ + 1 &&
                                   state.stamp() > candidate_stamp_ &&
                                   state.stamp() <= candidate_stamp_ + kMaxStampJump;
  have_candidate_ = plausible && !in_order && !continues_candidate;
  candidate_seq_ = state.seq();
  candidate_stamp_ = state.stamp();
  if (!plausible || (!in_order && !continues_candidate)) {
    if (++states_implausible_ <= 5) {
      std::fprintf(stderr,
                   "\nquadmpc-mission: RobotState seq %llu stamp %g implausible after seq %llu "
                   "stamp %g: not recorded\n",
                   static_cast<unsigned long long>(state.seq()), state.stamp(),
                   static_cast<unsigned long long>(last_state_seq_), sim_t_);
    }
    return false;
  }
  if (have_state_ && state.sim_session() != sim_session_) {
    if (Seconds(now - last_state_wall_) < kRestartSilence) {
      // As the service does: a restarted sim comes after a silence; a session that
      // publishes while ours is live is a second simulator on the domain.
      if (foreign_.Count(state.sim_session())) {
        std::fprintf(stderr,
                     "\nquadmpc-mission: RobotState from another simulator (session %u) while "
                     "session %u is live: ignored (is a second sim on domain %d?)\n",
                     state.sim_session(), sim_session_, options_.dds.domain);
      }
      return false;
    }
    ++sim_restarts_;
    DrainRecords(true);  // the old session's records out first
    records_.NewSession();
    estimation_.NewSession();
    last_state_seq_ = 0;
  }
  if (!have_state_) first_state_wall_ = now;
  have_state_ = true;
  sim_session_ = state.sim_session();
  states_published_ += state.seq() - last_state_seq_;
  last_state_seq_ = state.seq();
  last_state_wall_ = now;
  return true;
}

void MissionRun::TakeSamples(Clock::time_point now) {
  double written = 0.0;
  while (TakeTimed(status_reader_, &status_, &written)) {
    ++status_received_;
    records_.AddStatus(status_, written);
    NoteFault(status_);
  }
  while (TakeTimed(forces_reader_, &forces_, &written)) {
    ++forces_received_;
    records_.AddForces(forces_, written);
  }
  while (TakeTimed(joint_reader_, &joint_, &written)) {
    ++joint_commands_received_;
    records_.AddCommand(joint_.state_seq(), joint_.stamp(), written);
  }
  while (!done_ && TakeTimed(state_reader_, &state_, &written)) {
    if (!AcceptState(state_, now)) continue;
    ++states_received_;
    records_.AddState(state_, written);
    sim_t_ = state_.stamp();
    PublishDueCommands(sim_t_);
    done_ = sim_t_ >= mission_.duration;
  }
}

void MissionRun::NoteFault(const msg::ControllerStatus& status) {
  // From every status as it arrives, not the joined records: the answer to a state the
  // service rejected is no row of the log, but its fault is part of the run.
  if (status.fault() != last_fault_ && status.fault() != msg::FAULT_NONE) {
    faults_.push_back({{"t", status.stamp()},
                       {"state_seq", status.state_seq()},
                       {"fault", ToString(status.fault())},
                       {"rejection", ToString(status.rejection())},
                       {"state", ToString(status.state())}});
  }
  last_fault_ = status.fault();
  if (status.seq() > latest_status_.seq()) latest_status_ = status;
}

void MissionRun::DrainRecords(bool flush) {
  StateRecord record;
  while (records_.Next(&record, flush)) Record(record);
}

void MissionRun::Record(const StateRecord& record) {
  const msg::RobotState& state = record.state;
  const double t = state.stamp();
  while (next_command_ < mission_.commands.size() && mission_.commands[next_command_].t <= t) {
    current_ = &mission_.commands[next_command_++];
  }
  if (record.has_status) {
    const msg::ControllerStatus& status = record.status;
    // One solve: the service's counter moved (every solve answers exactly one state).
    if (status.mpc_solves() > last_solves_ && status.mpc_status() != msg::MPC_NOT_RUN) {
      metrics_.AddSolveTime(status.mpc_solve_time() * 1e3);
    }
    last_solves_ = std::max(last_solves_, static_cast<uint64_t>(status.mpc_solves()));
    record_status_ = status;
    have_record_status_ = true;
  }
  if (record.has_command) metrics_.AddLatency(record.latency_ms);
  missed_ = state.missed_commands();
  rejected_ = state.rejected_commands();
  watchdog_ = state.watchdog_trips();

  StateSample sample;
  sample.t = t;
  for (int i = 0; i < 3; ++i) {
    sample.position[i] = state.position()[i];
    sample.velocity_world[i] = state.linear_velocity()[i];
  }
  for (int i = 0; i < 4; ++i) sample.orientation[i] = state.orientation()[i];
  sample.yaw_rate = state.angular_velocity_world()[2];
  // The controller's answer to this state, or (none seen) the latest answer before it.
  const msg::ControllerStatus* status = have_record_status_ ? &record_status_ : nullptr;
  ControllerSnapshot snapshot;
  if (status != nullptr) {
    snapshot.state = status->state();
    snapshot.body_height = status->body_height();
  }
  metrics_.AddState(sample, current_, status ? &snapshot : nullptr);
  // Only the answer to this very state says what the controller believed of it.
  if (record.has_status) estimation_.Add(ToEstimationSample(state, record.status));
  if (csv_.enabled()) csv_.Write(CsvRow(record, sample, status));
}

std::string MissionRun::CsvRow(const StateRecord& record, const StateSample& sample,
                               const msg::ControllerStatus* status) const {
  const msg::RobotState& state = record.state;
  const auto rpy = RollPitchYaw(sample.orientation);
  const double c = std::cos(rpy[2]), s = std::sin(rpy[2]);
  const double vx = c * sample.velocity_world[0] + s * sample.velocity_world[1];
  const double vy = -s * sample.velocity_world[0] + c * sample.velocity_world[1];
  std::string row;
  row.reserve(1024);
  AppendF(&row, "%.4f", sample.t);
  row += "," + std::to_string(state.seq());
  for (double v : sample.position) AppendF(&row, ",%.5f", v);
  for (double v : rpy) AppendF(&row, ",%.4f", v * 180.0 / M_PI);
  AppendF(&row, ",%.5f", vx);
  AppendF(&row, ",%.5f", vy);
  AppendF(&row, ",%.5f", sample.velocity_world[2]);
  AppendF(&row, ",%.5f", sample.yaw_rate);
  row += std::string(",") + (current_ ? ToString(current_->mode) : "") + "," +
         (current_ ? ToString(current_->gait) : "");
  for (double v : {current_ ? current_->vx : 0.0, current_ ? current_->vy : 0.0,
                   current_ ? current_->yaw_rate : 0.0, current_ ? current_->height : 0.0}) {
    AppendF(&row, ",%.4f", v);
  }
  ControllerSnapshot snapshot;
  if (status) snapshot = {status->state(), status->body_height()};
  AppendF(&row, ",%.4f", metrics_.TargetHeight(current_, status ? &snapshot : nullptr));
  row += metrics_.active() ? ",1" : ",0";
  for (int i = 0; i < 4; ++i) row += state.foot_contact()[i] ? ",1" : ",0";
  for (int i = 0; i < 4; ++i) AppendF(&row, ",%.2f", state.foot_normal_force()[i]);
  if (status != nullptr) {
    row += "," + std::to_string(status->state_seq());
    row += std::string(",") + ToString(status->state()) + "," + ToString(status->gait());
    AppendF(&row, ",%.4f", status->phase());
    row += std::string(",") + ToString(status->mpc_status()) + "," + ToString(status->qp_status());
    AppendF(&row, ",%.4f", status->mpc_solve_time() * 1e3);
    row += "," + std::to_string(status->mpc_iterations()) + "," +
           std::to_string(status->mpc_solves()) + "," + ToString(status->fault());
    AppendF(&row, ",%.4f", status->measured_height());
  } else {
    row += std::string(11, ',');
  }
  if (record.has_forces) {
    const msg::FootForces& forces = record.forces;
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
  row += "," + std::to_string(state.missed_commands()) + ",";
  if (record.has_command) AppendF(&row, "%.4f", record.latency_ms);
  AppendEstimate(record, &row);
  return row;
}

void MissionRun::AppendEstimate(const StateRecord& record, std::string* row) {
  if (!record.has_status) {
    *row += std::string(6 + 4 + 1, ',');
    return;
  }
  const msg::ControllerStatus& status = record.status;
  std::array<double, 4> q;
  std::array<double, 3> v_W;
  for (int k = 0; k < 4; ++k) q[k] = status.estimated_orientation()[k];
  for (int k = 0; k < 3; ++k) v_W[k] = status.estimated_velocity()[k];
  for (double v : status.estimated_position()) AppendF(row, ",%.5f", v);
  const auto v_H = InHeadingFrame(q, v_W);
  AppendF(row, ",%.5f", v_H[0]);
  AppendF(row, ",%.5f", v_H[1]);
  AppendF(row, ",%.4f", RollPitchYaw(q)[2] * 180.0 / M_PI);
  for (int i = 0; i < 4; ++i) *row += status.contact_believed()[i] ? ",1" : ",0";
  *row += std::string(",") + ToString(status.estimator_health());
}

void MissionRun::Progress(bool final_line) const {
  if (options_.progress == RunnerOptions::Progress::kNone) return;
  const MissionCommand* current = nullptr;
  for (const MissionCommand& c : mission_.commands) {
    if (c.t <= sim_t_) current = &c;
  }
  const msg::Mode mode = current ? current->mode : msg::MODE_PASSIVE;
  const msg::Gait gait = current ? current->gait : msg::GAIT_STAND;
  const bool have_status = status_received_ > 0;
  const double speed =
      have_state_ ? std::hypot(state_.linear_velocity()[0], state_.linear_velocity()[1]) : 0.0;
  if (options_.progress == RunnerOptions::Progress::kJson) {
    nlohmann::json line = {{"event", "progress"},
                           {"t", sim_t_},
                           {"duration", mission_.duration},
                           {"mode", ToString(mode)},
                           {"gait", ToString(gait)},
                           {"cmd_vx", current ? current->vx : 0.0},
                           {"cmd_vy", current ? current->vy : 0.0},
                           {"cmd_yaw_rate", current ? current->yaw_rate : 0.0},
                           {"speed", speed},
                           {"height", have_state_ ? state_.position()[2] : 0.0},
                           {"state", have_status ? ToString(status_.state()) : "none"},
                           {"fault", have_status ? ToString(status_.fault()) : "none"},
                           {"fell", metrics_.fell()},
                           {"wall", Seconds(Clock::now() - start_)}};
    std::printf("%s\n", line.dump().c_str());
    std::fflush(stdout);
  } else {
    std::fprintf(stderr, "\r[mission] t %6.2f / %.1f s  mode %-10s gait %-6s speed %4.2f m/s  %s",
                 sim_t_, mission_.duration, ToString(mode), ToString(gait), speed,
                 have_status ? ToString(status_.state()) : "(no controller status)");
    if (final_line) std::fputc('\n', stderr);
    std::fflush(stderr);
  }
}

RunOutcome MissionRun::Run() {
  const RunOutcome outcome = Loop();
  if (outcome == RunOutcome::kCompleted) WaitForLastAnswers();
  DrainRecords(true);  // whatever the outcome, everything received is recorded
  return outcome;
}

RunOutcome MissionRun::Loop() {
  start_ = last_state_wall_ = first_state_wall_ = Clock::now();
  Clock::time_point last_progress = start_ - std::chrono::seconds(1);
  while (!done_) {
    if (g_stop.load()) return RunOutcome::kInterrupted;
    fdds::ConditionSeq active;
    (void)waitset_.wait(active, eprosima::fastrtps::Duration_t(0, 100'000'000));
    const Clock::time_point now = Clock::now();
    TakeSamples(now);
    DrainRecords(false);
    if (!have_state_ && Seconds(now - start_) > options_.first_state_timeout) {
      return RunOutcome::kNoState;
    }
    if (have_state_ && !done_ && Seconds(now - last_state_wall_) > options_.state_timeout) {
      return RunOutcome::kStateStopped;
    }
    if (Seconds(now - last_progress) >= 0.2 || done_) {
      last_progress = now;
      Progress(done_);
    }
  }
  return RunOutcome::kCompleted;
}

void MissionRun::WaitForLastAnswers() {
  // The answers to the last states may still be in flight, or being repaired after a
  // loss on a loaded machine: wait (bounded) until every record is complete.
  const Clock::time_point until = Clock::now() + std::chrono::seconds(3);
  while (Clock::now() < until) {
    TakeSamples(Clock::now());
    DrainRecords(false);
    if (records_.pending() == 0) break;
    fdds::ConditionSeq active;
    (void)waitset_.wait(active, eprosima::fastrtps::Duration_t(0, 10'000'000));
  }
}

nlohmann::json MissionRun::Summary(RunOutcome outcome) const {
  const MissionSummary summary = metrics_.Summarize();
  nlohmann::json out = ToJson(summary);
  out["estimation"] = ToJson(estimation_.Summarize());
  out["mission"] = mission_.name;
  out["start_pose"] = mission_.start_pose;
  out["mission_duration_s"] = mission_.duration;
  out["outcome"] = ToString(outcome);
  out["missed_commands"] = missed_;
  out["rejected_commands"] = rejected_;
  out["watchdog_trips"] = watchdog_;
  out["faults"] = faults_;
  out["fault_counters"] = nlohmann::json::object();
  if (status_received_ > 0) {
    const msg::ControllerStatus& status = latest_status_;
    out["fault_counters"] = {{"rejected_states", status.rejected_states()},
                             {"stale_state_events", status.stale_state_events()},
                             {"clamped_commands", status.clamped_commands()},
                             {"mpc_failures", status.mpc_failures()},
                             {"mpc_late", status.mpc_late()},
                             {"early_contacts", status.early_contacts()},
                             {"late_contacts", status.late_contacts()},
                             {"commands_refused", status.commands_refused()},
                             {"commands_rejected", status.commands_rejected()},
                             {"commands_ignored", status.commands_ignored()},
                             {"authority_changes", status.authority_changes()},
                             {"lease_expirations", status.lease_expirations()},
                             {"estops_engaged", status.estops_engaged()},
                             {"rejections", nlohmann::json::object()}};
    for (int r = 1; r < static_cast<int>(msg::kNumStateRejections); ++r) {
      const auto n = status.rejections()[r];
      if (n > 0)
        out["fault_counters"]["rejections"][ToString(static_cast<msg::StateRejection>(r))] = n;
    }
    out["formulation_horizon_steps"] = status.horizon_steps();
    out["mpc_dt"] = status.mpc_dt();
  }
  const double wall = have_state_ ? Seconds(last_state_wall_ - first_state_wall_) : 0.0;
  out["run"] = {{"domain", options_.dds.domain},
                {"profile", options_.dds.profile},
                {"states_published", states_published_},
                {"states_received", states_received_},
                {"states_lost", records_.states_lost()},
                {"state_gaps", records_.gaps()},
                {"longest_state_gap", records_.longest_gap()},
                {"states_unanswered_in_log", records_.incomplete()},
                {"answers_from_before", records_.answers_from_before()},
                {"states_repeated", states_repeated_},
                {"states_implausible", states_implausible_},
                {"joint_commands_received", joint_commands_received_},
                {"status_received", status_received_},
                {"foot_forces_received", forces_received_},
                {"mpc_solves", last_solves_},
                {"commands_sent", commands_sent_},
                {"lease_refreshes", lease_refreshes_},
                {"command_write_failures", write_failures_},
                {"sim_restarts", sim_restarts_},
                {"states_foreign", foreign_.states()},
                {"wall_time_s", wall},
                {"realtime_factor", wall > 0 ? summary.duration_s / wall : 0.0}};
  return out;
}

}  // namespace

const char* ToString(RunOutcome outcome) {
  switch (outcome) {
    case RunOutcome::kCompleted:
      return "completed";
    case RunOutcome::kNoState:
      return "no_state";
    case RunOutcome::kStateStopped:
      return "state_stopped";
    case RunOutcome::kInterrupted:
      return "interrupted";
  }
  return "unknown";
}

void RequestStop() { g_stop.store(true); }

RunOutcome RunMission(const Mission& mission, const RunnerOptions& options,
                      nlohmann::json* summary) {
  MissionRun run(mission, options);
  const RunOutcome outcome = run.Run();
  if (outcome != RunOutcome::kCompleted && options.progress == RunnerOptions::Progress::kLine) {
    std::fputc('\n', stderr);
  }
  *summary = run.Summary(outcome);
  return outcome;
}

}  // namespace quadmpc::clients
