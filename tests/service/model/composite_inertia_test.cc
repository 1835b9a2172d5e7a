// Composite rigid body against an independent per-link summation and the A1 reference.
#include <cmath>
#include <random>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include "service/model/composite_inertia.h"
#include "tests/service/model/urdf_reference.h"
#include "tests/support/alloc_counter.h"

namespace quadmpc::model {
namespace {

using testing::SourcePath;
using testing::UrdfReference;

JointVector StandPose() {
  JointVector q;
  for (int leg = 0; leg < kNumLegs; ++leg) q.segment<3>(3 * leg) << 0.0, 0.8, -1.6;
  return q;
}

TEST(CompositeInertia, MatchesIndependentPerLinkSummation) {
  struct Robot {
    const char* file;
    const char* body;
  };
  std::mt19937 rng(4);
  for (const Robot& robot :
       {Robot{"models/a1.urdf", "trunk"}, Robot{"tests/data/model/a1_upstream_style.urdf", "trunk"},
        Robot{"tests/data/model/a1_offset_root.urdf", "trunk"},
        Robot{"tests/data/model/testdog.urdf", "base"}}) {
    const RobotDescription d = RobotDescription::FromUrdfFile(SourcePath(robot.file));
    const UrdfReference ref(SourcePath(robot.file), robot.body);
    for (int sample = 0; sample < 50; ++sample) {
      JointVector q = StandPose();
      if (sample > 0) {
        for (int j = 0; j < kNumJoints; ++j) {
          std::uniform_real_distribution<double> u(d.lower_limits()(j), d.upper_limits()(j));
          q(j) = u(rng);
        }
      }
      const CompositeInertia c = CompositeRigidBody(d, q);
      Eigen::Vector3d com;
      Eigen::Matrix3d I;
      ref.CompositeInertia(q, &com, &I);
      EXPECT_NEAR(c.mass, ref.TotalMass(), 1e-12) << robot.file;
      EXPECT_NEAR(c.mass, d.total_mass(), 1e-12);
      EXPECT_LT((c.p_BCom - com).norm(), 1e-12) << robot.file;
      EXPECT_LT((c.I_Com_B - I).cwiseAbs().maxCoeff(), 1e-12) << robot.file << "\n"
                                                              << c.I_Com_B << "\n"
                                                              << I;
    }
  }
}

TEST(CompositeInertia, A1StandingNearReferenceValues) {
  const RobotDescription d = RobotDescription::FromUrdfFile(SourcePath("models/a1.urdf"));
  const CompositeInertia c = CompositeRigidBody(d, StandPose());
  EXPECT_NEAR(c.mass, 13.74, 1e-9);
  // Reference (../shared/reference/a1.md): ~diag(0.152, 0.369, 0.388), COM ~(-0.009, 0.002, -0.020).
  EXPECT_NEAR(c.I_Com_B(0, 0), 0.152, 0.002);
  EXPECT_NEAR(c.I_Com_B(1, 1), 0.369, 0.002);
  EXPECT_NEAR(c.I_Com_B(2, 2), 0.388, 0.002);
  // Nearly left/right symmetric: xy and yz products small; xz (front/rear asymmetry of
  // the legs' COMs) small against the diagonal. Exact values: the summation test above.
  EXPECT_LT(std::abs(c.I_Com_B(0, 1)), 1e-3);
  EXPECT_LT(std::abs(c.I_Com_B(1, 2)), 1e-3);
  EXPECT_LT(std::abs(c.I_Com_B(0, 2)), 0.02);
  EXPECT_NEAR(c.p_BCom.x(), -0.009, 0.002);
  EXPECT_NEAR(c.p_BCom.y(), 0.002, 0.002);
  EXPECT_NEAR(c.p_BCom.z(), -0.020, 0.002);
  // Symmetric and a valid inertia: positive eigenvalues obeying the triangle inequality.
  EXPECT_LT((c.I_Com_B - c.I_Com_B.transpose()).norm(), 1e-15);
  const Eigen::Vector3d ev =
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(c.I_Com_B).eigenvalues();
  EXPECT_GT(ev.minCoeff(), 0.0);
  EXPECT_GE(ev(0) + ev(1), ev(2));
  // The trunk alone is far too small for the single-rigid-body model (the known pitfall).
  EXPECT_GT(c.I_Com_B(0, 0) / d.trunk_inertia().I_Com_L(0, 0), 5.0);
}

TEST(CompositeInertia, DoesNotAllocate) {
  const RobotDescription d = RobotDescription::FromUrdfFile(SourcePath("models/a1.urdf"));
  const JointVector q = StandPose();
  double sink = CompositeRigidBody(d, q).mass;
  quadmpc::testing::AllocationCounter counter;
  sink += CompositeRigidBody(d, q).I_Com_B(0, 0);
  EXPECT_EQ(counter.count(), 0);
  EXPECT_GT(sink, 0.0);
}

}  // namespace
}  // namespace quadmpc::model
