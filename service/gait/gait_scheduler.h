// Gait scheduler: the global gait phase, each leg's actual stance/swing state, and the
// predicted contact schedule over the MPC horizon.
//
// Timing. The global phase φ advances at 1/T. A requested change of gait or period is
// applied at the next cycle boundary (φ wraps 1 → 0); from the stand gait with all four
// feet down it is applied at once (φ restarts at 0), since nothing can jump then.
//
// Legs. A leg's *actual* state follows the nominal pattern with rules that keep every
// foot path continuous whatever the pattern does:
//  - a stance leg lifts off only at (or within `liftoff_window` of) a nominal liftoff,
//    i.e. when its nominal swing has just begun; otherwise it stays in stance (after a
//    gait change that would put it mid-swing, it skips that step);
//  - a swing leg keeps its own liftoff/touchdown times, fixed at liftoff;
//  - early contact: a swing leg that reports contact after `early_contact_min_progress`
//    of its swing becomes stance at once (counted, flagged);
//  - late contact: a swing leg with no contact at its planned touchdown becomes *late*:
//    it keeps reaching down (see SwingTrajectory) and the predicted schedule treats it
//    as touching down on the next prediction step; it becomes stance on contact, or
//    after `late_timeout` (counted separately). It is counted late once it has been late
//    `late_count_after` (a sensed touchdown is always seen a few ms after it happens:
//    counting those made every touchdown a late one).
//  - sensor delay: contacts that describe the feet `contact_age` earlier date the
//    stance they start back by that age (the touchdown force ramp then runs from when
//    the foot landed), and lateness is judged at that time, not at the sample's.
//
// Prediction. PredictHorizon() runs the same rules forward on a copy of the state (no
// sensing; late legs touch down at the first substep), so the contact table the MPC gets
// is the schedule the legs will follow, including pending gait changes.
//
// Allocation: none after construction. Not thread-safe.
#pragma once

#include <array>
#include <cstdint>

#include <Eigen/Core>

#include "service/gait/gait_pattern.h"

namespace quadmpc::gait {

/// Scheduler settings (validated by the controller settings; see Validate()).
struct GaitSchedulerSettings {
  /// A stance leg may still lift off when its nominal swing is at most this fraction
  /// old; the swing then lasts the nominal remainder. [0, 0.5].
  double liftoff_window = 0.25;
  /// Contact is believed only after this fraction of a swing (filters scuffing at
  /// liftoff). [0, 1].
  double early_contact_min_progress = 0.5;
  /// A late leg is declared in stance after this many seconds without contact. > 0.
  double late_timeout = 0.15;
  /// A late leg is counted (ContactCounters::late) once it has been late this long, s,
  /// [0, late_timeout).
  double late_count_after = 0.006;
  /// A stance leg lifts off only after this fraction of the nominal stance duration on
  /// the ground (else it skips the step); stops a swing ending on a nominal liftoff of
  /// a just-switched pattern from lifting straight off again. [0, 1].
  double min_stance_fraction = 0.5;
  /// Use the contact flags passed to Update(); false = follow the plan blindly.
  bool use_contact_sensing = true;
  /// Prediction substep, s, > 0 (the MPC step is split into ceil(dt/substep) parts).
  double prediction_substep = 0.002;
};

/// The actual state of one leg.
enum class LegMode : std::uint8_t {
  kStance,  ///< On the ground (planned or detected), carries force.
  kSwing,   ///< In the air, following its swing trajectory.
  kLate,    ///< Past its planned touchdown without contact: reaching down.
};

std::string_view ToString(LegMode mode);

/// One leg's timing. Times are absolute (the clock passed to Update()), s.
struct LegState {
  LegMode mode = LegMode::kStance;
  double liftoff_time = 0.0;       ///< Start of the current/last swing.
  double touchdown_time = 0.0;     ///< Planned end of the current/last swing.
  double stance_start_time = 0.0;  ///< When the current/last stance began.
  bool early_touchdown = false;    ///< This Update() ended the swing on early contact.
  bool late_touchdown = false;     ///< This Update() ended a late swing (contact or timeout).
  bool lifted_off = false;         ///< This Update() started a swing.
  bool late_counted = false;       ///< This swing was counted late.
  bool touched_down = false;       ///< This Update() started a stance (any reason).

  bool in_air() const { return mode != LegMode::kStance; }
  double swing_duration() const { return touchdown_time - liftoff_time; }
};

/// Counters since construction / Reset().
struct ContactCounters {
  std::array<std::int64_t, kNumLegs> early{0, 0, 0, 0};         ///< Early touchdowns.
  std::array<std::int64_t, kNumLegs> late{0, 0, 0, 0};          ///< Swings that became late.
  std::array<std::int64_t, kNumLegs> late_timeout{0, 0, 0, 0};  ///< Late legs forced to stance.
};

/// The predicted schedule over the MPC horizon. Row k is time t0 + k·dt.
struct HorizonSchedule {
  static constexpr int kMaxTouchdowns = 8;  ///< Per leg within one horizon.
  /// One predicted touchdown: when, and the nominal stance that follows.
  struct Touchdown {
    double time = 0.0;             ///< s, absolute.
    double stance_duration = 0.0;  ///< Nominal stance length after it, s.
  };
  int steps = 0;
  double dt = 0.0;
  double t0 = 0.0;
  /// contact(k, i): leg i in stance at step k (N×4, sized by the scheduler).
  Eigen::Matrix<bool, Eigen::Dynamic, kNumLegs> contact;
  /// stance_index(k, i): -1 in swing; 0 = the stance the leg is in now; j >= 1 = the
  /// stance after touchdowns[i][j-1].
  Eigen::Matrix<int, Eigen::Dynamic, kNumLegs> stance_index;
  std::array<std::array<Touchdown, kMaxTouchdowns>, kNumLegs> touchdowns{};
  std::array<int, kNumLegs> num_touchdowns{0, 0, 0, 0};
  /// Remaining stance time of the current stance (legs in stance now), s; for the
  /// foothold planner's Raibert term of legs that are down.
  std::array<double, kNumLegs> current_stance_remaining{0, 0, 0, 0};
};

class GaitScheduler {
 public:
  /// `max_horizon_steps` sizes the prediction buffers.
  GaitScheduler(const GaitSchedulerSettings& settings, int max_horizon_steps);

  /// All legs in stance, phase 0, `pattern` active, no pending change, counters zeroed.
  void Reset(double time, const GaitPattern& pattern);

  /// Requests a pattern; applied at the next cycle boundary (at once from a full stand).
  /// Requesting the active pattern cancels a pending change. Cheap; call every tick.
  void Request(const GaitPattern& pattern);

  /// Advances to `time` (s, >= the last time; earlier times are ignored) with the
  /// measured foot contacts, which describe the feet `contact_age` s before `time` (a
  /// sensor's delay, >= 0; 0 = now): a sensed touchdown's stance starts then, and a leg is
  /// counted late by how late it was then. Fills the per-leg event flags of this call.
  void Update(double time, const std::array<bool, kNumLegs>& contact, double contact_age = 0.0);

  /// Predicts the schedule from the current time over `steps` steps of `dt` (s).
  /// steps is clamped to max_horizon_steps. Does not change the scheduler. `out` is
  /// sized on its first use (one allocation); later calls do not allocate.
  void PredictHorizon(double dt, int steps, HorizonSchedule* out) const;

  const LegState& leg(int i) const { return state_.legs[i]; }
  const GaitPattern& pattern() const { return state_.pattern; }
  bool has_pending() const { return state_.has_pending; }
  const GaitPattern& pending_pattern() const { return state_.pending; }
  double phase() const { return state_.phase; }
  double time() const { return state_.time; }
  const ContactCounters& counters() const { return counters_; }
  const GaitSchedulerSettings& settings() const { return settings_; }
  int max_horizon_steps() const { return max_horizon_steps_; }

  /// Swing progress of leg i at the current time, in [0, 1] (1 when late or in stance).
  double SwingProgress(int i) const;

  /// True if every leg is in stance.
  bool AllStance() const;

 private:
  struct State {
    double time = 0.0;
    double phase = 0.0;
    GaitPattern pattern;
    bool has_pending = false;
    GaitPattern pending;
    std::array<LegState, kNumLegs> legs{};
  };
  // Advances `s` to `time`. `contact` null = prediction (no sensing, late legs land);
  // else the contacts at time - contact_age.
  void Advance(State* s, double time, const std::array<bool, kNumLegs>* contact, double contact_age,
               ContactCounters* counters) const;

  GaitSchedulerSettings settings_;
  int max_horizon_steps_;
  State state_;
  ContactCounters counters_;
};

}  // namespace quadmpc::gait
