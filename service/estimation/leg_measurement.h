// What the legs measure of the trunk in one sample (the filters' measurement input), what
// the last update saw of it, and which stance feet slip.
#pragma once

#include <array>

#include <Eigen/Core>

namespace quadmpc::estimation {

/// What the legs measure in one sample, in the trunk frame.
struct LegMeasurement {
  std::array<Eigen::Vector3d, 4> p_BF{};  ///< Foot centre relative to the trunk, m.
  std::array<Eigen::Vector3d, 4> v_BF{};  ///< Its velocity relative to the trunk (ω×p + J q̇), m/s.
  std::array<Eigen::Vector3d, 4>
      v_roll_W{};  ///< Centre velocity of a foot rolling on the ground, world, m/s.
  std::array<bool, 4> contact{false, false, false, false};
  /// Trust in each foot's kinematics, (0, 1]: the velocity and height measurements' std is
  /// divided by it (ContactPrior::trust).
  std::array<double, 4> trust{1.0, 1.0, 1.0, 1.0};
  /// How far each loaded foot's centre sits below its radius above the ground (the
  /// foot's compression under its load), m, >= 0.
  std::array<double, 4> compression{0.0, 0.0, 0.0, 0.0};
};

/// Innovations of the last update (before the correction), stance feet used.
struct Innovation {
  double position_rms = 0.0;  ///< m
  double velocity_rms = 0.0;  ///< m/s
  int feet_used = 0;
  int slips = 0;  ///< Stance feet left out for slipping.
};

/// Which feet in contact slip: those whose trunk velocity `v_by_leg` (world, m/s: what
/// each foot says the trunk's velocity is) differs from the median (per axis) of the feet
/// in contact by more than `slip_velocity` (m/s). Against the median, not against the
/// estimate: an estimate that is off must still be corrected by the feet that agree.
std::array<bool, 4> SlippingFeet(const std::array<Eigen::Vector3d, 4>& v_by_leg,
                                 const std::array<bool, 4>& contact, double slip_velocity);

}  // namespace quadmpc::estimation
