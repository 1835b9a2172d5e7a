// The SensorState stamp from the robot's own clock: its 32-bit microsecond tick (A1
// legged_sdk 3.3 LowState.tick, Unitree LowState_.tick; the fake robot's is its sim time),
// in seconds, unwrapped: the first state's stamp is its tick, each next one adds the
// tick's step.
//
// Why the robot's clock and not the reception time: the controller steps on these stamps,
// and a client that schedules on the robot's time (the mission runner, on the fake robot's
// sim time) must see its commands applied on the same clock; with the bridge's own clock
// they applied early through the bridge (by the time the bridge ran before the robot's
// first state, and more with every slip of a fake robot slower than real time).
// Reception jitter stays out of the estimator's time steps as well.
//
// Guards (each counted in discontinuities(); the stamp always increases):
//   - a step of the tick outside (0, max_step] (a board restart, a frozen or jumping
//     counter): this state is stamped at the previous stamp plus the reception interval
//     (clamped to (0, max_step]), and the clock re-anchors on its tick;
//   - the tick's rate is judged against the reception clock over windows of kRateWindowS:
//     until the first window shows a rate within [0.5, 2] (a microsecond counter), and
//     whenever a window does not (a millisecond counter, a fake robot far slower than
//     real time), each state advances by its reception interval (on_reception_clock()).
// No allocation; not thread-safe.
#pragma once

#include <cstdint>

namespace quadmpc::bridge {

class RobotClock {
 public:
  /// Reception time over which the tick's rate is judged, s.
  static constexpr double kRateWindowS = 1.0;

  /// max_step_s: largest plausible step between two states, s (the service's state gate
  /// accepts steps up to 0.5 s).
  explicit RobotClock(double max_step_s = 0.5) : max_step_(max_step_s) {}

  /// The stamp of a state with `tick_us`, received at `received_s` (the bridge's steady
  /// clock, s). Strictly increasing over calls.
  double Stamp(std::uint32_t tick_us, double received_s);

  std::uint64_t discontinuities() const { return discontinuities_; }
  /// True while a judged window has shown an implausible tick rate.
  bool on_reception_clock() const { return judged_ && !tick_rate_ok_; }

 private:
  double ReceptionStep(double received_s) const;
  void JudgeRate(double tick_step_s, double received_s);

  double max_step_;
  bool started_ = false;
  bool tick_rate_ok_ = false;  ///< the latest window's rate was plausible
  bool judged_ = false;        ///< a window has been judged
  std::uint32_t last_tick_ = 0;
  double last_stamp_ = 0.0;
  double last_received_ = 0.0;
  double window_start_ = 0.0;  ///< reception time the rate window began
  double window_ticks_ = 0.0;  ///< tick seconds counted in the window
  std::uint64_t discontinuities_ = 0;
};

}  // namespace quadmpc::bridge
