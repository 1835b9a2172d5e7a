// The controller against the single-rigid-body stand-in plant (tests/service/control/plants.h):
// the whole loop — schedule, footholds, force plan, stance and swing legs — before it
// meets the Simbody plant. The force solver is the BalanceForceSolver stand-in.
#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

#include "service/control/locomotion_controller.h"
#include "tests/service/control/plants.h"

namespace quadmpc::control {
namespace {

using testing::A1;
using testing::SrbPlant;
using testing::SrbPlantSettings;

constexpr double kTick = 0.002;

struct RunStats {
  double min_height = 1e9, max_height = -1e9, max_tilt = 0.0;
  double mean_vx = 0.0, mean_vy = 0.0, mean_yaw_rate = 0.0;
  int samples = 0;
  bool damped = false;
};

// Runs `seconds` of `cmd`; statistics over the last `window` seconds (velocities in the
// heading frame).
RunStats Drive(LocomotionController* c, SrbPlant* plant, const LocomotionCommand& cmd,
               double seconds, double window) {
  RunStats st;
  const int n = static_cast<int>(std::lround(seconds / kTick));
  const int from = n - static_cast<int>(std::lround(window / kTick));
  for (int k = 0; k < n; ++k) {
    const ControllerOutput& out = c->Step(plant->state(), cmd);
    st.damped = st.damped || out.status.mode == ControllerMode::kDamp;
    plant->Apply(out, kTick);
    const auto& s = plant->state();
    st.min_height = std::min(st.min_height, s.p_WB.z());
    st.max_height = std::max(st.max_height, s.p_WB.z());
    st.max_tilt = std::max({st.max_tilt, std::abs(plant->roll()), std::abs(plant->pitch())});
    if (k >= from) {
      const double yaw = plant->Rpy().z();
      st.mean_vx += std::cos(yaw) * s.v_WB_W.x() + std::sin(yaw) * s.v_WB_W.y();
      st.mean_vy += -std::sin(yaw) * s.v_WB_W.x() + std::cos(yaw) * s.v_WB_W.y();
      st.mean_yaw_rate += s.w_WB_W.z();
      ++st.samples;
    }
  }
  st.mean_vx /= st.samples;
  st.mean_vy /= st.samples;
  st.mean_yaw_rate /= st.samples;
  return st;
}

LocomotionCommand Trot(double vx, double vy = 0.0, double yaw_rate = 0.0) {
  LocomotionCommand c;
  c.mode = RequestedMode::kLocomotion;
  c.gait = gait::GaitType::kTrot;
  c.vx = vx;
  c.vy = vy;
  c.yaw_rate = yaw_rate;
  c.height = 0.28;
  return c;
}

class SrbClosedLoop : public ::testing::Test {
 protected:
  SrbClosedLoop() : controller_(A1(), SrbPlantSettings(), nullptr) {
    LocomotionCommand stand;
    stand.mode = RequestedMode::kStand;
    Drive(&controller_, &plant_, stand, 2.0, 0.5);
  }
  LocomotionController controller_;
  SrbPlant plant_;
};

TEST_F(SrbClosedLoop, TrotsInPlace) {
  ASSERT_EQ(controller_.mode(), ControllerMode::kLocomotion);
  const RunStats st = Drive(&controller_, &plant_, Trot(0.0), 4.0, 2.0);
  EXPECT_FALSE(st.damped);
  EXPECT_EQ(controller_.output().status.gait, gait::GaitType::kTrot);
  EXPECT_GT(st.min_height, 0.24);
  EXPECT_LT(st.max_tilt, 0.15);
  EXPECT_NEAR(st.mean_vx, 0.0, 0.05);
  EXPECT_NEAR(st.mean_vy, 0.0, 0.05);
  const auto& cc = controller_.output().status.contact_counters;
  for (int i = 0; i < 4; ++i) EXPECT_EQ(cc.late_timeout[i], 0) << i;
}

TEST_F(SrbClosedLoop, TrotsForwardAtHalfMetrePerSecond) {
  const RunStats st = Drive(&controller_, &plant_, Trot(0.5), 6.0, 3.0);
  EXPECT_FALSE(st.damped);
  EXPECT_GT(st.min_height, 0.22);
  EXPECT_LT(st.max_tilt, 0.2);
  EXPECT_NEAR(st.mean_vx, 0.5, 0.05);
  EXPECT_NEAR(st.mean_vy, 0.0, 0.05);
}

TEST_F(SrbClosedLoop, TurnsAndSidesteps) {
  const RunStats turn = Drive(&controller_, &plant_, Trot(0.0, 0.0, 1.0), 5.0, 2.5);
  EXPECT_FALSE(turn.damped);
  EXPECT_NEAR(turn.mean_yaw_rate, 1.0, 0.1);
  EXPECT_LT(turn.max_tilt, 0.2);
  const RunStats side = Drive(&controller_, &plant_, Trot(0.0, 0.3), 5.0, 2.5);
  EXPECT_FALSE(side.damped);
  EXPECT_NEAR(side.mean_vy, 0.3, 0.05);
  EXPECT_LT(side.max_tilt, 0.2);
}

// With the balance stand-in only gaits whose support polygon (or diagonal line) stays
// under the body are stable: bound, pace, pronk and gallop need the predictive MPC, and
// a walk entered from trot footholds puts the COM on the edge of its support triangles.
TEST_F(SrbClosedLoop, GaitSequenceWithoutFalling) {
  const gait::GaitType sequence[] = {gait::GaitType::kTrot, gait::GaitType::kStand,
                                     gait::GaitType::kTrot, gait::GaitType::kStand,
                                     gait::GaitType::kWalk, gait::GaitType::kStand};
  for (gait::GaitType g : sequence) {
    LocomotionCommand cmd = Trot(g == gait::GaitType::kStand ? 0.0 : 0.3);
    cmd.gait = g;
    const RunStats st = Drive(&controller_, &plant_, cmd, 3.0, 1.0);
    EXPECT_FALSE(st.damped) << ToString(g);
    EXPECT_GT(st.min_height, 0.2) << ToString(g);
    EXPECT_LT(st.max_tilt, 0.35) << ToString(g);
    EXPECT_EQ(controller_.output().status.gait, g);
    if (g == gait::GaitType::kStand) {
      EXPECT_NEAR(st.mean_vx, 0.0, 0.02);
      EXPECT_TRUE(controller_.scheduler().AllStance());
    }
  }
}

TEST_F(SrbClosedLoop, RecoversFromLateralPush) {
  Drive(&controller_, &plant_, Trot(0.5), 3.0, 1.0);
  plant_.push_W = Eigen::Vector3d(0, 50, 0);  // 5 N·s over 0.1 s
  Drive(&controller_, &plant_, Trot(0.5), 0.1, 0.1);
  plant_.push_W.setZero();
  const RunStats st = Drive(&controller_, &plant_, Trot(0.5), 4.0, 1.5);
  EXPECT_FALSE(st.damped);
  EXPECT_GT(st.min_height, 0.2);
  EXPECT_LT(st.max_tilt, 0.3);
  EXPECT_NEAR(st.mean_vy, 0.0, 0.1);
  EXPECT_NEAR(st.mean_vx, 0.5, 0.1);
}

}  // namespace
}  // namespace quadmpc::control
