#include "service/gait/gait_scheduler.h"

#include <algorithm>
#include <cmath>

namespace quadmpc::gait {
namespace {
// Events closer than this to a tick count as at the tick (phase round-off).
constexpr double kTimeEpsilon = 1e-7;
}  // namespace

std::string_view ToString(LegMode mode) {
  switch (mode) {
    case LegMode::kStance:
      return "stance";
    case LegMode::kSwing:
      return "swing";
    case LegMode::kLate:
      return "late";
  }
  return "unknown";
}

GaitScheduler::GaitScheduler(const GaitSchedulerSettings& settings, int max_horizon_steps)
    : settings_(settings), max_horizon_steps_(std::max(1, max_horizon_steps)) {
  Reset(0.0, MakeGaitPattern(GaitType::kStand, 0.5));
}

void GaitScheduler::Reset(double time, const GaitPattern& pattern) {
  state_ = State{};
  state_.time = time;
  state_.phase = 0.0;
  state_.pattern = pattern;
  for (LegState& leg : state_.legs) {
    leg = LegState{};
    leg.liftoff_time = time;
    leg.touchdown_time = time;
    leg.stance_start_time = time - 1e6;  // standing "forever": may lift off at once
  }
  counters_ = ContactCounters{};
}

namespace {
bool SamePattern(const GaitPattern& a, const GaitPattern& b) {
  return a.type == b.type && a.period == b.period && a.duty == b.duty && a.offset == b.offset;
}
}  // namespace

void GaitScheduler::Request(const GaitPattern& pattern) {
  if (SamePattern(pattern, state_.pattern)) {
    state_.has_pending = false;
    return;
  }
  state_.pending = pattern;
  state_.has_pending = true;
}

bool GaitScheduler::AllStance() const {
  for (const LegState& leg : state_.legs) {
    if (leg.mode != LegMode::kStance) return false;
  }
  return true;
}

double GaitScheduler::SwingProgress(int i) const {
  const LegState& leg = state_.legs[i];
  if (leg.mode != LegMode::kSwing) return 1.0;
  const double duration = leg.swing_duration();
  if (!(duration > 0.0)) return 1.0;
  return std::clamp((state_.time - leg.liftoff_time) / duration, 0.0, 1.0);
}

void GaitScheduler::Update(double time, const std::array<bool, kNumLegs>& contact,
                           double contact_age) {
  const bool sensing = settings_.use_contact_sensing;
  Advance(&state_, time, sensing ? &contact : nullptr, sensing ? std::max(contact_age, 0.0) : 0.0,
          &counters_);
}

void GaitScheduler::Advance(State* s, double time, const std::array<bool, kNumLegs>* contact,
                            double contact_age, ContactCounters* counters) const {
  for (LegState& leg : s->legs) {
    leg.early_touchdown = leg.late_touchdown = leg.lifted_off = leg.touched_down = false;
  }
  if (!(time >= s->time)) return;  // earlier (or NaN) times are ignored
  const double dt = time - s->time;

  // From a full stand a change cannot make anything jump: apply it now.
  bool all_stance = true;
  for (const LegState& leg : s->legs) all_stance = all_stance && leg.mode == LegMode::kStance;
  if (s->has_pending && s->pattern.duty >= 1.0 && all_stance) {
    s->pattern = s->pending;
    s->has_pending = false;
    s->phase = 0.0;
  }

  double phase = s->phase + dt / s->pattern.period;
  if (phase >= 1.0) {
    if (s->has_pending) {
      const double excess_time = (phase - 1.0) * s->pattern.period;
      s->pattern = s->pending;
      s->has_pending = false;
      phase = excess_time / s->pattern.period;
    }
    phase -= std::floor(phase);
  }
  s->phase = phase;
  s->time = time;

  const GaitPattern& p = s->pattern;
  const double sensed_time = time - contact_age;  // what the contact flags describe
  for (int i = 0; i < kNumLegs; ++i) {
    LegState& leg = s->legs[i];
    const bool sensed = contact != nullptr && (*contact)[i];
    // A sensed touchdown happened by sensed_time, never before this swing began.
    const double sensed_stance_start = std::max(sensed_time, leg.liftoff_time);
    // Swing / late → stance.
    if (leg.mode == LegMode::kSwing) {
      const double duration = leg.swing_duration();
      const double progress = duration > 0.0 ? (time - leg.liftoff_time) / duration : 1.0;
      if (contact != nullptr && sensed && progress >= settings_.early_contact_min_progress &&
          time + kTimeEpsilon < leg.touchdown_time) {
        leg.mode = LegMode::kStance;
        leg.stance_start_time = sensed_stance_start;
        leg.early_touchdown = leg.touched_down = true;
        if (counters) ++counters->early[i];
      } else if (time + kTimeEpsilon >= leg.touchdown_time) {
        if (contact == nullptr || sensed) {
          leg.mode = LegMode::kStance;
          leg.stance_start_time = contact == nullptr ? leg.touchdown_time : sensed_stance_start;
          leg.touched_down = true;
        } else {
          leg.mode = LegMode::kLate;
          leg.late_counted = false;
        }
      }
    }
    if (leg.mode == LegMode::kLate) {
      const double late_for = sensed_time + kTimeEpsilon - leg.touchdown_time;
      const bool count = !leg.late_counted && late_for >= settings_.late_count_after;
      if (count && !(contact == nullptr || sensed)) {
        leg.late_counted = true;  // still no contact this late: counted, once per swing
        if (counters) ++counters->late[i];
      }
      if (contact == nullptr || sensed) {
        leg.mode = LegMode::kStance;
        leg.stance_start_time = contact == nullptr ? time : sensed_stance_start;
        leg.late_touchdown = leg.touched_down = true;
      } else if (time - leg.touchdown_time >= settings_.late_timeout) {
        leg.mode = LegMode::kStance;
        leg.stance_start_time = time;
        leg.late_touchdown = leg.touched_down = true;
        if (counters) ++counters->late_timeout[i];
      }
    }
    if (leg.touched_down) continue;
    // Stance → swing, only at a nominal liftoff.
    if (leg.mode == LegMode::kStance && p.duty < 1.0) {
      const double psi = LegPhase(p, i, phase);
      if (psi >= p.duty) {
        const double swing_nominal = p.swing_duration();
        const double swing_progress = (psi - p.duty) / (1.0 - p.duty);
        const bool stood_long_enough =
            time - leg.stance_start_time >= settings_.min_stance_fraction * p.stance_duration();
        if (swing_progress <= settings_.liftoff_window && stood_long_enough) {
          leg.mode = LegMode::kSwing;
          leg.liftoff_time = time;
          leg.touchdown_time = time + (1.0 - swing_progress) * swing_nominal;
          leg.lifted_off = true;
        }
      }
    }
  }
}

void GaitScheduler::PredictHorizon(double dt, int steps, HorizonSchedule* out) const {
  steps = std::clamp(steps, 0, max_horizon_steps_);
  out->steps = steps;
  out->dt = dt;
  out->t0 = state_.time;
  if (out->contact.rows() != max_horizon_steps_) {
    out->contact.resize(max_horizon_steps_, kNumLegs);  // first use only
    out->stance_index.resize(max_horizon_steps_, kNumLegs);
  }
  out->num_touchdowns = {0, 0, 0, 0};
  std::array<int, kNumLegs> index{0, 0, 0, 0};
  std::array<bool, kNumLegs> lifted{false, false, false, false};
  for (int i = 0; i < kNumLegs; ++i) {
    out->current_stance_remaining[i] = state_.legs[i].mode == LegMode::kStance ? steps * dt : 0.0;
  }
  const int substeps =
      std::max(1, static_cast<int>(std::ceil(dt / settings_.prediction_substep - 1e-9)));
  State s = state_;
  for (int k = 0; k < steps; ++k) {
    for (int i = 0; i < kNumLegs; ++i) {
      const bool stance = s.legs[i].mode == LegMode::kStance;
      out->contact(k, i) = stance;
      out->stance_index(k, i) = stance ? index[i] : -1;
    }
    if (k + 1 == steps) break;
    const double t_start = state_.time + k * dt;
    for (int j = 1; j <= substeps; ++j) {
      const double t = j == substeps ? state_.time + (k + 1) * dt : t_start + j * dt / substeps;
      Advance(&s, t, nullptr, 0.0, nullptr);
      for (int i = 0; i < kNumLegs; ++i) {
        const LegState& leg = s.legs[i];
        if (leg.lifted_off && !lifted[i]) {
          lifted[i] = true;
          if (index[i] == 0 && state_.legs[i].mode == LegMode::kStance) {
            out->current_stance_remaining[i] = leg.liftoff_time - state_.time;
          }
        }
        if (leg.touched_down) {
          ++index[i];
          int& n = out->num_touchdowns[i];
          if (n < HorizonSchedule::kMaxTouchdowns) {
            out->touchdowns[i][n].time = leg.stance_start_time;
            out->touchdowns[i][n].stance_duration = s.pattern.stance_duration();
            ++n;
          }
          // Beyond kMaxTouchdowns the last entry is reused (only with absurd horizons).
          index[i] = std::min(index[i], HorizonSchedule::kMaxTouchdowns);
        }
      }
    }
  }
}

}  // namespace quadmpc::gait
