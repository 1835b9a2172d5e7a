// Foot contact from the foot force sensors and the gait schedule.
//
// Each raw reading is calibrated, f = gain (raw − offset) [N], and the belief depends on
// what the schedule expects: a leg planned down (or late) is in contact from
// force_on_stance on until f falls below force_off (hysteresis), so a touchdown where the
// plan expects one is seen at the first rise of the force; a leg planned in the air is
// in contact only while f > force_on_swing, so a scuff mid-swing is not a touchdown and a
// foot lifting off is let go as soon as its swing begins (with the last newtons of a
// liftoff counted as contact, the foot's upward motion read as the trunk falling: a
// bound's flight started with 0.45 m/s of false vertical speed). The result is what the gait scheduler gets: a late touchdown keeps a leg
// in stance once it lands, an early one ends the swing at once (GaitScheduler).
// The offset is tracked in mid-swing (the foot unloaded), so a drifting sensor zero does
// not turn into false contacts: the mean of the unloaded readings until
// offset_tracking_time of them are in (the first swing replaces the configured offset),
// then a low-pass with that time constant.
//
// Allocation: none. Not thread-safe.
#pragma once

#include <array>

#include "service/estimation/estimation_settings.h"

namespace quadmpc::estimation {

/// What the gait schedule expects of each leg, FR, FL, RR, RL.
struct ContactPrior {
  std::array<bool, 4> expect_stance{true, true, true, true};  ///< Planned down, or late.
  std::array<bool, 4> mid_swing{false, false, false, false};  ///< In the middle of a swing.
  /// In a planned swing (an early touchdown then needs two samples in a row above the
  /// threshold: one noisy sample must not end a swing).
  std::array<bool, 4> in_swing{false, false, false, false};
  /// How far the leg kinematics of a foot in contact are trusted, (0, 1]: 1 in mid-stance,
  /// less near the planned touchdown and liftoff, where the foot is loading or unloading
  /// (its rubber, or the sim's compliant contact, springs back: a pushing-off foot moves
  /// up at tenths of a m/s with its force still on the sensor).
  std::array<double, 4> trust{1.0, 1.0, 1.0, 1.0};
};

class ContactEstimator {
 public:
  explicit ContactEstimator(const ContactSettings& settings);

  /// No contact believed; offsets back to the settings' (none tracked yet).
  void Reset();

  /// One sample: calibrates `raw` (counts), updates the belief; dt (s) drives the offset
  /// tracking. `calf_vertical`: each calf's vertical component (knee above foot: > 0),
  /// used when the settings say the sensor reads along the calf.
  void Update(const std::array<double, 4>& raw, const std::array<double, 4>& calf_vertical,
              const ContactPrior& prior, double dt);

  /// Calibrated normal force of `raw` for foot `leg`, N (the current offset, the latest
  /// calf angle).
  double Calibrate(int leg, double raw) const;

  const std::array<bool, 4>& contact() const { return contact_; }
  const std::array<double, 4>& force() const { return force_; }
  const std::array<double, 4>& offset() const { return offset_; }

 private:
  ContactSettings settings_;
  std::array<double, 4> offset_{};
  std::array<double, 4> tracked_time_{};  ///< s of unloaded readings in the offset, per foot
  std::array<double, 4> projection_{1.0, 1.0, 1.0, 1.0};  ///< what the sensor reads of N
  std::array<int, 4> above_{0, 0, 0, 0};  ///< samples in a row above the touchdown threshold
  std::array<double, 4> force_{};
  std::array<bool, 4> contact_{};
};

}  // namespace quadmpc::estimation
