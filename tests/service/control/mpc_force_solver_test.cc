// The controller with the real ConvexMpc (skipped in builds without it) against the
// single-rigid-body stand-in plant.
#include "service/control/mpc_force_solver.h"

#include <cmath>

#include <gtest/gtest.h>

#include "service/control/locomotion_controller.h"
#include "tests/service/control/plants.h"
#include "tests/support/alloc_counter.h"

namespace quadmpc::control {
namespace {

using testing::A1;
using testing::SrbPlant;

constexpr double kTick = 0.002;

TEST(MpcForceSolver, ReportsAvailability) {
  if (HasConvexMpc()) {
    EXPECT_NE(MakeMpcForceSolver(ControllerSettings{}.mpc), nullptr);
  } else {
    EXPECT_THROW(MakeMpcForceSolver(ControllerSettings{}.mpc), std::runtime_error);
  }
}

TEST(MpcForceSolver, TrotsForwardOnTheSrbPlant) {
  if (!HasConvexMpc()) GTEST_SKIP() << "no ConvexMpc in this build";
  const ControllerSettings settings = testing::SrbPlantSettings();
  LocomotionController c(A1(), settings, MakeMpcForceSolver(settings.mpc));
  SrbPlant plant;
  LocomotionCommand cmd;
  cmd.mode = RequestedMode::kStand;
  for (int k = 0; k < 1000; ++k) plant.Apply(c.Step(plant.state(), cmd), kTick);
  ASSERT_EQ(c.mode(), ControllerMode::kLocomotion);
  cmd.mode = RequestedMode::kLocomotion;
  cmd.gait = gait::GaitType::kTrot;
  cmd.vx = 0.5;
  double vx = 0.0, max_tilt = 0.0, min_z = 1.0;
  int n = 0;
  for (int k = 0; k < 3000; ++k) {
    const auto& out = c.Step(plant.state(), cmd);
    ASSERT_NE(out.status.mode, ControllerMode::kDamp) << k;
    plant.Apply(out, kTick);
    max_tilt = std::max({max_tilt, std::abs(plant.roll()), std::abs(plant.pitch())});
    min_z = std::min(min_z, plant.state().p_WB.z());
    if (k >= 1500) { vx += plant.state().v_WB_W.x(); ++n; }
  }
  EXPECT_NEAR(vx / n, 0.5, 0.05);
  EXPECT_LT(max_tilt, 0.2);
  EXPECT_GT(min_z, 0.22);
  EXPECT_EQ(c.output().status.fallback_ticks, 0);
  EXPECT_TRUE(IsUsable(c.output().status.mpc_status)) << ToString(c.output().status.mpc_status);
}

}  // namespace
}  // namespace quadmpc::control

namespace quadmpc::control {
namespace {

TEST(MpcForceSolver, GaitSequenceOnTheSrbPlant) {
  if (!HasConvexMpc()) GTEST_SKIP() << "no ConvexMpc in this build";
  const ControllerSettings settings = testing::SrbPlantSettings();
  LocomotionController c(A1(), settings, MakeMpcForceSolver(settings.mpc));
  SrbPlant plant;
  LocomotionCommand cmd;
  cmd.mode = RequestedMode::kStand;
  for (int k = 0; k < 1000; ++k) plant.Apply(c.Step(plant.state(), cmd), kTick);
  cmd.mode = RequestedMode::kLocomotion;
  cmd.vx = 0.3;
  for (gait::GaitType g : {gait::GaitType::kTrot, gait::GaitType::kBound, gait::GaitType::kPace,
                           gait::GaitType::kTrot, gait::GaitType::kStand}) {
    cmd.gait = g;
    double max_tilt = 0.0;
    for (int k = 0; k < 1500; ++k) {
      const auto& out = c.Step(plant.state(), cmd);
      ASSERT_NE(out.status.mode, ControllerMode::kDamp) << ToString(g) << " " << k;
      plant.Apply(out, kTick);
      max_tilt = std::max({max_tilt, std::abs(plant.roll()), std::abs(plant.pitch())});
    }
    EXPECT_EQ(c.output().status.gait, g);
    EXPECT_LT(max_tilt, 0.35) << ToString(g);
    EXPECT_GT(plant.state().p_WB.z(), 0.2) << ToString(g);
  }
}

}  // namespace
}  // namespace quadmpc::control
