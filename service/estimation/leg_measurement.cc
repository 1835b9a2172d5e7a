#include "service/estimation/leg_measurement.h"

#include <algorithm>

namespace quadmpc::estimation {
namespace {

/// Per axis, the median of the first n of `v`.
Eigen::Vector3d Median(const std::array<Eigen::Vector3d, 4>& v, int n) {
  Eigen::Vector3d m;
  for (int axis = 0; axis < 3; ++axis) {
    std::array<double, 4> a{};
    for (int i = 0; i < n; ++i) a[i] = v[i][axis];
    std::sort(a.begin(), a.begin() + n);
    m[axis] = n % 2 ? a[n / 2] : 0.5 * (a[n / 2 - 1] + a[n / 2]);
  }
  return m;
}

}  // namespace

std::array<bool, 4> SlippingFeet(const std::array<Eigen::Vector3d, 4>& v_by_leg,
                                 const std::array<bool, 4>& contact, double slip_velocity) {
  std::array<Eigen::Vector3d, 4> v_feet{};
  int in_contact = 0;
  for (int leg = 0; leg < 4; ++leg) {
    if (contact[leg]) v_feet[in_contact++] = v_by_leg[leg];
  }
  const Eigen::Vector3d v_median = Median(v_feet, std::max(in_contact, 1));
  std::array<bool, 4> slipping{false, false, false, false};
  for (int leg = 0; leg < 4; ++leg) {
    slipping[leg] = contact[leg] && (v_by_leg[leg] - v_median).norm() > slip_velocity;
  }
  return slipping;
}

}  // namespace quadmpc::estimation
