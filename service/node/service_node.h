// quadmpc-service: the MPC locomotion controller as a DDS participant.
//
// Subscribes SensorState (estimation.source sensors, the default: the state estimator,
// service/estimation, turns it into the trunk state) or RobotState (ground_truth: the
// simulator's truth as it is), and GaitCommand; for every state sample publishes one
// JointCommand (state_seq = the sample's seq), one FootForces and one ControllerStatus.
// The node only converts messages and keeps time; everything the controller decides
// is in service/control (LocomotionController), everything it estimates in
// service/estimation (StateEstimator). An estimate that diverges is a fault: damp, and
// the estimator starts again (the controller stands up again once commanded and the
// samples have been valid for its fault hold time).
//
// Modes:
//  - lock-step (default): the MPC is solved synchronously at its tick, inside the
//    handling of the state sample it is due on, so its result takes effect at a defined
//    sim time and a run is reproducible (the sim waits for our answer anyway).
//    GaitCommands carrying apply_at (sim time) wait for the state sample that reaches
//    it, so scripted commands (the mission runner's) also take effect on a defined tick.
//  - real-time: a worker thread solves the MPC; the leg loop never waits for it and uses
//    the latest plan, shifted in time (LocomotionController with MpcExecution::kExternal).
//
// Border rules (DESIGN.md §6): a sample older than the last one of the same sim session
// is ignored (counted); the same sample again (a lock-step sim's resend) gets the same
// answer again, without stepping the controller (counted); states of a second sim session
// while ours is live (two sims on one domain) are ignored, counted and logged; a new
// sim_session after our session's stale timeout of silence (kRestartSilenceS at least)
// means the sim restarted: the controller is reset and stands up again when commanded;
// no state of our session for
// `stale_timeout_s` of wall time → damp command (kd only), counted, until states return
// (time the OS held the service itself up does not count: the states that came meanwhile
// are delivered when it runs again).
//
// Stalls shorter than the stale timeout (real time: the OS held up the sim, the network,
// or us) are ridden through: nothing is sent in between, the motors hold the last command
// (the sim's motor watchdog, 0.25 s in real time, and a robot's motor layer do that), and the
// next state is stepped from its own stamp, so the gait schedule, the swing trajectories and
// the plan (shifted by the gap) carry on where the robot is. Commands are not extrapolated
// on our own clock: a sim that was held up moves its clock on (it slips), and commands
// timed ahead of it would be ahead of the robot.
#pragma once

#include <array>

#include <atomic>
#include <memory>
#include <optional>
#include <string>
#include <thread>

#include "idl/dds/foreign_sessions.h"
#include "idl/dds/participant.h"
#include "idl/dds/realtime.h"
#include "service/control/command_authority.h"
#include "service/control/estop_latch.h"
#include "service/control/locomotion_controller.h"
#include "service/control/stop_ramp.h"
#include "service/model/robot_description.h"
#include "service/node/answer_timing.h"
#include "service/node/command_queue.h"
#include "service/node/message_conversion.h"

namespace quadmpc::node {

/// Real time: wall time without RobotState before damping, by default [s]. Long enough to
/// ride through an OS stall of tens of milliseconds on the last command (stalls over 50 ms
/// were common under load, and damping at 50 ms dropped the robot), short enough that a
/// dead sim or link is damped within one trot period (0.36 s), before a robot holding one
/// stale command has drifted far.
inline constexpr double kRealTimeStaleTimeoutS = 0.25;
/// Lock-step: see ServiceOptions::stale_timeout_s.
inline constexpr double kLockStepStaleTimeoutS = 5.0;

struct ServiceOptions {
  dds::DdsOptions dds;              ///< Domain and profile.
  dds::RealTimeOptions scheduling;  ///< SCHED_FIFO, mlockall, CPU (applied by main, before the
                                    ///< participant); the MPC worker runs one priority lower.
  std::string config_file;          ///< Controller settings (YAML); empty = built-in defaults.
  std::string model_file;           ///< Robot URDF.
  bool realtime = false;            ///< MPC on a worker thread (real-time sims).
  double stale_timeout_s = -1;      ///< Wall time without RobotState before damping, s;
                                    ///< < 0 = default: kRealTimeStaleTimeoutS (0.25) real-time;
                                    ///< kLockStepStaleTimeoutS (5.0) lock-step, where
                                    ///< the sim's clock stops while it waits for us, so a
                                    ///< gap is a starved or dead sim, never a robot falling
                                    ///< uncontrolled (the plant's own watchdog is sim time).
  std::string formulation;          ///< Overrides mpc.formulation when not empty.
  std::string solver;               ///< Overrides mpc.solver when not empty.
  std::string estimation_source;    ///< Overrides estimation.source when not empty.
  double report_period_s = 2.0;     ///< Console status line period (wall), s; <= 0 = off.
};

/// Applies the command-line overrides of `options` (formulation, solver, estimation
/// source) to `settings`; one message per name it does not know.
std::vector<std::string> ApplyOverrides(const ServiceOptions& options,
                                        control::ControllerSettings* settings);

/// The service's configuration, read and checked once: the URDF, the settings file (or the
/// built-in defaults) with the command-line overrides, validated against the robot.
struct ServiceConfiguration {
  std::optional<model::RobotDescription> robot;  ///< Empty when the URDF failed.
  control::ControllerSettings settings;
  std::vector<std::string> errors;  ///< One per problem (settings ones with file and line).
};
ServiceConfiguration LoadServiceConfiguration(const ServiceOptions& options);

class ServiceNode {
 public:
  /// Joins DDS with `settings` (checked against `robot`: LoadServiceConfiguration) on
  /// `robot`. Throws with a clear message when DDS cannot start.
  ServiceNode(const ServiceOptions& options, control::ControllerSettings settings,
              model::RobotDescription robot);
  ~ServiceNode();

  /// Runs until `stop` becomes true. Returns the process exit code.
  int Run(const std::atomic<bool>& stop);

 private:
  // Command intake (service_commands.cc): e-stop, authority, lease, queue.
  /// Makes the latest pending GaitCommand due at `stamp` (sim time) the current one.
  void ApplyDueCommand(double stamp);
  /// Makes `command` the current one (clamped, counted).
  void ApplyCommand(const msg::GaitCommand& command);
  /// Takes the GaitCommands that arrived: checked at the border, offered to the authority,
  /// then queued (damp and passive from the owner: applied at once).
  void TakeCommands();
  /// The border and the authority's verdict on one command: true = queue or apply it.
  bool Admit(const msg::GaitCommand& command,
             const eprosima::fastdds::dds::InstanceHandle_t& writer);
  /// Takes the EStops that arrived: engaged latches damping at once, a clear releases it.
  void TakeEStops();
  /// Releases authority at once when the owner's writer has left (unmatched).
  void CheckOwnerLeft();
  /// Per accepted state: the owner's lease; once lapsed, ramps the command to a stand.
  void CheckLease(double dt);
  /// After a Step: the command as the controller clamped it is the one reported; a new
  /// command the controller had to clamp is counted once (clamped_commands counts commands).
  void NoteClamping(std::uint32_t clamp_flags);
  /// Copies the authority's, the latch's and the lease's state into counters_.authority.
  void NoteAuthority();
  /// The fields of the state message just taken that the border needs.
  struct InputHeader {
    std::uint32_t session = 0;
    std::uint64_t seq = 0;
    double stamp = 0.0;
    std::uint32_t rejected_commands = 0;
  };
  /// Takes the next state message (the newest one in real time); false if none.
  bool TakeState();
  void HandleState();
  /// The sample the gate checks, from the message taken (sensors: with the last estimate).
  void BuildSample();
  /// Sensors: steps the estimator on the accepted sample; false when it diverged.
  bool Estimate();
  /// Copies the border's verdict into the counters and logs a new kind of rejection.
  void NoteRejection();
  /// Watches the motor layer's count of refused JointCommands (RobotState).
  void NoteMotorRefusals();
  void HandleStale();
  void Publish(const control::ControllerOutput& out, std::uint64_t state_seq, double stamp);
  /// After the JointCommand answering `state_seq` was written: its timing, a slow one logged.
  void NoteAnswerTime(std::uint64_t state_seq);
  void Report(bool force);
  void WorkerLoop();

  ServiceOptions options_;
  control::ControllerSettings settings_;
  model::RobotDescription robot_;
  std::unique_ptr<control::LocomotionController> controller_;
  std::unique_ptr<control::ForceSolver> worker_solver_;  // real-time mode only

  dds::Participant participant_;
  bool from_sensors_ = true;
  dds::Reader<msg::RobotState> state_reader_;    ///< ground-truth source
  dds::Reader<msg::SensorState> sensor_reader_;  ///< sensor source
  dds::Reader<msg::GaitCommand> command_reader_;
  dds::Reader<msg::EStop> estop_reader_;
  dds::Writer<msg::JointCommand> joint_writer_;
  dds::Writer<msg::FootForces> forces_writer_;
  dds::Writer<msg::ControllerStatus> status_writer_;

  // Reused samples (no allocation per tick).
  msg::RobotState state_msg_;
  msg::SensorState sensor_msg_;
  InputHeader in_;  ///< of the message taken
  estimation::SensorSample sensor_;
  std::unique_ptr<estimation::StateEstimator> estimator_;  ///< sensor source only
  msg::GaitCommand command_msg_;
  CommandQueue pending_;  ///< received commands waiting for their apply_at
  msg::GaitCommand incoming_command_;
  msg::EStop estop_msg_;
  control::CommandAuthority authority_;
  control::EStopLatch estop_;
  control::StopRampSettings stop_ramp_;
  eprosima::fastdds::dds::InstanceHandle_t owner_handle_;  ///< the owner's writer
  msg::GaitCommand owner_latest_;  ///< its latest command: the same again only refreshes
  bool lease_expired_ = false;     ///< slowing to a stand since the owner's lease lapsed
  std::uint64_t ignored_while_latched_ = 0;
  msg::JointCommand joint_msg_;
  msg::JointCommand answer_msg_;  ///< the answer to the last accepted state (for repeats)
  msg::FootForces forces_msg_;
  msg::ControllerStatus status_msg_;
  control::StateGate gate_;
  control::RobotStateSample incoming_;            ///< the sample being checked
  control::RobotStateSample sample_;              ///< the last accepted sample
  estimation::EstimatorReport estimator_report_;  ///< ground truth: health kOff
  bool estimator_diverged_ = false;               ///< the latest estimate diverged (fault, damp)
  bool have_rejected_count_ = false;
  std::uint32_t last_rejected_count_ = 0;
  int refusing_ticks_ = 0;  ///< samples in a row on which the motor layer's count rose
  /// Refusals in a row after which the controller damps (0.05 s at 500 Hz).
  static constexpr int kRefusedTicksToDamp = 25;
  control::LocomotionCommand command_;
  control::LocomotionCommand applied_;  ///< command_ as clamped by the controller.
  bool new_command_ = false;            ///< command_ not yet through a Step.
  msg::Mode commanded_mode_ = msg::MODE_PASSIVE;

  // Border bookkeeping.
  bool have_session_ = false;
  std::uint32_t session_ = 0;
  std::uint64_t last_state_seq_ = 0;
  double last_stamp_ = 0.0;
  std::uint64_t out_seq_ = 0;
  std::uint64_t states_handled_ = 0;
  std::uint64_t states_ignored_ = 0;
  std::uint64_t states_repeated_ = 0;  ///< repeated states (lock-step resend) answered again
  /// A new sim_session is a restart only after our session has been silent for its stale
  /// timeout, and at least this long (wall, s); before that it is a second simulator on
  /// the domain, and ignored. (A fixed 0.2 s let a second sim take over whenever a loaded
  /// machine held a lock-step sim up for 0.2 s, and the two then took turns.)
  static constexpr double kRestartSilenceS = 0.2;
  dds::ForeignSessions foreign_;  ///< states of another, concurrent sim session
  std::uint64_t write_failures_ = 0;
  std::uint64_t sim_restarts_ = 0;
  NodeCounters counters_;
  std::chrono::steady_clock::time_point last_state_wall_;  // our session's last state
  /// Silence since our session's last state, counted while Run's loop runs [s wall]; the
  /// stale timeout applies to it. A pass of the loop takes a few ms (a 2 ms wait); a gap
  /// longer than kMaxCountedLoopGapS between passes was the OS holding us up, not the sim.
  double silence_s_ = 0.0;
  static constexpr double kMaxCountedLoopGapS = 0.01;
  std::chrono::steady_clock::time_point last_loop_wall_;
  dds::LatencyHistogram loop_passes_;  ///< wall time between passes of Run's loop
  AnswerTiming timing_;                ///< state written → taken → answered
  std::chrono::steady_clock::time_point last_damp_wall_;  // last damp sent while stale
  std::chrono::steady_clock::time_point last_report_wall_;
  std::uint64_t states_at_last_report_ = 0;

  std::atomic<bool> worker_stop_{false};
  std::thread worker_;
};

}  // namespace quadmpc::node
