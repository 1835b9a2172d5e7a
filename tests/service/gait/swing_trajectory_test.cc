#include "service/gait/swing_trajectory.h"

#include <gtest/gtest.h>

namespace quadmpc::gait {
namespace {

SwingSpec Spec() {
  SwingSpec s;
  s.p0_W = {0.10, -0.13, 0.00};
  s.p1_W = {0.25, -0.10, 0.02};
  s.liftoff_time = 1.0;
  s.touchdown_time = 1.18;
  s.apex_height = 0.08;
  return s;
}

TEST(SwingTrajectory, Endpoints) {
  const SwingSpec spec = Spec();
  SwingSettings settings;
  const SwingPoint a = EvaluateSwing(spec, settings, spec.liftoff_time);
  EXPECT_TRUE(a.p_W.isApprox(spec.p0_W, 1e-12));
  EXPECT_NEAR(a.v_W.norm(), 0.0, 1e-12);
  const SwingPoint b = EvaluateSwing(spec, settings, spec.touchdown_time - 1e-12);
  EXPECT_NEAR((b.p_W - spec.p1_W).norm(), 0.0, 1e-9);
  EXPECT_NEAR(b.v_W.head<2>().norm(), 0.0, 1e-9);
  EXPECT_NEAR(b.v_W.z(), -settings.touchdown_velocity, 1e-6);
  // Before liftoff: held at the start.
  EXPECT_TRUE(EvaluateSwing(spec, settings, 0.5).p_W.isApprox(spec.p0_W, 1e-12));
}

TEST(SwingTrajectory, ApexAtMidSwing) {
  const SwingSpec spec = Spec();
  SwingSettings settings;
  const double mid = 0.5 * (spec.liftoff_time + spec.touchdown_time);
  const SwingPoint m = EvaluateSwing(spec, settings, mid);
  EXPECT_NEAR(m.p_W.z(), 0.02 + 0.08, 1e-12);
  EXPECT_NEAR(m.v_W.z(), 0.0, 1e-12);
  // Nothing higher along the way, nothing below the lower endpoint.
  double z_max = -1, z_min = 1;
  for (int k = 0; k <= 1000; ++k) {
    const double t = spec.liftoff_time + k * (spec.touchdown_time - spec.liftoff_time) / 1000;
    const double z = EvaluateSwing(spec, settings, t).p_W.z();
    z_max = std::max(z_max, z);
    z_min = std::min(z_min, z);
  }
  EXPECT_NEAR(z_max, 0.10, 1e-9);
  EXPECT_GE(z_min, -1e-12);
  // Horizontal progress is half way at mid-swing (symmetric blend).
  EXPECT_NEAR(m.p_W.x(), 0.5 * (0.10 + 0.25), 1e-12);
}

// Velocity and acceleration are the time derivatives of the position (central
// differences), and position and velocity are continuous across the apex.
TEST(SwingTrajectory, DerivativesMatchFiniteDifferences) {
  const SwingSpec spec = Spec();
  SwingSettings settings;
  const double h = 1e-6;
  for (int k = 1; k < 100; ++k) {
    const double t = spec.liftoff_time + k * (spec.touchdown_time - spec.liftoff_time) / 100 + 1e-4;
    const SwingPoint p = EvaluateSwing(spec, settings, t);
    const SwingPoint pp = EvaluateSwing(spec, settings, t + h);
    const SwingPoint pm = EvaluateSwing(spec, settings, t - h);
    const Eigen::Vector3d v_fd = (pp.p_W - pm.p_W) / (2 * h);
    EXPECT_NEAR((v_fd - p.v_W).norm(), 0.0, 1e-5) << t;
    const Eigen::Vector3d a_fd = (pp.v_W - pm.v_W) / (2 * h);
    EXPECT_NEAR((a_fd - p.a_W).norm(), 0.0, 1e-3) << t;
  }
  const double mid = 0.5 * (spec.liftoff_time + spec.touchdown_time);
  const SwingPoint l = EvaluateSwing(spec, settings, mid - 1e-9);
  const SwingPoint r = EvaluateSwing(spec, settings, mid + 1e-9);
  EXPECT_NEAR((l.p_W - r.p_W).norm(), 0.0, 1e-8);
  EXPECT_NEAR((l.v_W - r.v_W).norm(), 0.0, 1e-6);
}

TEST(SwingTrajectory, LateFootReachesDownThenHolds) {
  const SwingSpec spec = Spec();
  SwingSettings settings;
  settings.touchdown_velocity = 0.5;
  settings.max_reach_down = 0.05;
  const SwingPoint a = EvaluateSwing(spec, settings, spec.touchdown_time + 0.04);
  EXPECT_NEAR(a.p_W.z(), spec.p1_W.z() - 0.02, 1e-12);
  EXPECT_NEAR(a.v_W.z(), -0.5, 1e-12);
  EXPECT_NEAR(a.p_W.x(), spec.p1_W.x(), 1e-12);
  const SwingPoint b = EvaluateSwing(spec, settings, spec.touchdown_time + 1.0);
  EXPECT_NEAR(b.p_W.z(), spec.p1_W.z() - 0.05, 1e-12);
  EXPECT_EQ(b.v_W.z(), 0.0);
}

}  // namespace
}  // namespace quadmpc::gait
