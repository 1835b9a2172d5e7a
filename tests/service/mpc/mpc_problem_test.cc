// MpcProblem validation (one message per bad field) and reference generation.
#include <algorithm>
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "service/mpc/mpc_problem.h"
#include "service/mpc/reference_trajectory.h"
#include "service/mpc/srb_dynamics.h"
#include "tests/service/mpc/test_problems.h"

namespace quadmpc::mpc {
namespace {

bool HasMessage(const std::vector<std::string>& messages, const std::string& part) {
  for (const auto& m : messages)
    if (m.find(part) != std::string::npos) return true;
  return false;
}

TEST(MpcProblemTest, ValidProblemHasNoMessages) {
  const MpcProblem p = testing::MakeProblem(testing::Gait::kTrot, 10, 1);
  EXPECT_TRUE(p.Validate().empty());
  EXPECT_EQ(CheckProblem(p), ProblemCheck::kValid);
}

struct BadField {
  const char* message;
  void (*spoil)(MpcProblem*);
  ProblemCheck check;
};

TEST(MpcProblemTest, EachBadFieldGetsItsMessage) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  (void)nan;
  const BadField cases[] = {
      {"horizon_steps must be >= 1, got 0", [](MpcProblem* p) { p->horizon_steps = 0; },
       ProblemCheck::kInvalid},
      {"dt must be > 0, got -0.1", [](MpcProblem* p) { p->dt = -0.1; }, ProblemCheck::kInvalid},
      {"dt must be finite", [](MpcProblem* p) { p->dt = std::nan(""); }, ProblemCheck::kNonFinite},
      {"x0 holds a non-finite value", [](MpcProblem* p) { p->x0[4] = INFINITY; },
       ProblemCheck::kNonFinite},
      {"x_ref has 9 rows, expected horizon_steps = 10",
       [](MpcProblem* p) { p->x_ref.conservativeResize(9, 12); }, ProblemCheck::kInvalid},
      {"x_ref holds a non-finite value", [](MpcProblem* p) { p->x_ref(3, 2) = std::nan(""); },
       ProblemCheck::kNonFinite},
      {"contact has 11 rows, expected horizon_steps = 10",
       [](MpcProblem* p) { p->contact.conservativeResize(11, 4); }, ProblemCheck::kInvalid},
      {"foot_positions has 0 rows", [](MpcProblem* p) { p->foot_positions.resize(0, 12); },
       ProblemCheck::kInvalid},
      {"foot_positions holds a non-finite value",
       [](MpcProblem* p) { p->foot_positions(0, 0) = -INFINITY; }, ProblemCheck::kNonFinite},
      {"mass must be > 0, got -2", [](MpcProblem* p) { p->mass = -2; }, ProblemCheck::kInvalid},
      {"mass must be finite", [](MpcProblem* p) { p->mass = INFINITY; }, ProblemCheck::kNonFinite},
      {"inertia must be symmetric positive definite", [](MpcProblem* p) { p->inertia(0, 0) = -1; },
       ProblemCheck::kInvalid},
      {"inertia must be symmetric positive definite",
       [](MpcProblem* p) { p->inertia(0, 1) = 0.05; }, ProblemCheck::kInvalid},
      {"inertia holds a non-finite value", [](MpcProblem* p) { p->inertia(2, 2) = std::nan(""); },
       ProblemCheck::kNonFinite},
      {"state_weight must be >= 0, got -1", [](MpcProblem* p) { p->state_weight[3] = -1; },
       ProblemCheck::kInvalid},
      {"state_weight holds a non-finite value",
       [](MpcProblem* p) { p->state_weight[3] = std::nan(""); }, ProblemCheck::kNonFinite},
      {"force_weight must be > 0, got 0", [](MpcProblem* p) { p->force_weight[1] = 0; },
       ProblemCheck::kInvalid},
      {"force_weight holds a non-finite value",
       [](MpcProblem* p) { p->force_weight[1] = INFINITY; }, ProblemCheck::kNonFinite},
      {"mu must be > 0, got 0", [](MpcProblem* p) { p->mu = 0; }, ProblemCheck::kInvalid},
      {"f_min must be > 0, got 0", [](MpcProblem* p) { p->f_min = 0; }, ProblemCheck::kInvalid},
      {"f_max must be > f_min = 1, got 0.5", [](MpcProblem* p) { p->f_max = 0.5; },
       ProblemCheck::kInvalid},
      {"f_max must be finite", [](MpcProblem* p) { p->f_max = INFINITY; },
       ProblemCheck::kNonFinite},
      {"gravity must be >= 0, got -9.81", [](MpcProblem* p) { p->gravity = -9.81; },
       ProblemCheck::kInvalid},
  };
  for (const BadField& c : cases) {
    MpcProblem p = testing::MakeProblem(testing::Gait::kTrot, 10, 1);
    c.spoil(&p);
    const auto messages = p.Validate();
    EXPECT_EQ(messages.size(), 1u) << c.message;
    EXPECT_TRUE(HasMessage(messages, c.message))
        << "expected '" << c.message << "', got '" << (messages.empty() ? "" : messages[0]) << "'";
    EXPECT_EQ(CheckProblem(p), c.check) << c.message;
  }
}

TEST(MpcProblemTest, SeveralBadFieldsGetSeveralMessages) {
  MpcProblem p = testing::MakeProblem(testing::Gait::kStand, 5);
  p.mass = 0;
  p.mu = -1;
  p.dt = 0;
  EXPECT_EQ(p.Validate().size(), 3u);
}

TEST(ReferenceTrajectoryTest, IntegratesYawAndHeadingFrameVelocity) {
  Vector12d x0 = Vector12d::Zero();
  x0 << 0.1, -0.05, 0.5, 1.0, 2.0, 0.25, 0, 0, 0, 0, 0, 0;
  const MotionCommand cmd{0.4, 0.1, 0.6, 0.3};
  const double dt = 0.02;
  TrajectoryMatrix ref;
  GenerateReference(x0, cmd, dt, 25, &ref);
  ASSERT_EQ(ref.rows(), 25);
  // Independent integration with small substeps of the exact kinematics converges to the
  // same path; here the per-step rule itself, and the closed-form yaw.
  double yaw = 0.5;
  Eigen::Vector2d xy(1.0, 2.0);
  for (int i = 0; i < 25; ++i) {
    xy += dt * Eigen::Vector2d(std::cos(yaw) * 0.4 - std::sin(yaw) * 0.1,
                               std::sin(yaw) * 0.4 + std::cos(yaw) * 0.1);
    yaw = 0.5 + 0.6 * dt * (i + 1);
    EXPECT_NEAR(ref(i, 0), 0.0, 0);
    EXPECT_NEAR(ref(i, 1), 0.0, 0);
    EXPECT_NEAR(ref(i, 2), yaw, 1e-12);
    EXPECT_NEAR(ref(i, 3), xy.x(), 1e-12);
    EXPECT_NEAR(ref(i, 4), xy.y(), 1e-12);
    EXPECT_NEAR(ref(i, 5), 0.3, 1e-15);
    EXPECT_NEAR(ref(i, 8), 0.6, 1e-15);
    // World velocity has the commanded magnitude, rotated by the step's yaw.
    EXPECT_NEAR(ref(i, 9), std::cos(yaw) * 0.4 - std::sin(yaw) * 0.1, 1e-12);
    EXPECT_NEAR(ref(i, 10), std::sin(yaw) * 0.4 + std::cos(yaw) * 0.1, 1e-12);
    EXPECT_EQ(ref(i, 11), 0.0);
  }
}

// blend_accel: the velocity starts at x0's and moves to the command by at most a·dt per
// step; the positions integrate that velocity. Hand-computed: from 2.0 m/s sideways to the
// command (0.5, 0) at a = 5 m/s², dt = 0.1 s.
TEST(ReferenceTrajectoryTest, BlendsFromTheMeasuredVelocity) {
  Vector12d x0 = Vector12d::Zero();
  x0 << 0, 0, 0, 1.0, 2.0, 0.25, 0, 0, 0, 0.5, 2.0, 0.3;
  MotionCommand cmd{0.5, 0.0, 0.0, 0.3};
  cmd.blend_accel = 5.0;
  const double dt = 0.1;
  TrajectoryMatrix ref;
  GenerateReference(x0, cmd, dt, 6, &ref);
  Eigen::Vector2d xy(1.0, 2.0);
  for (int i = 0; i < 6; ++i) {
    const double vy = std::max(2.0 - 0.5 * (i + 1), 0.0);  // |Δv| = a·dt = 0.5 per step
    xy += dt * Eigen::Vector2d(0.5, vy);
    EXPECT_NEAR(ref(i, 9), 0.5, 1e-12) << i;
    EXPECT_NEAR(ref(i, 10), vy, 1e-12) << i;
    EXPECT_NEAR(ref(i, 3), xy.x(), 1e-12) << i;
    EXPECT_NEAR(ref(i, 4), xy.y(), 1e-12) << i;
    EXPECT_EQ(ref(i, 11), 0.0);  // no vertical velocity in the reference
  }
  // At the command already: the same reference as without blending.
  x0[10] = 0.0;
  TrajectoryMatrix plain;
  cmd.blend_accel = 0.0;
  GenerateReference(x0, cmd, dt, 6, &plain);
  cmd.blend_accel = 5.0;
  GenerateReference(x0, cmd, dt, 6, &ref);
  EXPECT_TRUE(ref.isApprox(plain, 1e-12));
}

}  // namespace
}  // namespace quadmpc::mpc
