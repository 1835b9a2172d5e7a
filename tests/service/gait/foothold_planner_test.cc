#include "service/gait/foothold_planner.h"

#include <cmath>

#include <gtest/gtest.h>

#include "tests/support/alloc_counter.h"

namespace quadmpc::gait {
namespace {

constexpr double kG = 9.81;

TEST(FootholdPlanner, AtRestLandsUnderTheHip) {
  FootholdPlanner planner{FootholdSettings{}};
  FootholdInput in;
  in.p_WB = {1.0, 2.0, 0.28};
  in.ground_z = 0.01;
  const Eigen::Vector3d p = planner.Plan(1, 0.1, 0.18, in);
  EXPECT_NEAR(p.x(), 1.0 + 0.1805, 1e-12);
  EXPECT_NEAR(p.y(), 2.0 + 0.1308, 1e-12);
  EXPECT_NEAR(p.z(), 0.01, 1e-12);
}

TEST(FootholdPlanner, HipIsYawRotated) {
  FootholdPlanner planner{FootholdSettings{}};
  FootholdInput in;
  in.yaw = M_PI / 2;
  const Eigen::Vector3d p = planner.Plan(0, 0.0, 0.18, in);  // FR at (0.1805, -0.1308)
  EXPECT_NEAR(p.x(), 0.1308, 1e-12);
  EXPECT_NEAR(p.y(), 0.1805, 1e-12);
  // With a yaw rate the hip is rotated to the yaw at touchdown.
  in.yaw = 0.0;
  in.yaw_rate_cmd = 1.0;
  FootholdSettings no_terms;
  no_terms.raibert_gain = no_terms.capture_point_gain = no_terms.centripetal_gain = 0.0;
  FootholdPlanner bare{no_terms};
  const Eigen::Vector3d q = bare.Plan(0, 0.2, 0.18, in);
  EXPECT_NEAR(q.x(), std::cos(0.2) * 0.1805 + std::sin(0.2) * 0.1308, 1e-12);
  EXPECT_NEAR(q.y(), std::sin(0.2) * 0.1805 - std::cos(0.2) * 0.1308, 1e-12);
}

TEST(FootholdPlanner, RaibertTermIsHalfStanceTimesVelocity) {
  FootholdSettings settings;
  settings.centripetal_gain = 0.0;
  FootholdPlanner planner{settings};
  FootholdInput in;
  in.v_WB_W = {0.8, -0.2, 0.0};
  in.v_cmd_W = {0.8, -0.2};  // no velocity error: no capture-point term
  const double dt = 0.05, T_st = 0.2;
  const Eigen::Vector3d p = planner.Plan(2, dt, T_st, in);
  EXPECT_NEAR(p.x(), -0.1805 + 0.8 * dt + 0.5 * T_st * 0.8, 1e-12);
  EXPECT_NEAR(p.y(), -0.1308 - 0.2 * dt - 0.5 * T_st * 0.2, 1e-12);
}

TEST(FootholdPlanner, CapturePointTermFeedsBackVelocityError) {
  FootholdSettings settings;
  settings.raibert_gain = 0.0;
  settings.centripetal_gain = 0.0;
  FootholdPlanner planner{settings};
  FootholdInput in;
  in.height = 0.3;
  in.v_WB_W = {0.3, 0.1, 0.0};  // pushed: moving though commanded to stand
  const Eigen::Vector3d p = planner.Plan(0, 0.0, 0.18, in);
  const double k = std::sqrt(0.3 / kG);
  EXPECT_NEAR(p.x(), 0.1805 + k * 0.3, 1e-12);
  EXPECT_NEAR(p.y(), -0.1308 + k * 0.1, 1e-12);
}

TEST(FootholdPlanner, OffsetClampedToReach) {
  FootholdSettings settings;
  settings.max_offset = 0.1;
  FootholdPlanner planner{settings};
  FootholdInput in;
  in.v_WB_W = {5.0, 0.0, 0.0};
  const Eigen::Vector3d p = planner.Plan(0, 0.0, 0.2, in);
  EXPECT_NEAR(std::hypot(p.x() - 0.1805, p.y() + 0.1308), 0.1, 1e-12);
  // Non-finite input never yields a non-finite foothold offset.
  in.v_WB_W.x() = std::nan("");
  EXPECT_TRUE(planner.Plan(0, 0.0, 0.2, in).allFinite());
}

TEST(FootholdPlanner, PredictedFootholdsFollowTheSchedule) {
  GaitScheduler s(GaitSchedulerSettings{}, 24);
  s.Reset(0.0, MakeGaitPattern(GaitType::kTrot, 0.36));
  double t = 0.0;
  for (int k = 0; k < 50; ++k) {
    t += 0.002;
    std::array<bool, kNumLegs> c;
    for (int i = 0; i < kNumLegs; ++i)
      c[i] = !s.leg(i).in_air() || t + 1e-7 >= s.leg(i).touchdown_time;
    s.Update(t, c);
  }
  HorizonSchedule h;
  s.PredictHorizon(0.03, 24, &h);
  FootholdPlanner planner{FootholdSettings{}};
  FootholdInput in;
  in.v_cmd_W = {0.5, 0.0};
  in.v_WB_W = {0.5, 0.0, 0.0};
  std::array<Eigen::Vector3d, kNumLegs> current;
  for (int i = 0; i < kNumLegs; ++i) current[i] = Eigen::Vector3d(9.0 + i, 0, 0);
  FootholdMatrix out(24, 12);
  testing::AllocationCounter counter;
  planner.PredictFootholds(h, current, in, &out);
  EXPECT_EQ(counter.count(), 0);
  for (int i = 0; i < kNumLegs; ++i) {
    for (int k = 0; k < h.steps; ++k) {
      const int idx = h.stance_index(k, i);
      const Eigen::Vector3d p = out.block<1, 3>(k, 3 * i).transpose();
      if (idx == 0) {
        EXPECT_TRUE(p.isApprox(current[i])) << i << " " << k;
      } else if (idx > 0) {
        const auto& td = h.touchdowns[i][idx - 1];
        EXPECT_TRUE(p.isApprox(planner.Plan(i, td.time - h.t0, td.stance_duration, in)));
      }
    }
    // Successive footholds of a leg are one cycle of travel apart: v·T = 0.18 m.
    if (h.num_touchdowns[i] >= 2) {
      const auto& a = h.touchdowns[i][0];
      const auto& b = h.touchdowns[i][1];
      const double dx = planner.Plan(i, b.time - h.t0, b.stance_duration, in).x() -
                        planner.Plan(i, a.time - h.t0, a.stance_duration, in).x();
      EXPECT_NEAR(dx, 0.5 * (b.time - a.time), 1e-9);
    }
  }
}

}  // namespace
}  // namespace quadmpc::gait
