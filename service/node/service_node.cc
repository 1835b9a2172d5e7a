#include "service/node/service_node.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "service/control/contact_prior.h"
#include "service/control/mpc_force_solver.h"
#include "service/control/settings_yaml.h"

namespace quadmpc::node {
namespace {

using Clock = std::chrono::steady_clock;

double Seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

/// The border's bounds for this source: a real IMU never repeats itself, so a repeating
/// one is stuck (the simulator's truth at rest may repeat: not checked there).
control::StateGateSettings GateSettings(const control::ControllerSettings& settings) {
  control::StateGateSettings gate;
  if (settings.estimation.source == estimation::Source::kSensors) {
    gate.stuck_imu_samples = settings.estimation.stuck_imu_samples;
  }
  return gate;
}

}  // namespace

std::vector<std::string> ApplyOverrides(const ServiceOptions& options,
                                        control::ControllerSettings* settings) {
  std::vector<std::string> errors;
  if (!options.formulation.empty() &&
      !mpc::ParseFormulation(options.formulation, &settings->mpc.formulation)) {
    errors.push_back("--formulation must be condensed, sparse_all_legs or sparse_stance, got '" +
                     options.formulation + "'");
  }
  if (!options.solver.empty()) settings->mpc.solver = options.solver;
  if (!options.estimation_source.empty() &&
      !estimation::ParseSource(options.estimation_source, &settings->estimation.source)) {
    errors.push_back("--estimation must be sensors or ground_truth, got '" +
                     options.estimation_source + "'");
  }
  return errors;
}

ServiceConfiguration LoadServiceConfiguration(const ServiceOptions& options) {
  ServiceConfiguration c;
  try {
    c.robot.emplace(model::RobotDescription::FromUrdfFile(options.model_file));
  } catch (const std::exception& e) {
    c.errors.push_back(e.what());
    return c;
  }
  if (!options.config_file.empty()) {
    c.errors = control::LoadControllerSettings(options.config_file, &c.settings, &*c.robot);
    if (!c.errors.empty()) return c;
  }
  const bool overridden =
      !options.formulation.empty() || !options.solver.empty() || !options.estimation_source.empty();
  if (!overridden && !options.config_file.empty()) return c;  // the file's check covered it
  std::vector<std::string> errors = ApplyOverrides(options, &c.settings);
  if (errors.empty()) errors = c.settings.ValidateForRobot(*c.robot);
  for (std::string& e : errors) {
    c.errors.push_back(overridden ? "with --formulation/--solver/--estimation: " + e : e);
  }
  return c;
}

ServiceNode::ServiceNode(const ServiceOptions& options, control::ControllerSettings settings,
                         model::RobotDescription robot)
    : options_(options),
      settings_(std::move(settings)),
      robot_(std::move(robot)),
      participant_(options.dds, "quadmpc-service"),
      gate_(GateSettings(settings_), settings_.state_check, robot_) {
  from_sensors_ = settings_.estimation.source == estimation::Source::kSensors;
  if (from_sensors_) {
    estimator_ = std::make_unique<estimation::StateEstimator>(robot_, settings_.estimation);
    estimator_report_ = estimator_->report();
  }
  if (options_.stale_timeout_s < 0) {
    options_.stale_timeout_s = options_.realtime ? kRealTimeStaleTimeoutS : kLockStepStaleTimeoutS;
  }
  const control::MpcExecution execution =
      options_.realtime ? control::MpcExecution::kExternal : control::MpcExecution::kSynchronous;
  std::unique_ptr<control::ForceSolver> solver = control::MakeMpcForceSolver(settings_.mpc);
  if (options_.realtime) {
    worker_solver_ = std::move(solver);
    solver = nullptr;
  }
  controller_ = std::make_unique<control::LocomotionController>(robot_, settings_,
                                                                std::move(solver), execution);
  command_.height = settings_.posture.stand_height;
  applied_ = command_;

  // A few deep, so no sample passes the border unseen (a second writer's sample would
  // otherwise be replaced by the sim's next one before it is taken); real time takes the
  // newest of them, lock-step each in turn.
  dds::EndpointOptions state_depth;
  state_depth.depth = 8;
  if (from_sensors_) {
    sensor_reader_ = participant_.MakeReader<msg::SensorState>(state_depth);
  } else {
    state_reader_ = participant_.MakeReader<msg::RobotState>(state_depth);
  }
  command_reader_ = participant_.MakeReader<msg::GaitCommand>();
  estop_reader_ = participant_.MakeReader<msg::EStop>();
  joint_writer_ = participant_.MakeWriter<msg::JointCommand>();
  forces_writer_ = participant_.MakeWriter<msg::FootForces>();
  status_writer_ = participant_.MakeWriter<msg::ControllerStatus>();

  std::fprintf(
      stderr,
      "[service] domain %d, profile %s; model %s; state from %s; MPC %s/%s, N=%d, "
      "dt=%.3f s; %s mode; stale after %.3f s; %s\n",
      options_.dds.domain, participant_.profile_file().c_str(), options_.model_file.c_str(),
      from_sensors_ ? "sensors (quadmpc/sensor_state, estimator)"
                    : "ground truth (quadmpc/robot_state)",
      std::string(mpc::ToString(settings_.mpc.formulation)).c_str(), settings_.mpc.solver.c_str(),
      settings_.mpc.horizon_steps, settings_.mpc.dt,
      options_.realtime ? "real-time (MPC on a worker thread)" : "lock-step (MPC in the loop)",
      options_.stale_timeout_s, dds::DescribeRealTime().c_str());
}

ServiceNode::~ServiceNode() {
  worker_stop_ = true;
  controller_->plan_exchange().Shutdown();
  if (worker_.joinable()) worker_.join();
}

void ServiceNode::WorkerLoop() {
  control::PlanRequest request;
  control::PlanResult result;
  request.problem = controller_->last_problem();  // sized like the controller's
  result.Resize(settings_.mpc.horizon_steps);
  // Under SCHED_FIFO the leg loop must preempt a solve: one priority below it.
  if (!dds::LowerRealTimePriority(1)) {
    std::fprintf(
        stderr,
        "[service] could not lower the MPC worker's priority: it competes with the leg loop\n");
  }
  while (!worker_stop_) {
    if (!controller_->plan_exchange().WaitForRequest(&request, 0.1)) continue;
    control::SolvePlan(*worker_solver_, request, &result);
    controller_->plan_exchange().PostResult(result);
  }
}

int ServiceNode::Run(const std::atomic<bool>& stop) {
  if (options_.realtime) worker_ = std::thread([this] { WorkerLoop(); });
  last_state_wall_ = last_report_wall_ = last_loop_wall_ = Clock::now();
  while (!stop) {
    TakeEStops();
    TakeCommands();
    CheckOwnerLeft();
    if (TakeState()) HandleState();
    // Only our sim session's states count: another simulator's do not keep us fresh.
    // While stale the damp is repeated every stale timeout; last_state_wall_ keeps the
    // time of our last state, so a new session after the silence is a restart at once.
    // The silence counts only while this loop runs: after the OS held us up, the states
    // that came meanwhile are still to be delivered by the middleware's thread, so one gap
    // between two passes counts at most kMaxCountedLoopGapS.
    const Clock::time_point now = Clock::now();
    loop_passes_.Add(Seconds(now - last_loop_wall_));
    silence_s_ += std::min(Seconds(now - last_loop_wall_), kMaxCountedLoopGapS);
    last_loop_wall_ = now;
    if (have_session_ && silence_s_ > options_.stale_timeout_s &&
        (!counters_.stale || Seconds(now - last_damp_wall_) > options_.stale_timeout_s)) {
      HandleStale();
    }
    Report(false);
  }
  // Leave the motors damped, not holding the last torques.
  const control::ControllerOutput& out = controller_->Damp();
  Publish(out, last_state_seq_, last_stamp_);
  Report(true);
  std::fprintf(stderr,
               "[service] answer timing: %s; loop passes p50/p99/max %.2f/%.2f/%.1f ms, %llu over "
               "%.0f ms\n",
               timing_.DescribeAll().c_str(), loop_passes_.Quantile(0.5) * 1e3,
               loop_passes_.Quantile(0.99) * 1e3, loop_passes_.max() * 1e3,
               static_cast<unsigned long long>(loop_passes_.CountAbove(kMaxCountedLoopGapS)),
               kMaxCountedLoopGapS * 1e3);
  return 0;
}

bool ServiceNode::TakeState() {
  // Lock-step: one sample at a time. Real-time: only the newest matters.
  constexpr std::chrono::milliseconds kWait(2);
  dds::SampleTimes times;
  if (from_sensors_) {
    if (!sensor_reader_.WaitForData(kWait)) return false;
    const bool got = options_.realtime ? sensor_reader_.TakeLatest(&sensor_msg_, &times)
                                       : sensor_reader_.Take(&sensor_msg_, &times);
    if (got) {
      in_ = {sensor_msg_.sim_session(), sensor_msg_.seq(), sensor_msg_.stamp(),
             sensor_msg_.rejected_commands()};
      timing_.Taken(times, dds::RealTimeClockNow());
    }
    return got;
  }
  if (!state_reader_.WaitForData(kWait)) return false;
  const bool got = options_.realtime ? state_reader_.TakeLatest(&state_msg_, &times)
                                     : state_reader_.Take(&state_msg_, &times);
  if (got) {
    in_ = {state_msg_.sim_session(), state_msg_.seq(), state_msg_.stamp(),
           state_msg_.rejected_commands()};
    timing_.Taken(times, dds::RealTimeClockNow());
  }
  return got;
}

void ServiceNode::NoteAnswerTime(std::uint64_t state_seq) {
  if (state_seq != in_.seq || !timing_.Answered(dds::RealTimeClockNow())) return;
  // One line for each of the first kLoggedSlowStates, then one per 100.
  constexpr std::uint64_t kLoggedSlowStates = 20;
  const std::uint64_t n = timing_.slow_states();
  if (n > kLoggedSlowStates && n % 100 != 0) return;
  std::fprintf(stderr, "[service] slow answer to state seq %llu (t=%.3f): %s (%llu slow so far)\n",
               static_cast<unsigned long long>(state_seq), in_.stamp,
               timing_.DescribeLast().c_str(), static_cast<unsigned long long>(n));
}

void ServiceNode::BuildSample() {
  if (!from_sensors_) {
    ToCore(state_msg_, &incoming_);
    return;
  }
  ToCore(sensor_msg_, &sensor_);
  std::array<double, 4> force{};
  for (int leg = 0; leg < 4; ++leg) {
    force[leg] = estimator_->CalibratedForce(leg, sensor_.foot_force_raw[leg]);
  }
  control::ToStateSample(sensor_, estimator_->estimate(), force, false, &incoming_);
}

bool ServiceNode::Estimate() {
  const estimation::StateEstimate& e =
      estimator_->Step(sensor_, control::ContactPriorOf(controller_->scheduler()));
  control::ToStateSample(sensor_, e, e.foot_force, true, &incoming_);
  estimator_report_ = estimator_->report();
  if (estimator_report_.health != estimation::Health::kDiverged) return true;
  std::fprintf(stderr,
               "[service] state estimate diverged at t=%.3f (innovation %.3f m, %.3f m/s): "
               "damping, estimator restarts (%lld restarts)\n",
               sensor_.time, estimator_report_.innovation_position,
               estimator_report_.innovation_velocity,
               static_cast<long long>(estimator_report_.resets + 1));
  estimator_->Reset();
  return false;
}

void ServiceNode::HandleState() {
  const Clock::time_point now = Clock::now();
  if (!have_session_ || in_.session != session_) {
    if (have_session_ &&
        Seconds(now - last_state_wall_) < std::max(kRestartSilenceS, options_.stale_timeout_s)) {
      // A restarted sim comes after a silence; this one publishes while ours is live.
      if (foreign_.Count(in_.session)) {
        std::fprintf(stderr,
                     "[service] state from another simulator (session %u) while session %u "
                     "is live: ignored (is a second sim on domain %d?)\n",
                     in_.session, session_, options_.dds.domain);
      }
      return;
    }
    if (have_session_) {
      ++sim_restarts_;
      std::fprintf(stderr, "[service] sim restarted (session %u -> %u): controller reset\n",
                   session_, in_.session);
      controller_->Reset();
    }
    if (estimator_) estimator_->Reset();
    have_session_ = true;
    session_ = in_.session;
    last_state_seq_ = 0;
    gate_.Reset();
    have_rejected_count_ = false;
  } else if (in_.seq == last_state_seq_ && answer_msg_.state_seq() == last_state_seq_) {
    // A lock-step sim publishes a state again when our answer has not reached it (lost, or
    // written before our writer had discovered its reader): answer again, do not step.
    ++states_repeated_;
    if (!joint_writer_.Write(answer_msg_)) ++write_failures_;
    return;
  } else if (in_.seq <= last_state_seq_) {
    ++states_ignored_;  // duplicate or out of order within this session
    return;
  }
  BuildSample();
  const control::StateGate::Verdict verdict = gate_.Check(incoming_);
  NoteRejection();
  if (verdict != control::StateGate::Verdict::kAccept) {
    // Skipped, not stepped on: answered (a lock-step sim waits for it) with the last good
    // command, or with damping once the bad samples have gone on too long.
    const control::ControllerOutput& out =
        verdict == control::StateGate::Verdict::kDamp ? controller_->Damp() : controller_->output();
    Publish(out, in_.seq, in_.stamp);
    return;
  }
  last_state_wall_ = now;
  silence_s_ = 0.0;
  if (counters_.stale) {
    std::fprintf(stderr, "[service] state stream back after a gap\n");
    counters_.stale = false;
  }
  last_state_seq_ = in_.seq;
  const double dt = in_.stamp - last_stamp_;
  last_stamp_ = in_.stamp;
  estimator_diverged_ = from_sensors_ && !Estimate();
  counters_.estimator_diverged = estimator_diverged_;
  sample_ = incoming_;
  NoteMotorRefusals();
  ApplyDueCommand(last_stamp_);
  CheckLease(dt);
  const control::ControllerOutput& out =
      estop_.latched() || refusing_ticks_ >= kRefusedTicksToDamp || estimator_diverged_
          ? controller_->Damp()
          : controller_->Step(sample_, command_);
  NoteClamping(out.status.clamp_flags);
  counters_.mpc_late =
      static_cast<std::uint32_t>(controller_->plan_exchange().requests_overwritten());
  ++states_handled_;
  Publish(out, last_state_seq_, last_stamp_);
  answer_msg_ = joint_msg_;
}

void ServiceNode::NoteRejection() {
  counters_.rejection = gate_.current();
  counters_.rejections = gate_.counts();
  counters_.rejected_states = gate_.total();
  if (counters_.rejection == control::Rejection::kNone) return;
  // One line per new kind of fault, then one per 1000 of that kind.
  const std::uint64_t n = gate_.counts()[static_cast<int>(counters_.rejection)];
  if (n == 1 || n % 1000 == 0) {
    std::fprintf(stderr,
                 "[service] %s seq %llu (t=%.3f) rejected: %s (%llu of this kind); "
                 "skipped, %d in a row\n",
                 from_sensors_ ? "SensorState" : "RobotState",
                 static_cast<unsigned long long>(in_.seq), in_.stamp,
                 std::string(control::ToString(counters_.rejection)).c_str(),
                 static_cast<unsigned long long>(n), gate_.held());
  }
}

void ServiceNode::NoteMotorRefusals() {
  // The motor layer counts the JointCommands it refused; its count rising means our
  // commands do not take effect: a fault, and damping if it goes on.
  const std::uint32_t count = in_.rejected_commands;
  const bool rose = have_rejected_count_ && count > last_rejected_count_;
  have_rejected_count_ = true;
  last_rejected_count_ = count;
  counters_.refusing = rose;
  if (!rose) {
    refusing_ticks_ = 0;
    return;
  }
  ++counters_.commands_refused;
  ++refusing_ticks_;
  if (counters_.commands_refused == 1 || counters_.commands_refused % 1000 == 0) {
    std::fprintf(stderr,
                 "[service] the motor layer refused our JointCommands (its count %u; %u times "
                 "so far)%s\n",
                 count, counters_.commands_refused,
                 refusing_ticks_ >= kRefusedTicksToDamp ? ": damping" : "");
  }
}

void ServiceNode::HandleStale() {
  gate_.Reset();                        // the next plausible sample anchors time and seq again
  if (estimator_) estimator_->Reset();  // it cannot integrate across the gap
  if (!counters_.stale) {
    counters_.stale = true;
    ++counters_.stale_state_events;
    std::fprintf(stderr, "[service] no %s for %.3f s: damping (event %u)\n",
                 from_sensors_ ? "SensorState" : "RobotState", options_.stale_timeout_s,
                 counters_.stale_state_events);
  }
  // Repeat the damp command while stale, so a sim that comes back finds it.
  const control::ControllerOutput& out = controller_->Damp();
  Publish(out, last_state_seq_, last_stamp_);
  last_damp_wall_ = Clock::now();
}

void ServiceNode::Publish(const control::ControllerOutput& out, std::uint64_t state_seq,
                          double stamp) {
  ++out_seq_;
  NoteAuthority();
  ToMessage(out, out_seq_, state_seq, stamp, &joint_msg_, &forces_msg_);
  ToMessage(out, applied_, sample_, estimator_report_, commanded_mode_, counters_, out_seq_,
            state_seq, stamp, &status_msg_);
  status_msg_.mpc_dt(settings_.mpc.dt);
  if (!joint_writer_.Write(joint_msg_)) ++write_failures_;
  NoteAnswerTime(state_seq);
  if (!forces_writer_.Write(forces_msg_)) ++write_failures_;
  if (!status_writer_.Write(status_msg_)) ++write_failures_;
}

void ServiceNode::Report(bool force) {
  if (options_.report_period_s <= 0 && !force) return;
  const auto now = Clock::now();
  const double elapsed = Seconds(now - last_report_wall_);
  if (!force && elapsed < options_.report_period_s) return;
  const control::ControllerStatus& s = controller_->output().status;
  std::fprintf(
      stderr,
      "[service] t=%.2f s %s gait=%s | %.0f states/s, ignored %llu, answered again %llu, "
      "other sim %llu | MPC %s %.3f ms "
      "(%d it), %lld solves (%lld on touchdown/liftoff), failures %lld | faults %s, stale %u, "
      "sim restarts %llu, write errors %llu\n",
      last_stamp_, std::string(control::ToString(s.mode)).c_str(),
      std::string(gait::ToString(s.gait)).c_str(),
      elapsed > 0 ? static_cast<double>(states_handled_ - states_at_last_report_) / elapsed : 0.0,
      static_cast<unsigned long long>(states_ignored_),
      static_cast<unsigned long long>(states_repeated_),
      static_cast<unsigned long long>(foreign_.states()),
      std::string(control::ToString(s.mpc_status)).c_str(), s.mpc_solve_time_s * 1e3,
      s.mpc_iterations, static_cast<long long>(s.mpc_solves),
      static_cast<long long>(s.event_replans), static_cast<long long>(s.mpc_failures),
      std::string(control::ToString(s.last_fault)).c_str(), counters_.stale_state_events,
      static_cast<unsigned long long>(sim_restarts_),
      static_cast<unsigned long long>(write_failures_));
  last_report_wall_ = now;
  states_at_last_report_ = states_handled_;
}

}  // namespace quadmpc::node
