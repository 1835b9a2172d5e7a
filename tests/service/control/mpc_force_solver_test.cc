// The controller with the real ConvexMpc (skipped in builds without it) against the
// single-rigid-body stand-in plant.
#include "service/control/mpc_force_solver.h"

#include <array>
#include <cmath>
#include <cstdint>

#include <gtest/gtest.h>

#include "service/control/locomotion_controller.h"
#include "tests/service/control/plants.h"
#include "tests/support/alloc_counter.h"

namespace quadmpc::control {
namespace {

using testing::A1;
using testing::SrbPlant;

constexpr double kTick = 0.002;

// 2 s of stand commands from the plant's standing start: stand-up done, in locomotion.
void StandUp(LocomotionController* c, SrbPlant* plant) {
  LocomotionCommand stand;
  stand.mode = RequestedMode::kStand;
  for (int k = 0; k < 1000; ++k) plant->Apply(c->Step(plant->state(), stand), kTick);
}

TEST(MpcForceSolver, RefusesSettingsTheMpcRejects) {
  EXPECT_NE(MakeMpcForceSolver(ControllerSettings{}.mpc), nullptr);
  MpcSettings bad = ControllerSettings{}.mpc;
  bad.solver = "riccati_ipm";  // does not suit the condensed formulation
  EXPECT_THROW(MakeMpcForceSolver(bad), std::invalid_argument);
}

TEST(MpcForceSolver, TrotsForwardOnTheSrbPlant) {
  const ControllerSettings settings = testing::SrbPlantSettings();
  LocomotionController c(A1(), settings, MakeMpcForceSolver(settings.mpc));
  SrbPlant plant;
  StandUp(&c, &plant);
  LocomotionCommand cmd;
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
    if (k >= 1500) {
      vx += plant.state().v_WB_W.x();
      ++n;
    }
  }
  EXPECT_NEAR(vx / n, 0.5, 0.05);
  EXPECT_LT(max_tilt, 0.2);
  EXPECT_GT(min_z, 0.22);
  EXPECT_EQ(c.output().status.fallback_ticks, 0);
  EXPECT_TRUE(IsUsable(c.output().status.mpc_status)) << ToString(c.output().status.mpc_status);
}

// A touchdown or liftoff re-plans on that very tick (synchronous MPC): the plan in force
// is never older than the stance set, and no stance leg goes a tick without force —
// before, a foot that landed between MPC ticks got zero force until the next one.
TEST(MpcForceSolver, TouchdownAndLiftoffReplanAtOnce) {
  const ControllerSettings settings = testing::SrbPlantSettings();
  LocomotionController c(A1(), settings, MakeMpcForceSolver(settings.mpc));
  SrbPlant plant;
  StandUp(&c, &plant);
  LocomotionCommand cmd;
  ASSERT_EQ(c.mode(), ControllerMode::kLocomotion);
  cmd.mode = RequestedMode::kLocomotion;
  cmd.gait = gait::GaitType::kTrot;
  cmd.vx = 0.3;
  std::array<bool, 4> previous = c.output().stance;
  int changes = 0, stance_ticks = 0;
  const std::int64_t events_before = c.output().status.event_replans;
  for (int k = 0; k < 1500; ++k) {
    const ControllerOutput& out = c.Step(plant.state(), cmd);
    ASSERT_NE(out.status.mode, ControllerMode::kDamp) << k;
    if (out.stance != previous) {
      ++changes;
      EXPECT_NEAR(out.status.plan_age_s, 0.0, 1e-12)
          << "tick " << k << ": the stance set changed, no new plan";
    }
    EXPECT_LE(out.status.plan_age_s, settings.mpc.dt + 1e-9) << k;
    for (int i = 0; i < 4; ++i) {
      if (!out.stance[i]) continue;
      ++stance_ticks;
      EXPECT_GE(out.foot_force_W[i].z(), settings.mpc.f_min - 1e-6) << "tick " << k << " leg " << i;
    }
    previous = out.stance;
    plant.Apply(out, kTick);
  }
  EXPECT_GT(changes, 10);  // 3 s of trot at 0.36 s per cycle: about 16 switches
  EXPECT_GE(c.output().status.event_replans - events_before, changes);
  EXPECT_GT(stance_ticks, 1500);
}

// Integral action on the velocity: against a constant drag the rigid-body MPC alone
// settles below the command; with the integral it reaches it. The correction stays inside
// its bound.
TEST(MpcForceSolver, VelocityIntegralRemovesTheLagUnderDrag) {
  auto mean_vx = [](double gain) {
    ControllerSettings settings = testing::SrbPlantSettings();
    settings.mpc.velocity_integral_gain = gain;
    LocomotionController c(A1(), settings, MakeMpcForceSolver(settings.mpc));
    SrbPlant plant;
    StandUp(&c, &plant);
    LocomotionCommand cmd;
    cmd.mode = RequestedMode::kLocomotion;
    cmd.gait = gait::GaitType::kTrot;
    cmd.vx = 0.5;
    plant.push_W = Eigen::Vector3d(-15.0, 0.0, 0.0);  // drag, N
    double sum = 0.0;
    int n = 0;
    for (int k = 0; k < 4000; ++k) {
      plant.Apply(c.Step(plant.state(), cmd), kTick);
      if (k >= 2500) {
        sum += plant.state().v_WB_W.x();
        ++n;
      }
    }
    const double bound = settings.limits.vx_max;
    EXPECT_LE(std::abs(c.last_problem().x_ref(0, 9)), bound + 1e-9);
    return sum / n;
  };
  const double without = mean_vx(0.0);
  const double with = mean_vx(1.0);
  EXPECT_LT(without, 0.45)
      << "the drag should make the plain MPC lag (else this test proves nothing)";
  EXPECT_NEAR(with, 0.5, 0.02);
}

}  // namespace
}  // namespace quadmpc::control

namespace quadmpc::control {
namespace {

TEST(MpcForceSolver, GaitSequenceOnTheSrbPlant) {
  const ControllerSettings settings = testing::SrbPlantSettings();
  LocomotionController c(A1(), settings, MakeMpcForceSolver(settings.mpc));
  SrbPlant plant;
  StandUp(&c, &plant);
  LocomotionCommand cmd;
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
