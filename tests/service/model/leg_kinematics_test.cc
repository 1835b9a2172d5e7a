// Leg kinematics against the URDF frame chain, finite differences and FK round trips.
#include <cmath>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "service/model/leg_kinematics.h"
#include "tests/service/model/urdf_reference.h"
#include "tests/support/alloc_counter.h"

namespace quadmpc::model {
namespace {

using testing::SourcePath;
using testing::UrdfReference;

struct Robot {
  const char* file;
  const char* body_link;
};
const Robot kRobots[] = {{"models/a1.urdf", "trunk"},
                         {"tests/data/model/a1_upstream_style.urdf", "trunk"},
                         {"tests/data/model/a1_offset_root.urdf", "trunk"},
                         {"tests/data/model/testdog.urdf", "base"}};

// Uniform sample in the joint limits (widened by `margin` rad on each side).
LegJointVector SampleLeg(const RobotDescription& d, int leg, std::mt19937& rng,
                         double margin = 0.0) {
  LegJointVector q;
  for (int role = 0; role < kJointsPerLeg; ++role) {
    const auto& lim = d.leg(leg).joints[role].limits;
    std::uniform_real_distribution<double> u(lim.lower - margin, lim.upper + margin);
    q(role) = u(rng);
  }
  return q;
}

TEST(LegKinematics, ZeroPoseOfA1) {
  const RobotDescription d = RobotDescription::FromUrdfFile(SourcePath("models/a1.urdf"));
  for (int leg = 0; leg < kNumLegs; ++leg) {
    const Eigen::Vector3d p = FootPositionInBody(d, leg, LegJointVector::Zero());
    const Eigen::Vector3d expected(FrontSign(leg) * 0.1805, LeftSign(leg) * (0.047 + 0.0838), -0.4);
    EXPECT_TRUE(p.isApprox(expected, 1e-12)) << kLegNames[leg] << ": " << p.transpose();
  }
  // Positive thigh rotation about +y turns the straight leg's -z toward -x: the foot
  // swings backward (so the standing pose has thigh > 0, calf < 0).
  const Eigen::Vector3d p = FootPositionInBody(d, kFR, LegJointVector(0.0, M_PI / 2, 0.0));
  EXPECT_NEAR(p.x(), 0.1805 - 0.4, 1e-12);
  EXPECT_NEAR(p.z(), 0.0, 1e-12);
}

// Analytic FK and the general chain both equal the pose walked through the URDF tree.
TEST(LegKinematics, ForwardKinematicsMatchesUrdfFrameChain) {
  std::mt19937 rng(1);
  for (const Robot& robot : kRobots) {
    const RobotDescription d = RobotDescription::FromUrdfFile(SourcePath(robot.file));
    const UrdfReference ref(SourcePath(robot.file), robot.body_link);
    for (int sample = 0; sample < 200; ++sample) {
      JointVector q;
      for (int leg = 0; leg < kNumLegs; ++leg) {
        q.segment<3>(3 * leg) = SampleLeg(d, leg, rng, /*margin=*/0.5);
      }
      for (int leg = 0; leg < kNumLegs; ++leg) {
        const Eigen::Vector3d expected = ref.SphereCentreInBody(d.leg(leg).foot_link, q);
        const Eigen::Vector3d analytic = FootPositionInBody(d, leg, LegJoints(q, leg));
        const LegChainPoses chain = EvaluateLegChain(d, leg, LegJoints(q, leg));
        EXPECT_LT((analytic - expected).norm(), 1e-12) << robot.file << " " << kLegNames[leg];
        EXPECT_LT((chain.p_BF - expected).norm(), 1e-12) << robot.file << " " << kLegNames[leg];
        for (int role = 0; role < kJointsPerLeg; ++role) {
          const testing::Pose link = ref.LinkPoseInBody(d.leg(leg).joints[role].child_link, q);
          EXPECT_LT((chain.R_BL[role] - link.R).norm(), 1e-12);
          EXPECT_LT((chain.p_BL[role] - link.p).norm(), 1e-12);
        }
      }
    }
  }
}

TEST(LegKinematics, JacobianMatchesFiniteDifferences) {
  std::mt19937 rng(2);
  const double h = 1e-6;
  for (const Robot& robot : kRobots) {
    const RobotDescription d = RobotDescription::FromUrdfFile(SourcePath(robot.file));
    for (int sample = 0; sample < 100; ++sample) {
      for (int leg = 0; leg < kNumLegs; ++leg) {
        const LegJointVector q = SampleLeg(d, leg, rng, 0.3);
        Eigen::Matrix3d J_fd;
        for (int j = 0; j < 3; ++j) {
          LegJointVector qp = q, qm = q;
          qp(j) += h;
          qm(j) -= h;
          J_fd.col(j) = (FootPositionInBody(d, leg, qp) - FootPositionInBody(d, leg, qm)) / (2 * h);
        }
        const Eigen::Matrix3d J = FootJacobianInBody(d, leg, q);
        EXPECT_LT((J - J_fd).cwiseAbs().maxCoeff(), 1e-6) << robot.file << " " << kLegNames[leg];
        // The general chain's geometric Jacobian agrees to rounding.
        EXPECT_LT((J - EvaluateLegChain(d, leg, q).J_B).cwiseAbs().maxCoeff(), 1e-12);
        Eigen::Vector3d p;
        Eigen::Matrix3d J2;
        FootPositionAndJacobianInBody(d, leg, q, &p, &J2);
        EXPECT_EQ(p, FootPositionInBody(d, leg, q));
        EXPECT_EQ(J2, J);
      }
    }
  }
}

// The holding torque is the gradient of the potential energy V = -M g . com(q), with the
// whole-robot COM summed straight from the URDF (independent of the loader's lumping and
// of the chain code), by central differences, for gravity in arbitrary trunk directions.
TEST(LegKinematics, GravityTorqueIsTheGradientOfThePotentialEnergy) {
  std::mt19937 rng(7);
  std::normal_distribution<double> n(0.0, 1.0);
  const double h = 1e-6;
  for (const Robot& robot : kRobots) {
    const RobotDescription d = RobotDescription::FromUrdfFile(SourcePath(robot.file));
    const UrdfReference ref(SourcePath(robot.file), robot.body_link);
    const double mass = ref.TotalMass();
    for (int sample = 0; sample < 20; ++sample) {
      JointVector q;
      for (int leg = 0; leg < kNumLegs; ++leg) q.segment<3>(3 * leg) = SampleLeg(d, leg, rng);
      const Eigen::Vector3d g_B = 9.81 * Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized();
      auto potential = [&](const JointVector& qq) {
        Eigen::Vector3d com;
        Eigen::Matrix3d inertia;
        ref.CompositeInertia(qq, &com, &inertia);
        return -mass * g_B.dot(com);
      };
      for (int leg = 0; leg < kNumLegs; ++leg) {
        const LegJointVector tau = LegGravityTorque(d, leg, q.segment<3>(3 * leg), g_B);
        for (int role = 0; role < kJointsPerLeg; ++role) {
          JointVector qp = q, qm = q;
          qp(3 * leg + role) += h;
          qm(3 * leg + role) -= h;
          const double fd = (potential(qp) - potential(qm)) / (2 * h);
          EXPECT_NEAR(tau(role), fd, 1e-6)
              << robot.file << " " << kLegNames[leg] << " role " << role;
        }
      }
    }
  }
  // A1 standing pose, gravity straight down: the thigh holds the leg's weight forward of it.
  const RobotDescription a1 = RobotDescription::FromUrdfFile(SourcePath("models/a1.urdf"));
  const LegJointVector tau =
      LegGravityTorque(a1, kFR, LegJointVector(0.0, 0.8, -1.6), Eigen::Vector3d(0, 0, -9.81));
  EXPECT_GT(std::abs(tau(1)) + std::abs(tau(2)), 0.05);
}

TEST(LegKinematics, GravityTorqueDoesNotAllocate) {
  const RobotDescription d = RobotDescription::FromUrdfFile(SourcePath("models/a1.urdf"));
  const LegJointVector q(0.1, 0.8, -1.6);
  LegJointVector tau = LegGravityTorque(d, kRL, q, Eigen::Vector3d(0, 0, -9.81));
  quadmpc::testing::AllocationCounter counter;
  for (int i = 0; i < 10; ++i) tau += LegGravityTorque(d, kRL, q, Eigen::Vector3d(0, 0, -9.81));
  EXPECT_EQ(counter.count(), 0);
  EXPECT_TRUE(tau.allFinite());
}

// IK(FK(q)) reproduces the foot position over the joint range, and q itself when seeded
// near it.
TEST(LegKinematics, InverseKinematicsRoundTripsAcrossTheJointRange) {
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, 0.05);
  for (const Robot& robot : kRobots) {
    const RobotDescription d = RobotDescription::FromUrdfFile(SourcePath(robot.file));
    int ok = 0, same = 0;
    for (int sample = 0; sample < 2000; ++sample) {
      for (int leg = 0; leg < kNumLegs; ++leg) {
        const LegJointVector q = SampleLeg(d, leg, rng);
        const Eigen::Vector3d p = FootPositionInBody(d, leg, q);
        // Seeded near the true solution: that solution comes back.
        const LegJointVector seed = q + LegJointVector(noise(rng), noise(rng), noise(rng));
        LegJointVector q_out;
        const IkStatus status = InverseKinematics(d, leg, p, seed, &q_out);
        ASSERT_EQ(status, IkStatus::kOk) << robot.file << " " << kLegNames[leg] << " q "
                                         << q.transpose() << " got " << q_out.transpose();
        EXPECT_LT((FootPositionInBody(d, leg, q_out) - p).norm(), 1e-9);
        // Near the hip axis two in-limit solutions can exist: the one nearest the seed
        // comes back, so it is never farther from the seed than q.
        EXPECT_LE((q_out - seed).norm(), (q - seed).norm() + 1e-9)
            << robot.file << " " << kLegNames[leg] << " q " << q.transpose() << " got "
            << q_out.transpose();
        if ((q_out - q).cwiseAbs().maxCoeff() < 1e-6) ++same;
        // Seeded at a fixed pose: some in-limit solution reaching p.
        LegJointVector q_far;
        const IkStatus status_far = InverseKinematics(
            d, leg, p, 0.5 * (LegJoints(d.lower_limits(), leg) + LegJoints(d.upper_limits(), leg)),
            &q_far);
        ASSERT_EQ(status_far, IkStatus::kOk);
        EXPECT_LT((FootPositionInBody(d, leg, q_far) - p).norm(), 1e-9);
        for (int role = 0; role < 3; ++role) {
          EXPECT_GE(q_far(role), d.leg(leg).joints[role].limits.lower);
          EXPECT_LE(q_far(role), d.leg(leg).joints[role].limits.upper);
        }
        ++ok;
      }
    }
    EXPECT_EQ(ok, 8000);
    EXPECT_GT(same, 7600) << "q itself should come back for almost every sample";
  }
}

// Beyond full extension, straight below the hip: the answer is the reachable point
// nearest the target (checked against a brute-force grid over the in-limit joint space).
TEST(LegKinematics, OutOfReachGivesNearestReachableWithinLimits) {
  const RobotDescription d = RobotDescription::FromUrdfFile(SourcePath("models/a1.urdf"));
  for (int leg = 0; leg < kNumLegs; ++leg) {
    const LegDescription& l = d.leg(leg);
    for (const Eigen::Vector3d& offset :
         {Eigen::Vector3d(0.0, 0.0, -1.0), Eigen::Vector3d(0.3, 0.0, -0.5),
          Eigen::Vector3d(-0.6, 0.0, 0.1)}) {
      const Eigen::Vector3d target = l.p_BH + Eigen::Vector3d(0, l.hip_offset(), 0) + offset;
      LegJointVector q_out;
      const IkStatus status =
          InverseKinematics(d, leg, target, LegJointVector(0.0, 0.8, -1.6), &q_out);
      EXPECT_EQ(status, IkStatus::kOutOfReach) << ToString(status);
      for (int role = 0; role < 3; ++role) {
        EXPECT_GE(q_out(role), l.joints[role].limits.lower);
        EXPECT_LE(q_out(role), l.joints[role].limits.upper);
      }
      const double distance = (FootPositionInBody(d, leg, q_out) - target).norm();
      double best = 1e9;
      const int n = 400;
      for (int i = 0; i <= n; ++i) {
        for (int k = 0; k <= n; ++k) {
          const auto& t = l.joints[kThigh].limits;
          const auto& c = l.joints[kCalf].limits;
          const LegJointVector q(0.0, t.lower + (t.upper - t.lower) * i / n,
                                 c.lower + (c.upper - c.lower) * k / n);
          best = std::min(best, (FootPositionInBody(d, leg, q) - target).norm());
        }
      }
      EXPECT_LE(distance, best + 1e-9) << kLegNames[leg] << " offset " << offset.transpose();
    }
  }
}

// Targets on or inside the cylinder the hip offset sweeps around the hip axis cannot be
// reached; the answer is still finite and inside the limits.
TEST(LegKinematics, TargetOnTheHipAxisIsOutOfReach) {
  const RobotDescription d = RobotDescription::FromUrdfFile(SourcePath("models/a1.urdf"));
  for (int leg = 0; leg < kNumLegs; ++leg) {
    const Eigen::Vector3d p_BH = d.leg(leg).p_BH;
    for (const Eigen::Vector3d& target :
         {p_BH, Eigen::Vector3d(p_BH + Eigen::Vector3d(-0.05, 0.0, -0.02)),
          Eigen::Vector3d(p_BH + Eigen::Vector3d(0.0, 0.5 * d.leg(leg).hip_offset(), -0.03))}) {
      LegJointVector q_out;
      const IkStatus status =
          InverseKinematics(d, leg, target, LegJointVector(0.0, 0.8, -1.6), &q_out);
      EXPECT_EQ(status, IkStatus::kOutOfReach) << ToString(status);
      EXPECT_TRUE(q_out.allFinite());
      for (int role = 0; role < 3; ++role) {
        EXPECT_GE(q_out(role), d.leg(leg).joints[role].limits.lower);
        EXPECT_LE(q_out(role), d.leg(leg).joints[role].limits.upper);
      }
    }
  }
}

TEST(LegKinematics, AllFeetAtOnce) {
  const RobotDescription d = RobotDescription::FromUrdfFile(SourcePath("models/a1.urdf"));
  JointVector q;
  for (int j = 0; j < kNumJoints; ++j) q(j) = 0.1 * j - 0.5;
  const FootPositions p = FootPositionsInBody(d, q);
  for (int leg = 0; leg < kNumLegs; ++leg) {
    EXPECT_EQ(p.col(leg), FootPositionInBody(d, leg, q.segment<3>(3 * leg)));
  }
}

TEST(LegKinematics, JointLimitStatusWhenOnlyOutOfLimitSolutionsExist) {
  const RobotDescription d = RobotDescription::FromUrdfFile(SourcePath("models/a1.urdf"));
  // Calf folded beyond its limit (both knee branches violate), hip beyond its limit.
  for (const LegJointVector& q_bad :
       {LegJointVector(0.0, 0.3, -2.95), LegJointVector(1.2, 0.8, -1.6)}) {
    for (int leg = 0; leg < kNumLegs; ++leg) {
      const Eigen::Vector3d target = FootPositionInBody(d, leg, q_bad);
      LegJointVector q_out;
      const IkStatus status = InverseKinematics(d, leg, target, q_bad, &q_out);
      EXPECT_EQ(status, IkStatus::kJointLimit) << ToString(status) << " " << q_bad.transpose();
      for (int role = 0; role < 3; ++role) {
        EXPECT_GE(q_out(role), d.leg(leg).joints[role].limits.lower);
        EXPECT_LE(q_out(role), d.leg(leg).joints[role].limits.upper);
      }
      EXPECT_TRUE(q_out.allFinite());
    }
  }
}

TEST(LegKinematics, NonFiniteInputIsAStatusNotNaN) {
  const RobotDescription d = RobotDescription::FromUrdfFile(SourcePath("models/a1.urdf"));
  LegJointVector q_out;
  EXPECT_EQ(InverseKinematics(d, kFR, Eigen::Vector3d(NAN, 0, -0.3), LegJointVector(0, 0.8, -1.6),
                              &q_out),
            IkStatus::kNonFiniteInput);
  EXPECT_TRUE(q_out.allFinite());
  EXPECT_TRUE(q_out.isApprox(LegJointVector(0, 0.8, -1.6)));
  EXPECT_EQ(InverseKinematics(d, kFR, Eigen::Vector3d(0.18, -0.13, -0.3),
                              LegJointVector(0, INFINITY, -1.6), &q_out),
            IkStatus::kNonFiniteInput);
  EXPECT_TRUE(q_out.allFinite());
  EXPECT_STREQ(ToString(IkStatus::kOk), "ok");
  EXPECT_STREQ(ToString(IkStatus::kOutOfReach), "out of reach");
  EXPECT_STREQ(ToString(IkStatus::kJointLimit), "joint limit");
  EXPECT_STREQ(ToString(IkStatus::kNonFiniteInput), "non-finite input");
}

TEST(LegKinematics, HotCallsDoNotAllocate) {
  const RobotDescription d = RobotDescription::FromUrdfFile(SourcePath("models/a1.urdf"));
  const LegJointVector q(0.1, 0.8, -1.6);
  Eigen::Vector3d sink = Eigen::Vector3d::Zero();
  LegJointVector q_out;
  // Warm up, then count.
  sink += FootPositionInBody(d, kFL, q);
  quadmpc::testing::AllocationCounter counter;
  for (int leg = 0; leg < kNumLegs; ++leg) {
    sink += FootPositionInBody(d, leg, q);
    sink += FootJacobianInBody(d, leg, q).col(1);
    sink += EvaluateLegChain(d, leg, q).p_BF;
    const IkStatus status = InverseKinematics(
        d, leg, sink * 0.0 + d.leg(leg).p_BH + Eigen::Vector3d(0, 0, -0.3), q, &q_out);
    EXPECT_NE(status, IkStatus::kNonFiniteInput);
  }
  // The repair path (out of reach, joint limit) and the all-feet call.
  const IkStatus far = InverseKinematics(d, kRR, Eigen::Vector3d(0, 0, -2.0), q, &q_out);
  EXPECT_EQ(far, IkStatus::kOutOfReach);
  const IkStatus bent = InverseKinematics(
      d, kRR, FootPositionInBody(d, kRR, LegJointVector(0.0, 0.3, -2.95)), q, &q_out);
  EXPECT_EQ(bent, IkStatus::kJointLimit);
  sink += FootPositionsInBody(d, JointVector::Constant(0.3)).col(2);
  EXPECT_EQ(counter.count(), 0);
  EXPECT_TRUE(sink.allFinite());
}

}  // namespace
}  // namespace quadmpc::model
