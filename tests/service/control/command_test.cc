#include "service/control/command.h"

#include <cmath>

#include <gtest/gtest.h>

namespace quadmpc::control {
namespace {

TEST(ClampCommand, WithinLimitsUnchanged) {
  ControllerSettings s;
  LocomotionCommand in;
  in.mode = RequestedMode::kLocomotion;
  in.vx = 1.9;
  in.vy = -0.7;
  in.yaw_rate = 2.4;
  in.height = 0.2;
  in.step_height = 0.1;
  in.period = 0.4;
  LocomotionCommand out;
  EXPECT_EQ(ClampCommand(in, s, &out), 0u);
  EXPECT_EQ(out.vx, 1.9);
  EXPECT_EQ(out.vy, -0.7);
  EXPECT_EQ(out.yaw_rate, 2.4);
  EXPECT_EQ(out.height, 0.2);
  EXPECT_EQ(out.step_height, 0.1);
  EXPECT_EQ(out.period, 0.4);
}

TEST(ClampCommand, BeyondLimitsClampedAndReported) {
  ControllerSettings s;
  LocomotionCommand in;
  in.vx = -3.0;
  in.vy = 1.0;
  in.yaw_rate = 9.0;
  in.height = 0.5;
  in.step_height = 0.4;
  in.period = 0.05;
  LocomotionCommand out;
  const std::uint32_t f = ClampCommand(in, s, &out);
  EXPECT_EQ(f,
            kClampVx | kClampVy | kClampYawRate | kClampHeight | kClampStepHeight | kClampPeriod);
  EXPECT_EQ(out.vx, -2.0);
  EXPECT_EQ(out.vy, 0.8);
  EXPECT_EQ(out.yaw_rate, 2.5);
  EXPECT_EQ(out.height, 0.32);
  EXPECT_EQ(out.step_height, 0.15);
  EXPECT_EQ(out.period, 0.2);
}

TEST(ClampCommand, DefaultsAndNonFinite) {
  ControllerSettings s;
  LocomotionCommand in;
  in.gait = gait::GaitType::kBound;
  in.step_height = 0.0;  // default
  in.period = 0.0;       // default for bound
  LocomotionCommand out;
  EXPECT_EQ(ClampCommand(in, s, &out), 0u);
  EXPECT_EQ(out.step_height, s.gait.step_height);
  EXPECT_EQ(out.period, s.gait.period[static_cast<int>(gait::GaitType::kBound)]);
  in.vx = std::nan("");
  in.height = INFINITY;
  EXPECT_EQ(ClampCommand(in, s, &out), static_cast<std::uint32_t>(kClampNonFinite));
  EXPECT_EQ(out.vx, 0.0);
  EXPECT_EQ(out.height, s.posture.stand_height);
}

}  // namespace
}  // namespace quadmpc::control
