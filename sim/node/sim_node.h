// quadmpc-sim: the A1 plant as a DDS participant (DESIGN.md §4-6).
//
// Publishes RobotState (quadmpc/robot_state, the ground truth) and SensorState
// (quadmpc/sensor_state, what the A1's sensors report: SensorModel, one period late by
// default) once per control period, with the same seq and stamp, and applies
// JointCommand (quadmpc/joint_command) through the plant's motor model. A lock-step
// resend writes both again, unchanged; the command answering a seq answers both.
// Both modes start stepping only once wait_readers state readers (RobotState and
// SensorState readers counted together) and the command reader are matched
// (discovery time never changes a run, and the robot does not collapse under the watchdog
// before its controller has joined).
// - Lock-step: each period: publish state seq k, wait (command_timeout, wall) for the JointCommand
//   with state_seq == k (older ones are dropped), apply it, advance one period. On
//   timeout the last command stays in force and `missed_commands` counts it; the plant's
//   watchdog damps the motors after 50 ms of sim time without a fresh command. While it
//   waits, the state is published again every resend_period (same seq and content;
//   `states_resent`): the controller answers a repeated state with its previous answer,
//   so a sample lost in transport, or a command written before the controller's writer
//   had discovered this reader, costs a resend period, not a miss.
// - Real-time: each period: publish state k, wait up to half a period for the command
//   answering it (it then acts on this period's physics, as a motor driver applies a
//   command when it arrives), advance one period, then wait for the period's end on the
//   wall clock, applying the newest command as it arrives (a late answer acts from the
//   next period on). A period that ends without a command answering state k
//   (state_seq >= k) counts in `missed_commands`, as a lock-step timeout does; the last
//   command stays in force, and the watchdog (kRealTimeWatchdogTimeout, 0.25 s by
//   default) damps only after a longer silence. A sim that falls more than a period
//   behind its clock (the OS held it up) does not run the lost periods back to back,
//   which the controller could not answer: it moves its clock on (`slips`,
//   `slipped_time`), so sim time pauses with the process, as the world would for it.
// Rejected commands (non-finite, negative or out-of-range gains) are counted by the plant
// and never applied. Counters travel in every RobotState and SensorState.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <string>

#include "sim/node/sim_config.h"

namespace quadmpc::sim {

struct SimSummary {
  double sim_time = 0.0;                      ///< [s]
  double wall_time = 0.0;                     ///< [s], from the first step
  std::uint64_t states_published = 0;         ///< RobotStates, one a period (resends not counted)
  std::uint64_t sensor_states_published = 0;  ///< SensorStates, one a period (resends not counted)
  std::uint64_t write_failures = 0;           ///< RobotState and SensorState writes that failed
  std::uint64_t commands_received =
      0;  ///< answering commands taken (lock-step) or new ones (real time)
  std::uint64_t stale_commands = 0;  ///< lock-step: commands answering an older state, dropped
  std::uint64_t missed_commands =
      0;  ///< states not answered: lock-step timeouts, real-time periods ending unanswered
  std::uint64_t states_resent =
      0;                       ///< lock-step: unanswered states published again (both messages)
  std::uint64_t overruns = 0;  ///< real time: periods whose physics ended after the period's end
  std::uint64_t slips = 0;  ///< real time: times the clock moved on after falling > 1 period behind
  double slipped_time = 0.0;  ///< real time: wall time the clock moved on by, in total [s]
  /// Wall time from publishing a state to taking the first command that answers it [s],
  /// late answers included (up to 256 periods; 10 us bins; NaN when nothing was answered):
  /// the control latency as the robot sees it.
  double answer_latency_p50 = 0.0;
  double answer_latency_p99 = 0.0;
  double answer_latency_max = 0.0;
  PlantCounters plant;  ///< accepted / rejected / watchdog trips
  std::uint32_t sim_session = 0;
  bool stopped_by_signal = false;
  std::string robot_port;  ///< the robot port's own counters (a1-udp), or empty

  double real_time_factor() const { return wall_time > 0 ? sim_time / wall_time : 0.0; }
};

class SimNode {
 public:
  /// Builds the plant (throws like A1Plant) and joins DDS (throws std::runtime_error).
  explicit SimNode(const SimConfig& config);
  ~SimNode();
  SimNode(const SimNode&) = delete;
  SimNode& operator=(const SimNode&) = delete;

  /// Runs until `duration` of sim time or until *stop becomes true; prints a status line
  /// every status_period and returns the totals.
  SimSummary Run(const std::atomic<bool>& stop);

 private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace quadmpc::sim
