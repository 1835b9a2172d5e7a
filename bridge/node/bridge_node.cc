#include "bridge/node/bridge_node.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <random>
#include <thread>

#include "bridge/core/robot_clock.h"
#include "idl/dds/latency_histogram.h"
#include "bridge/core/safety_layer.h"
#include "bridge/node/a1_udp_link.h"
#include "bridge/node/messages.h"
#include "bridge/node/unitree_dds_link.h"
#include "idl/dds/participant.h"

namespace quadmpc::bridge {
namespace {

using Clock = std::chrono::steady_clock;

std::uint32_t NewSession() {
  std::random_device rd;
  std::uint32_t s = 0;
  while (s == 0) s = rd();
  return s;
}

/// Every JointCommand is judged, not only the newest: with two writers (a broken one
/// beside the service) keep-last 1 would let one sample replace another unseen. The
/// newest accepted of those taken together is the one in force.
dds::EndpointOptions CommandReaderOptions() {
  dds::EndpointOptions options;
  options.depth = 64;  // 128 ms of commands at 500 Hz: a stalled bridge still judges each
  return options;
}

/// What the receiver remembers of each published state, by seq % kSize, for the
/// commander: the robot's tick (echoed in the command) and when it arrived.
struct StateRecord {
  std::atomic<std::uint64_t> seq{0};
  std::atomic<std::uint32_t> tick{0};
  std::atomic<double> received{0.0};
};
constexpr std::size_t kStateRecords = 256;

}  // namespace

class BridgeNode::Impl {
 public:
  Impl(const BridgeOptions& options, const SafetySettings& safety, std::unique_ptr<RobotLink> link)
      : options_(options),
        safety_(safety),
        link_(std::move(link)),
        participant_(options.dds, "quadmpc-bridge"),
        sensor_writer_(participant_.MakeWriter<msg::SensorState>()),
        status_writer_(participant_.MakeWriter<msg::BridgeStatus>()),
        command_reader_(participant_.MakeReader<msg::JointCommand>(CommandReaderOptions())),
        estop_reader_(participant_.MakeReader<msg::EStop>()),
        start_(Clock::now()),
        session_(NewSession()) {}

  BridgeSummary Run(const std::atomic<bool>& stop);

 private:
  double Now() const { return std::chrono::duration<double>(Clock::now() - start_).count(); }
  void ReceiveStates(const std::atomic<bool>& stop);
  void PublishState(std::uint32_t tick, double received);
  bool WaitForController(const std::atomic<bool>& stop);
  void TakeEStops();
  /// Takes JointCommands into the safety layer; returns the state_seq of the newest one
  /// accepted (0: none).
  std::uint64_t TakeCommands();
  void Send(double now, std::uint64_t answered_seq);
  void PublishStatus(double now);
  void PrintStatus();
  BridgeSummary Summary() const;

  BridgeOptions options_;
  SafetyLayer safety_;
  std::unique_ptr<RobotLink> link_;
  dds::Participant participant_;
  dds::Writer<msg::SensorState> sensor_writer_;
  dds::Writer<msg::BridgeStatus> status_writer_;
  dds::Reader<msg::JointCommand> command_reader_;
  dds::Reader<msg::EStop> estop_reader_;
  Clock::time_point start_;
  std::uint32_t session_;
  // Receiver thread only.
  RobotClock clock_;  // SensorState stamps from the robot's tick
  RobotSensors sensors_;
  msg::SensorState sensor_msg_;
  std::uint64_t seq_ = 0;
  // Shared.
  std::array<StateRecord, kStateRecords> records_;
  std::atomic<std::uint64_t> states_{0};
  std::atomic<std::uint32_t> rejected_commands_{0};
  std::atomic<std::uint32_t> stale_trips_{0};
  std::atomic<std::uint64_t> clock_discontinuities_{0};
  std::atomic<bool> on_reception_clock_{false};
  // Commander thread only.
  msg::JointCommand command_msg_;
  msg::EStop estop_msg_;
  msg::BridgeStatus status_msg_;
  JointTargets targets_;
  JointTargets output_;
  dds::LatencyHistogram latency_;
  std::uint64_t commands_sent_ = 0;
  std::uint64_t damping_sent_ = 0;
  std::uint64_t withheld_ = 0;
  std::uint64_t unsent_ = 0;  // commands the link could not send (damping sent instead)
};

void BridgeNode::Impl::PublishState(std::uint32_t tick, double received) {
  SensorHeader header;
  header.seq = ++seq_;
  header.stamp = clock_.Stamp(tick, received);
  clock_discontinuities_.store(clock_.discontinuities());
  on_reception_clock_.store(clock_.on_reception_clock());
  header.session = session_;
  header.rejected_commands = rejected_commands_.load();
  header.stale_trips = stale_trips_.load();
  StateRecord& record = records_[header.seq % kStateRecords];
  record.tick.store(tick);
  record.received.store(received);
  record.seq.store(header.seq);
  ToSensorState(sensors_, header, &sensor_msg_);
  ++states_;
  if (!sensor_writer_.Write(sensor_msg_)) {
    std::fprintf(stderr, "quadmpc-bridge: SensorState seq %llu not written\n",
                 static_cast<unsigned long long>(header.seq));
  }
}

void BridgeNode::Impl::ReceiveStates(const std::atomic<bool>& stop) {
  std::uint32_t tick = 0;
  while (!stop.load()) {
    if (link_->ReceiveState(std::chrono::milliseconds(50), &sensors_, &tick))
      PublishState(tick, Now());
  }
}

bool BridgeNode::Impl::WaitForController(const std::atomic<bool>& stop) {
  Clock::time_point last_print = Clock::now() - std::chrono::seconds(10);
  while (sensor_writer_.matched() < 1 || command_reader_.matched() < 1) {
    if (stop.load()) return false;
    if (Clock::now() - last_print > std::chrono::seconds(2)) {
      std::printf(
          "quadmpc-bridge waiting for a controller: SensorState readers %d, JointCommand "
          "writers %d (domain %d); nothing is sent to the robot\n",
          sensor_writer_.matched(), command_reader_.matched(), options_.dds.domain);
      std::fflush(stdout);
      last_print = Clock::now();
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return true;
}

void BridgeNode::Impl::TakeEStops() {
  while (estop_reader_.Take(&estop_msg_)) {
    const bool was = safety_.mode() == SafetyMode::kEStop;
    safety_.SetEStop(estop_msg_.engaged());
    if (was != (safety_.mode() == SafetyMode::kEStop)) {
      std::printf("quadmpc-bridge: e-stop %s by '%s'\n",
                  estop_msg_.engaged() ? "ENGAGED" : "cleared", estop_msg_.source().c_str());
      std::fflush(stdout);
    }
  }
}

std::uint64_t BridgeNode::Impl::TakeCommands() {
  std::uint64_t answered = 0;
  dds::SampleTimes times;
  while (command_reader_.Take(&command_msg_, &times)) {
    FromJointCommand(command_msg_, &targets_);
    // Staleness counts from when the command reached us, not from when this thread got
    // to take it: after the OS held the bridge up, commands that came meanwhile are fresh.
    const double now = Now();
    const double waited = std::max(0.0, dds::RealTimeClockNow() - times.received);
    const CommandVerdict verdict = safety_.Accept(targets_, std::max(0.0, now - waited));
    const SafetyCounters& c = safety_.counters();
    if (verdict == CommandVerdict::kAccepted || verdict == CommandVerdict::kClamped) {
      answered = command_msg_.state_seq();
    }
    const std::uint64_t n =
        verdict == CommandVerdict::kClamped ? c.commands_clamped : c.commands_rejected;
    if (verdict != CommandVerdict::kAccepted && (n <= 3 || n % 1000 == 0)) {
      std::fprintf(stderr, "quadmpc-bridge: JointCommand seq %llu %s (%llu so far)\n",
                   static_cast<unsigned long long>(command_msg_.seq()),
                   std::string(ToString(verdict)).c_str(), static_cast<unsigned long long>(n));
    }
  }
  rejected_commands_.store(static_cast<std::uint32_t>(safety_.counters().commands_rejected));
  return answered;
}

void BridgeNode::Impl::Send(double now, std::uint64_t answered_seq) {
  std::uint32_t tick = 0;
  const StateRecord& record = records_[answered_seq % kStateRecords];
  const bool known = answered_seq != 0 && record.seq.load() == answered_seq;
  if (known) tick = record.tick.load();
  const SafetyMode mode = safety_.Output(now, &output_);
  stale_trips_.store(safety_.counters().stale_trips);
  const bool damping = mode != SafetyMode::kActive && mode != SafetyMode::kSoftStart;
  bool sent = false;
  if (options_.dry_run) {
    withheld_ += !damping;  // checked by the safety layer, never sent
    sent = link_->SendPassive();
  } else {
    sent = link_->SendCommand(output_, tick);
    if (!sent) {
      ++unsent_;  // not encodable (cannot happen after the safety layer) or refused
      sent = link_->SendCommand(safety_.Damping(), 0);  // damping instead, to be safe
    }
  }
  if (!sent) return;
  ++commands_sent_;
  damping_sent_ += damping && !options_.dry_run;  // a dry run sends the passive command
  if (known && !damping) latency_.Add(Now() - record.received.load());
}

void BridgeNode::Impl::PublishStatus(double now) {
  status_msg_.seq(status_msg_.seq() + 1);
  status_msg_.stamp(now);
  status_msg_.session(session_);
  status_msg_.dry_run(options_.dry_run);
  FillSafetyStatus(safety_, &status_msg_);
  const LinkCounters dropped = link_->counters();
  status_msg_.states_received(states_.load());
  status_msg_.packets_wrong_size(dropped.wrong_size);
  status_msg_.packets_bad_crc(dropped.bad_crc);
  status_msg_.packets_bad_flag(dropped.bad_flag);
  status_msg_.commands_sent(commands_sent_);
  status_msg_.damping_sent(damping_sent_);
  status_msg_.dry_run_withheld(withheld_);
  status_msg_.latency_p50(latency_.Quantile(0.50));
  status_msg_.latency_p99(latency_.Quantile(0.99));
  if (!status_writer_.Write(status_msg_)) {
    std::fprintf(stderr, "quadmpc-bridge: BridgeStatus seq %llu not written\n",
                 static_cast<unsigned long long>(status_msg_.seq()));
  }
}

void BridgeNode::Impl::PrintStatus() {
  const msg::BridgeStatus& s = status_msg_;
  const SafetyCounters& c = safety_.counters();
  std::printf(
      "quadmpc-bridge%s mode=%s states=%llu dropped(size/crc/flag)=%llu/%llu/%llu commands=%llu "
      "(rejected %llu, clamped %llu) clamps(q/qd/tau/gain)=%llu/%llu/%llu/%llu sent=%llu (damping "
      "%llu, withheld %llu) stale_trips=%u "
      "estops=%u soft_starts=%u quick_resumes=%u latency p50 %.3f p99 %.3f ms clock_jumps=%llu%s\n",
      options_.dry_run ? " DRY RUN" : "", std::string(ToString(safety_.mode())).c_str(),
      static_cast<unsigned long long>(s.states_received()),
      static_cast<unsigned long long>(s.packets_wrong_size()),
      static_cast<unsigned long long>(s.packets_bad_crc()),
      static_cast<unsigned long long>(s.packets_bad_flag()),
      static_cast<unsigned long long>(c.commands_received),
      static_cast<unsigned long long>(c.commands_rejected),
      static_cast<unsigned long long>(c.commands_clamped),
      static_cast<unsigned long long>(c.position_clamps),
      static_cast<unsigned long long>(c.velocity_clamps),
      static_cast<unsigned long long>(c.torque_clamps),
      static_cast<unsigned long long>(c.gain_clamps),
      static_cast<unsigned long long>(commands_sent_),
      static_cast<unsigned long long>(damping_sent_), static_cast<unsigned long long>(withheld_),
      c.stale_trips, c.estop_engagements, c.soft_starts, c.quick_resumes, s.latency_p50() * 1e3,
      s.latency_p99() * 1e3, static_cast<unsigned long long>(clock_discontinuities_.load()),
      on_reception_clock_.load()
          ? " (stamps on the reception clock: the robot's tick is implausible)"
          : "");
  std::fflush(stdout);
}

BridgeSummary BridgeNode::Impl::Summary() const {
  BridgeSummary s;
  const LinkCounters dropped = link_->counters();
  s.states_received = states_.load();
  s.packets_dropped = dropped.wrong_size + dropped.bad_crc + dropped.bad_flag;
  s.commands_received = safety_.counters().commands_received;
  s.commands_sent = commands_sent_;
  s.damping_sent = damping_sent_;
  s.stale_trips = safety_.counters().stale_trips;
  s.latency_p50 = latency_.Quantile(0.50);
  s.latency_p99 = latency_.Quantile(0.99);
  return s;
}

BridgeSummary BridgeNode::Impl::Run(const std::atomic<bool>& stop) {
  std::atomic<bool> stop_receiver{false};
  std::thread receiver([this, &stop_receiver] { ReceiveStates(stop_receiver); });
  const double keepalive = 1.25 / options_.rate;
  double next_send = 0.0, next_status = 0.0, next_print = options_.print_period;
  const bool ready = WaitForController(stop);
  while (ready && !stop.load() && (options_.duration <= 0 || Now() < options_.duration)) {
    const double wait = std::clamp(next_send - Now(), 0.0, keepalive);
    (void)command_reader_.WaitForData(std::chrono::duration_cast<std::chrono::nanoseconds>(
        std::chrono::duration<double>(wait)));  // false on timeout: the keep-alive is due
    TakeEStops();
    const std::uint64_t answered = TakeCommands();
    const double now = Now();
    if (answered != 0 || now >= next_send) {
      Send(now, answered);
      next_send = now + keepalive;
    }
    if (now >= next_status) {
      PublishStatus(now);
      next_status = now + options_.status_period;
    }
    if (options_.print_period > 0 && now >= next_print) {
      PrintStatus();
      next_print = now + options_.print_period;
    }
  }
  stop_receiver.store(true);
  receiver.join();
  PublishStatus(Now());
  PrintStatus();
  return Summary();
}

BridgeNode::BridgeNode(const BridgeOptions& options, const SafetySettings& safety,
                       std::unique_ptr<RobotLink> link)
    : impl_(std::make_unique<Impl>(options, safety, std::move(link))) {}
BridgeNode::~BridgeNode() = default;
BridgeSummary BridgeNode::Run(const std::atomic<bool>& stop) { return impl_->Run(stop); }

std::unique_ptr<RobotLink> MakeRobotLink(const BridgeOptions& options) {
  if (options.robot_interface == "unitree-dds") {
    // The robot's network is plain DDS: the secure profile secures our side only.
    dds::DdsOptions robot = dds::RobotNetworkOptions(options.dds, options.robot_domain);
    if (!options.network_interface.empty()) robot.interfaces = options.network_interface;
    return std::make_unique<UnitreeDdsLink>(robot);
  }
  return std::make_unique<A1UdpLink>(options.robot_address, options.robot_port,
                                     options.local_address, options.local_port);
}

}  // namespace quadmpc::bridge
