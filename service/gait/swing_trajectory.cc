#include "service/gait/swing_trajectory.h"

#include <algorithm>
#include <cmath>

namespace quadmpc::gait {
namespace {
// Minimum-jerk blend b(s) and its first two derivatives with respect to s.
void Blend(double s, double* b, double* db, double* ddb) {
  const double s2 = s * s, s3 = s2 * s;
  *b = s3 * (10.0 - 15.0 * s + 6.0 * s2);
  *db = 30.0 * s2 * (1.0 - 2.0 * s + s2);
  *ddb = 60.0 * s * (1.0 - 3.0 * s + 2.0 * s2);
}
}  // namespace

SwingPoint EvaluateSwing(const SwingSpec& swing, const SwingSettings& settings, double t) {
  SwingPoint out;
  const double duration = std::max(swing.touchdown_time - swing.liftoff_time, 1e-6);
  const double v_td = std::max(settings.touchdown_velocity, 0.0);
  if (t >= swing.touchdown_time) {
    // Late: keep reaching down below the foothold.
    const double depth = std::min(v_td * (t - swing.touchdown_time), settings.max_reach_down);
    out.p_W = swing.p1_W;
    out.p_W.z() -= depth;
    if (depth < settings.max_reach_down) out.v_W.z() = -v_td;
    return out;
  }
  const double s = std::clamp((t - swing.liftoff_time) / duration, 0.0, 1.0);
  const double inv_T = 1.0 / duration;

  double b, db, ddb;
  Blend(s, &b, &db, &ddb);
  const Eigen::Vector3d delta = swing.p1_W - swing.p0_W;
  out.p_W.head<2>() = swing.p0_W.head<2>() + delta.head<2>() * b;
  out.v_W.head<2>() = delta.head<2>() * (db * inv_T);
  out.a_W.head<2>() = delta.head<2>() * (ddb * inv_T * inv_T);

  const double z0 = swing.p0_W.z(), z1 = swing.p1_W.z();
  const double z_apex = std::max(z0, z1) + std::max(swing.apex_height, 0.0);
  if (s <= 0.5) {
    // u = 2s over the first half; dz/dt = dz/du · 2/T.
    Blend(2.0 * s, &b, &db, &ddb);
    out.p_W.z() = z0 + (z_apex - z0) * b;
    out.v_W.z() = (z_apex - z0) * db * 2.0 * inv_T;
    out.a_W.z() = (z_apex - z0) * ddb * 4.0 * inv_T * inv_T;
  } else {
    // Cubic Hermite on u ∈ [0, 1]: z(0) = apex, z'(0) = 0, z(1) = z1, z'(1) = m with
    // m = −v_td · (T/2) (the derivative with respect to u).
    const double u = 2.0 * s - 1.0;
    const double half = 0.5 * duration;
    const double m = -v_td * half;
    const double u2 = u * u, u3 = u2 * u;
    const double h00 = 2 * u3 - 3 * u2 + 1, h01 = -2 * u3 + 3 * u2, h11 = u3 - u2;
    const double d00 = 6 * u2 - 6 * u, d01 = -6 * u2 + 6 * u, d11 = 3 * u2 - 2 * u;
    const double dd00 = 12 * u - 6, dd01 = -12 * u + 6, dd11 = 6 * u - 2;
    out.p_W.z() = h00 * z_apex + h01 * z1 + h11 * m;
    out.v_W.z() = (d00 * z_apex + d01 * z1 + d11 * m) / half;
    out.a_W.z() = (dd00 * z_apex + dd01 * z1 + dd11 * m) / (half * half);
  }
  return out;
}

}  // namespace quadmpc::gait
