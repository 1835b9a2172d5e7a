#include "sim/node/sim_node.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <thread>

#include "idl/dds/latency_histogram.h"
#include "idl/dds/participant.h"
#include "sim/node/a1_udp_robot_port.h"
#include "sim/node/dds_robot_port.h"
#include "sim/node/unitree_dds_robot_port.h"
#include "sim/node/messages.h"
#include "sim/plant/a1_plant.h"
#include "sim/sensors/sensor_model.h"

namespace quadmpc::sim {
namespace {

using Clock = std::chrono::steady_clock;

double Seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

Clock::duration ToDuration(double seconds) {
  return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
}

std::unique_ptr<RobotPort> MakeRobotPort(const SimConfig& config, dds::Participant& participant) {
  if (config.robot_interface == RobotInterface::kA1Udp) {
    return std::make_unique<A1UdpRobotPort>(config.a1_address, config.a1_port, config.rate);
  }
  if (config.robot_interface == RobotInterface::kUnitreeDds) {
    // As a Go2's firmware: plain DDS, also when our side runs the secure profile.
    const int domain = config.unitree_domain >= 0 ? config.unitree_domain : config.dds.domain;
    dds::DdsOptions robot = dds::RobotNetworkOptions(config.dds, domain);
    return std::make_unique<UnitreeDdsRobotPort>(robot, config.rate);
  }
  return std::make_unique<DdsRobotPort>(participant);
}

std::uint32_t NewSession() {
  std::random_device rd;
  std::uint32_t s = 0;
  while (s == 0) s = rd();
  return s;
}

}  // namespace

class SimNode::Impl {
 public:
  explicit Impl(const SimConfig& config)
      : config_(config),
        plant_(config.plant_settings()),
        sensors_(config.sensors, 1.0 / config.rate),
        steps_(config.steps_per_period()),
        period_(ToDuration(1.0 / config.rate)),
        command_timeout_(ToDuration(config.command_timeout)),
        resend_period_(ToDuration(config.resend_period)),
        participant_(config.dds, "quadmpc-sim"),
        state_writer_(participant_.MakeWriter<msg::RobotState>()),
        port_(MakeRobotPort(config, participant_)) {
    plant_.Reset(config_.start_pose);
    summary_.sim_session = NewSession();
  }

  SimSummary Run(const std::atomic<bool>& stop);

 private:
  void Publish(std::uint64_t seq);
  void Resend();  // the last RobotState and SensorState again (lock-step, unanswered)
  /// Writes `message`; a failure counts in write_failures. Returns whether it was written.
  template <class Writer, class Message>
  bool WriteCounted(Writer& writer, const Message& message) {
    if (writer.Write(message)) return true;
    ++summary_.write_failures;
    return false;
  }
  /// Applies motor_command_ (answering state `state_seq`, for the log).
  void Apply(std::uint64_t state_seq);
  bool WaitForPeers(const std::atomic<bool>& stop);
  /// Lock-step: wait for the command answering state seq_ (resending it), then advance.
  void LockStepPeriod(const std::atomic<bool>& stop);
  /// Real time: take commands for up to half a period, advance, take commands until the
  /// period's end (due_).
  void RealTimePeriod(const std::atomic<bool>& stop);
  /// Takes commands until `until` (or, with until_answered, until state seq_ is answered),
  /// applying the newest and recording the answer latency. `answered`: already answered.
  /// Returns whether seq_ is answered.
  bool TakeCommands(Clock::time_point until, bool until_answered, bool answered,
                    const std::atomic<bool>& stop);
  /// Adds the latency of the first answer to state `state_seq` (late answers too).
  void RecordAnswer(std::uint64_t state_seq);
  void MaybePrintStatus(bool force);

  SimConfig config_;
  A1Plant plant_;
  SensorModel sensors_;              // plant sample -> SensorState, one Measure() a period
  int steps_;                        // physics steps per period
  Clock::duration period_;           // 1 / rate
  Clock::duration command_timeout_;  // lock-step
  Clock::duration resend_period_;    // lock-step
  Clock::time_point due_;            // real time: end of the current period
  Clock::time_point published_;      // when state seq_ was first published
  dds::LatencyHistogram answer_latency_;  // state published -> its first answer taken
  static constexpr std::uint64_t kPublishTimes = 256;             // periods an answer is timed back
  std::array<Clock::time_point, kPublishTimes> publish_times_{};  // by seq % kPublishTimes
  std::uint64_t last_published_seq_ = 0;
  std::uint64_t last_answered_seq_ = 0;
  dds::Participant participant_;
  dds::Writer<msg::RobotState> state_writer_;
  std::unique_ptr<RobotPort> port_;  // SensorState out, commands in (DDS or a fake A1)
  msg::RobotState state_msg_;
  MotorCommand motor_command_;
  SimSummary summary_;
  Clock::time_point start_;
  Clock::time_point last_status_;
  std::uint64_t seq_ = 0;
};

void SimNode::Impl::Publish(std::uint64_t seq) {
  StateHeader header;
  header.seq = seq;
  header.sim_session = summary_.sim_session;
  header.missed_commands = static_cast<std::uint32_t>(summary_.missed_commands);
  header.rejected_commands = static_cast<std::uint32_t>(plant_.counters().commands_rejected);
  header.watchdog_trips = static_cast<std::uint32_t>(plant_.counters().watchdog_trips);
  ToRobotState(plant_.sample(), header, &state_msg_);
  published_ = Clock::now();
  if (seq != last_published_seq_) publish_times_[seq % kPublishTimes] = published_;
  last_published_seq_ = seq;
  // RobotState first: a program reading both and answering SensorState has the truth of
  // the period already.
  if (WriteCounted(state_writer_, state_msg_)) ++summary_.states_published;
  if (port_->SendSensors(sensors_.Measure(plant_.sample()), plant_.sample().time, header)) {
    ++summary_.sensor_states_published;
  } else {
    ++summary_.write_failures;
  }
}

void SimNode::Impl::Resend() {
  // Same seq, same content: the SensorState is not measured again.
  const bool state_written = WriteCounted(state_writer_, state_msg_);
  const bool sensors_written = port_->ResendSensors();
  summary_.write_failures += !sensors_written;
  if (state_written && sensors_written) ++summary_.states_resent;
}

void SimNode::Impl::Apply(std::uint64_t state_seq) {
  ++summary_.commands_received;
  const CommandStatus status = plant_.SetCommand(motor_command_);
  if (status != CommandStatus::kAccepted) {
    const std::uint64_t n = plant_.counters().commands_rejected;
    if (n <= 5 || n % 1000 == 0) {
      std::fprintf(stderr, "quadmpc-sim: command answering state %llu %s (%llu rejected so far)\n",
                   static_cast<unsigned long long>(state_seq),
                   std::string(ToString(status)).c_str(), static_cast<unsigned long long>(n));
    }
  }
}

bool SimNode::Impl::WaitForPeers(const std::atomic<bool>& stop) {
  Clock::time_point last_print = Clock::now();
  // RobotState and SensorState readers count together (SimConfig::wait_readers).
  while (state_writer_.matched() + port_->state_readers() < config_.wait_readers ||
         !port_->commander_ready()) {
    if (stop.load()) return false;
    if (config_.status_period > 0 && Seconds(Clock::now() - last_print) >= config_.status_period) {
      std::printf(
          "quadmpc-sim waiting for a controller: state readers %d + sensor state readers %d "
          "of %d, commander %s (%s, domain %d)\n",
          state_writer_.matched(), port_->state_readers(), config_.wait_readers,
          port_->commander_ready() ? "ready" : "not yet",
          std::string(ToString(config_.robot_interface)).c_str(), config_.dds.domain);
      std::fflush(stdout);
      last_print = Clock::now();
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return true;
}

void SimNode::Impl::MaybePrintStatus(bool force) {
  if (config_.status_period <= 0) return;
  const Clock::time_point now = Clock::now();
  if (!force && Seconds(now - last_status_) < config_.status_period) return;
  last_status_ = now;
  const PlantSample& s = plant_.sample();
  const double wall = Seconds(now - start_);
  std::printf(
      "quadmpc-sim t=%.3f s rtf=%.2f seq=%llu z=%.3f m motors=%s missed=%llu rejected=%llu "
      "watchdog=%llu resent=%llu overruns=%llu slips=%llu\n",
      s.time, wall > 0 ? s.time / wall : 0.0, static_cast<unsigned long long>(seq_), s.p_WB.z(),
      std::string(ToString(s.motor_mode)).c_str(),
      static_cast<unsigned long long>(summary_.missed_commands),
      static_cast<unsigned long long>(plant_.counters().commands_rejected),
      static_cast<unsigned long long>(plant_.counters().watchdog_trips),
      static_cast<unsigned long long>(summary_.states_resent),
      static_cast<unsigned long long>(summary_.overruns),
      static_cast<unsigned long long>(summary_.slips));
  std::fflush(stdout);
}

void SimNode::Impl::LockStepPeriod(const std::atomic<bool>& stop) {
  const Clock::time_point published = Clock::now();
  const Clock::time_point deadline = published + command_timeout_;
  Clock::time_point resend_at = published + resend_period_;
  bool answered = false;
  while (!stop.load()) {
    // The reader first: after a stall of this process the answer may be waiting, and that
    // is no miss.
    std::uint64_t state_seq = 0;
    while (port_->TakeCommand(&motor_command_, &state_seq)) {
      if (state_seq == seq_ && !answered) {
        Apply(state_seq);
        answered = true;
        RecordAnswer(seq_);
      } else {
        ++summary_.stale_commands;
      }
    }
    const Clock::time_point now = Clock::now();
    if (answered || now >= deadline) break;
    if (now >= resend_at) {
      Resend();
      resend_at = now + resend_period_;
    }
    const auto slice = std::min<Clock::duration>(std::min(deadline, resend_at) - now,
                                                 std::chrono::milliseconds(50));
    port_->WaitForCommand(slice);
  }
  if (!answered && !stop.load()) {
    ++summary_.missed_commands;
    std::fprintf(stderr,
                 "quadmpc-sim: no JointCommand answered state seq %llu (t=%.3f s) within "
                 "%.3f s: the last command stays in force (miss %llu)\n",
                 static_cast<unsigned long long>(seq_), plant_.time(), config_.command_timeout,
                 static_cast<unsigned long long>(summary_.missed_commands));
  }
  plant_.Advance(steps_);
}

void SimNode::Impl::RecordAnswer(std::uint64_t state_seq) {
  // The first answer to each state, late ones included (within kPublishTimes periods).
  if (state_seq <= last_answered_seq_ || state_seq > seq_ || seq_ - state_seq >= kPublishTimes)
    return;
  last_answered_seq_ = state_seq;
  answer_latency_.Add(Seconds(Clock::now() - publish_times_[state_seq % kPublishTimes]));
}

bool SimNode::Impl::TakeCommands(Clock::time_point until, bool until_answered, bool answered,
                                 const std::atomic<bool>& stop) {
  while (true) {
    bool fresh = false;
    std::uint64_t state_seq = 0, newest_seq = 0;
    while (port_->TakeCommand(&motor_command_, &state_seq)) {
      fresh = true;
      newest_seq = state_seq;
      RecordAnswer(state_seq);
      answered = answered || state_seq >= seq_;
    }
    if (fresh) Apply(newest_seq);
    const Clock::time_point now = Clock::now();
    if ((answered && until_answered) || now >= until || stop.load()) return answered;
    port_->WaitForCommand(until - now);
  }
}

void SimNode::Impl::RealTimePeriod(const std::atomic<bool>& stop) {
  // The answer to state seq_ acts on this period's physics when it comes within half the
  // period (a motor driver applies a command when it arrives); a later one from the next.
  bool answered = TakeCommands(std::min(due_, published_ + period_ / 2), true, false, stop);
  plant_.Advance(steps_);
  if (Clock::now() > due_) ++summary_.overruns;
  answered = TakeCommands(due_, false, answered, stop);  // newer commands until the period's end
  if (!answered && !stop.load()) ++summary_.missed_commands;
  // The next period ends one period later; more than a period behind, the clock moves on
  // instead of running the lost periods back to back.
  const Clock::time_point now = Clock::now();
  due_ += period_;
  if (now > due_) {
    ++summary_.slips;
    summary_.slipped_time += Seconds(now - (due_ - period_));
    due_ = now + period_;
  }
}

SimSummary SimNode::Impl::Run(const std::atomic<bool>& stop) {
  const bool lock_step = config_.mode == SteppingMode::kLockStep;
  if (!WaitForPeers(stop)) {
    summary_.stopped_by_signal = true;
    return summary_;
  }
  start_ = last_status_ = Clock::now();
  due_ = start_ + period_;
  while (true) {
    if (stop.load()) {
      summary_.stopped_by_signal = true;
      break;
    }
    if (config_.duration > 0 && plant_.time() >= config_.duration - 0.5 * config_.plant.step_size)
      break;
    Publish(++seq_);
    if (lock_step) {
      LockStepPeriod(stop);
    } else {
      RealTimePeriod(stop);
    }
    MaybePrintStatus(false);
  }
  summary_.sim_time = plant_.time();
  summary_.wall_time = Seconds(Clock::now() - start_);
  summary_.plant = plant_.counters();
  summary_.answer_latency_p50 = answer_latency_.Quantile(0.50);
  summary_.answer_latency_p99 = answer_latency_.Quantile(0.99);
  summary_.answer_latency_max = answer_latency_.max();
  summary_.robot_port = port_->Describe();
  MaybePrintStatus(true);
  return summary_;
}

SimNode::SimNode(const SimConfig& config) : impl_(std::make_unique<Impl>(config)) {}
SimNode::~SimNode() = default;
SimSummary SimNode::Run(const std::atomic<bool>& stop) { return impl_->Run(stop); }

}  // namespace quadmpc::sim
