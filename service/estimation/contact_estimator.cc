#include "service/estimation/contact_estimator.h"

#include <algorithm>

namespace quadmpc::estimation {

ContactEstimator::ContactEstimator(const ContactSettings& settings) : settings_(settings) {
  Reset();
}

void ContactEstimator::Reset() {
  offset_ = settings_.force_offset;
  tracked_time_.fill(0.0);
  projection_.fill(1.0);
  above_.fill(0);
  force_.fill(0.0);
  contact_.fill(false);
}

double ContactEstimator::Calibrate(int leg, double raw) const {
  return settings_.force_gain[leg] * (raw - offset_[leg]) / projection_[leg];
}

void ContactEstimator::Update(const std::array<double, 4>& raw,
                              const std::array<double, 4>& calf_vertical, const ContactPrior& prior,
                              double dt) {
  // At most ×2: a steeper calf would also multiply the offset's error (a foot mid-swing
  // read 8 N of nothing at ×4).
  constexpr double kMinProjection = 0.5;
  for (int leg = 0; leg < 4; ++leg) {
    projection_[leg] =
        settings_.force_along_calf ? std::clamp(calf_vertical[leg], kMinProjection, 1.0) : 1.0;
    force_[leg] = Calibrate(leg, raw[leg]);
    if (!prior.expect_stance[leg]) {
      // Planned in the air: only a firm force is a contact (an early touchdown), and a
      // foot lifting off is let go at once — the last few newtons of a liftoff are a foot
      // already moving, which the leg kinematics would read as the trunk moving.
      contact_[leg] = force_[leg] > settings_.force_on_swing;
      above_[leg] = 0;
    } else if (contact_[leg]) {
      contact_[leg] = force_[leg] > settings_.force_off;
    } else {
      above_[leg] = force_[leg] > settings_.force_on_stance ? above_[leg] + 1 : 0;
      contact_[leg] = above_[leg] >= (prior.in_swing[leg] ? 2 : 1);
    }
    if (contact_[leg]) above_[leg] = 0;
    // An unloaded foot reads its offset: follow it slowly while the foot is surely up.
    // The mean of the unloaded readings until offset_tracking_time of them are in, then a
    // low-pass with that time constant: the first swing learns the offset (a foot whose
    // zero is 10 N off read a touchdown in its first flight, with the low-pass alone).
    if (prior.mid_swing[leg] && !contact_[leg] && settings_.offset_tracking_time > 0.0) {
      tracked_time_[leg] += dt;
      const double span = std::min(tracked_time_[leg], settings_.offset_tracking_time);
      const double a = span > 0.0 ? std::clamp(dt / span, 0.0, 1.0) : 0.0;
      offset_[leg] += a * (raw[leg] - offset_[leg]);
    }
  }
}

}  // namespace quadmpc::estimation
