// Loader: names, numbers and limits from the URDF; other URDF styles and robots; errors.
#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "service/model/leg_index.h"
#include "service/model/robot_description.h"
#include "tests/service/model/urdf_reference.h"

namespace quadmpc::model {
namespace {

using testing::SourcePath;

const RobotDescription& A1() {
  static const RobotDescription desc = RobotDescription::FromUrdfFile(SourcePath("models/a1.urdf"));
  return desc;
}

TEST(LegIndex, OrderAndNames) {
  EXPECT_EQ(kNumLegs, 4);
  EXPECT_STREQ(kLegNames[kFR], "FR");
  EXPECT_STREQ(kLegNames[kFL], "FL");
  EXPECT_STREQ(kLegNames[kRR], "RR");
  EXPECT_STREQ(kLegNames[kRL], "RL");
  for (int leg = 0; leg < kNumLegs; ++leg) {
    for (int role = 0; role < kJointsPerLeg; ++role) {
      const int j = JointIndex(leg, role);
      EXPECT_EQ(j, 3 * leg + role);
      EXPECT_EQ(LegOfJoint(j), leg);
      EXPECT_EQ(RoleOfJoint(j), role);
      EXPECT_EQ(std::string(kJointNames[j]),
                std::string(kLegNames[leg]) + "_" + kJointRoleNames[role] + "_joint");
    }
  }
  EXPECT_EQ(FrontSign(kFL), 1.0);
  EXPECT_EQ(FrontSign(kRR), -1.0);
  EXPECT_EQ(LeftSign(kFL), 1.0);
  EXPECT_EQ(LeftSign(kRR), -1.0);
}

TEST(UrdfLoader, A1NamesMappedByNameNotUrdfOrder) {
  const RobotDescription& d = A1();
  EXPECT_EQ(d.robot_name(), "a1");
  EXPECT_EQ(d.trunk_link(), "trunk");
  for (int j = 0; j < kNumJoints; ++j) EXPECT_EQ(d.joint(j).name, kJointNames[j]);
  for (int leg = 0; leg < kNumLegs; ++leg) {
    const LegDescription& l = d.leg(leg);
    EXPECT_EQ(l.joints[kHip].child_link, std::string(kLegNames[leg]) + "_hip");
    EXPECT_EQ(l.joints[kCalf].child_link, std::string(kLegNames[leg]) + "_calf");
    EXPECT_EQ(l.foot_link, kFootLinkNames[leg]);
    // Hip positions (+-0.1805, +-0.047, 0): + for front / left.
    EXPECT_NEAR(l.p_BH.x(), FrontSign(leg) * 0.1805, 1e-12) << kLegNames[leg];
    EXPECT_NEAR(l.p_BH.y(), LeftSign(leg) * 0.047, 1e-12) << kLegNames[leg];
    EXPECT_NEAR(l.p_BH.z(), 0.0, 1e-12);
    EXPECT_NEAR(l.hip_offset(), LeftSign(leg) * 0.0838, 1e-12);
    EXPECT_NEAR(l.thigh_length(), 0.2, 1e-12);
    EXPECT_NEAR(l.calf_length(), 0.2, 1e-12);
    EXPECT_NEAR(l.foot_radius, 0.02, 1e-12);
    EXPECT_TRUE(l.axis_sign.isApprox(Eigen::Vector3d::Ones()));
    EXPECT_TRUE(l.joints[kHip].axis_J.isApprox(Eigen::Vector3d::UnitX()));
    EXPECT_TRUE(l.joints[kThigh].axis_J.isApprox(Eigen::Vector3d::UnitY()));
  }
  EXPECT_TRUE(d.locked_joints().empty());
}

TEST(UrdfLoader, A1LimitsFromUrdf) {
  const RobotDescription& d = A1();
  for (int leg = 0; leg < kNumLegs; ++leg) {
    const auto& hip = d.leg(leg).joints[kHip].limits;
    const auto& thigh = d.leg(leg).joints[kThigh].limits;
    const auto& calf = d.leg(leg).joints[kCalf].limits;
    EXPECT_NEAR(hip.lower, -0.8029, 1e-4);
    EXPECT_NEAR(hip.upper, 0.8029, 1e-4);
    EXPECT_NEAR(thigh.lower, -1.0472, 1e-4);
    EXPECT_NEAR(thigh.upper, 4.1888, 1e-4);
    EXPECT_NEAR(calf.lower, -2.6965, 1e-4);
    EXPECT_NEAR(calf.upper, -0.9163, 1e-4);
    for (const auto* lim : {&hip, &thigh, &calf}) {
      EXPECT_DOUBLE_EQ(lim->effort, 33.5);
      EXPECT_DOUBLE_EQ(lim->velocity, 21.0);
      EXPECT_DOUBLE_EQ(lim->damping, 0.01);
      EXPECT_DOUBLE_EQ(lim->friction, 0.2);
    }
  }
  for (int j = 0; j < kNumJoints; ++j) {
    EXPECT_EQ(d.lower_limits()(j), d.joint(j).limits.lower);
    EXPECT_EQ(d.upper_limits()(j), d.joint(j).limits.upper);
    EXPECT_EQ(d.effort_limits()(j), 33.5);
    EXPECT_EQ(d.velocity_limits()(j), 21.0);
  }
}

TEST(UrdfLoader, A1MassesLumped) {
  const RobotDescription& d = A1();
  EXPECT_NEAR(d.total_mass(), 13.74, 1e-9);
  EXPECT_NEAR(d.trunk_inertia().mass, 6.0, 1e-12);
  EXPECT_TRUE(d.trunk_inertia().p_LCom.isApprox(Eigen::Vector3d(0.0, 0.0041, -0.0005)));
  for (int leg = 0; leg < kNumLegs; ++leg) {
    EXPECT_NEAR(d.leg(leg).bodies[kHip].mass, 0.696, 1e-12);
    EXPECT_NEAR(d.leg(leg).bodies[kThigh].mass, 1.013, 1e-12);
    EXPECT_NEAR(d.leg(leg).bodies[kCalf].mass, 0.166 + 0.06, 1e-12);  // foot lumped
    // Calf COM: (0.166 * (0.006435, 0, -0.107388) + 0.06 * (0, 0, -0.2)) / 0.226.
    const Eigen::Vector3d expected =
        (0.166 * Eigen::Vector3d(0.006435, 0.0, -0.107388) + 0.06 * Eigen::Vector3d(0, 0, -0.2)) /
        0.226;
    EXPECT_TRUE(d.leg(leg).bodies[kCalf].p_LCom.isApprox(expected, 1e-12));
    EXPECT_TRUE(d.leg(leg).p_CF.isApprox(Eigen::Vector3d(0, 0, -0.2)));
  }
  // Mirrored inertias: the thigh COM lies inboard (toward the trunk's centre plane).
  EXPECT_NEAR(d.leg(kFL).bodies[kThigh].p_LCom.y(), -0.022327, 1e-12);
  EXPECT_NEAR(d.leg(kFR).bodies[kThigh].p_LCom.y(), 0.022327, 1e-12);
}

// The upstream style: mesh visuals, gazebo tags, transmissions, massless root "base",
// IMU link, massless collision-only links. Same robot as models/a1.urdf.
TEST(UrdfLoader, UpstreamStyleVariantLoadsLikeTheProjectModel) {
  const RobotDescription u =
      RobotDescription::FromUrdfFile(SourcePath("tests/data/model/a1_upstream_style.urdf"));
  const RobotDescription& a = A1();
  EXPECT_EQ(u.trunk_link(), "trunk");
  EXPECT_NEAR(u.total_mass(), 13.741, 1e-9);          // + 0.001 kg IMU
  EXPECT_NEAR(u.trunk_inertia().mass, 6.001, 1e-12);  // IMU lumped into the trunk
  for (int leg = 0; leg < kNumLegs; ++leg) {
    const LegDescription& lu = u.leg(leg);
    const LegDescription& la = a.leg(leg);
    EXPECT_TRUE(lu.p_BH.isApprox(la.p_BH));
    EXPECT_TRUE(lu.p_HT.isApprox(la.p_HT));
    EXPECT_TRUE(lu.p_TC.isApprox(la.p_TC));
    EXPECT_TRUE(lu.p_CF.isApprox(la.p_CF));
    EXPECT_EQ(lu.foot_radius, la.foot_radius);
    for (int role = 0; role < kJointsPerLeg; ++role) {
      EXPECT_NEAR(lu.bodies[role].mass, la.bodies[role].mass, 1e-12);
      EXPECT_TRUE(lu.bodies[role].p_LCom.isApprox(la.bodies[role].p_LCom, 1e-12));
      EXPECT_TRUE(lu.bodies[role].I_Com_L.isApprox(la.bodies[role].I_Com_L, 1e-12));
      EXPECT_EQ(lu.joints[role].limits.lower, la.joints[role].limits.lower);
      EXPECT_EQ(lu.joints[role].limits.effort, la.joints[role].limits.effort);
    }
  }
}

// Lumping through fixed joints in both directions, with offsets and rotations: a heavy
// rotated root above the trunk, a rotated mount between the trunk and the FR hip.
TEST(UrdfLoader, FixedLinksAboveAndBetweenAreLumpedWithTheirPoses) {
  const RobotDescription o =
      RobotDescription::FromUrdfFile(SourcePath("tests/data/model/a1_offset_root.urdf"));
  const RobotDescription& a = A1();
  EXPECT_EQ(o.trunk_link(), "trunk");
  EXPECT_NEAR(o.total_mass(), 13.741 + 0.5 + 0.2, 1e-9);
  EXPECT_NEAR(o.trunk_inertia().mass, 6.001 + 0.5 + 0.2, 1e-12);
  for (int leg = 0; leg < kNumLegs; ++leg) {
    EXPECT_LT((o.leg(leg).p_BH - a.leg(leg).p_BH).norm(), 1e-12) << kLegNames[leg];
    EXPECT_LT((o.leg(leg).joints[kHip].R_PJ - Eigen::Matrix3d::Identity()).norm(), 1e-12);
  }
}

// An invented, larger Unitree-style robot: every number must come from its URDF.
TEST(UrdfLoader, SecondQuadrupedLoadsWithItsOwnNumbers) {
  const RobotDescription d =
      RobotDescription::FromUrdfFile(SourcePath("tests/data/model/testdog.urdf"));
  EXPECT_EQ(d.robot_name(), "testdog");
  EXPECT_EQ(d.trunk_link(), "base");  // no "trunk" link: the hips' parent
  EXPECT_NEAR(d.total_mass(), 9.0 + 4 * (0.7 + 1.3 + 0.25 + 0.05), 1e-9);
  EXPECT_NEAR(d.trunk_inertia().mass, 9.0, 1e-12);
  for (int leg = 0; leg < kNumLegs; ++leg) {
    const LegDescription& l = d.leg(leg);
    EXPECT_TRUE(
        l.p_BH.isApprox(Eigen::Vector3d(FrontSign(leg) * 0.2, LeftSign(leg) * 0.06, -0.01)));
    EXPECT_NEAR(l.hip_offset(), LeftSign(leg) * 0.09, 1e-12);
    EXPECT_NEAR(l.thigh_length(), 0.25, 1e-12);
    EXPECT_NEAR(l.calf_length(), std::hypot(0.005, 0.26), 1e-12);
    EXPECT_TRUE(l.p_CF.isApprox(Eigen::Vector3d(0.005, 0.0, -0.26)));
    EXPECT_NEAR(l.foot_radius, 0.025, 1e-12);
    EXPECT_EQ(l.foot_link, std::string(kLegNames[leg]) + "_toe");  // via <LEG>_foot_fixed
    EXPECT_EQ(l.axis_sign(kCalf), -1.0);                           // calf axis -y
    EXPECT_NEAR(l.joints[kCalf].limits.lower, 0.8, 1e-12);
    EXPECT_NEAR(l.joints[kCalf].limits.upper, 2.8, 1e-12);
    EXPECT_NEAR(l.joints[kHip].limits.lower, -0.9, 1e-12);
    EXPECT_DOUBLE_EQ(l.joints[kThigh].limits.effort, 44.0);
    EXPECT_DOUBLE_EQ(l.joints[kThigh].limits.velocity, 25.0);
    EXPECT_DOUBLE_EQ(l.joints[kThigh].limits.damping, 0.02);
    EXPECT_NEAR(l.bodies[kCalf].mass, 0.3, 1e-12);
  }
}

// Malformed and incomplete URDFs: the error names what is missing and the file.
struct BadCase {
  const char* file;
  const char* expected;  // substring of the message
};

class UrdfLoaderErrors : public ::testing::TestWithParam<BadCase> {};

TEST_P(UrdfLoaderErrors, NamesWhatIsWrong) {
  const std::string path = SourcePath(std::string("tests/data/model/") + GetParam().file);
  try {
    (void)RobotDescription::FromUrdfFile(path);
    FAIL() << "no exception for " << GetParam().file;
  } catch (const std::runtime_error& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find(GetParam().expected), std::string::npos)
        << "message: " << message << "\nexpected to contain: " << GetParam().expected;
    EXPECT_NE(message.find(GetParam().file), std::string::npos)
        << "message does not name the file: " << message;
  }
}

INSTANTIATE_TEST_SUITE_P(
    BadFiles, UrdfLoaderErrors,
    ::testing::Values(
        BadCase{"bad_truncated.urdf", "failed to parse URDF"},
        BadCase{"bad_missing_rl_calf_joint.urdf", "joint 'RL_calf_joint' not found in"},
        BadCase{"bad_missing_rr_foot.urdf",
                "foot of leg RR not found: no link 'RR_foot' and no joint 'RR_foot_fixed'"},
        BadCase{"bad_no_limit.urdf", "FL_thigh_joint"},
        BadCase{"bad_zero_effort.urdf", "joint 'FR_hip_joint' has limit effort 0 (must be > 0)"},
        BadCase{"bad_massless_trunk.urdf", "trunk body 'trunk' has no mass"},
        BadCase{"bad_thigh_axis.urdf",
                "joint 'FR_thigh_joint': the analytic leg kinematics need axis +-y"},
        BadCase{"bad_calf_parent.urdf",
                "joint 'RR_calf_joint' must be attached to body 'RR_thigh'"},
        BadCase{"bad_foot_no_sphere.urdf", "foot link 'FL_foot' has no <collision> sphere"},
        BadCase{"bad_fixed_hip.urdf",
                "joint 'FR_hip_joint' must be revolute or continuous, is fixed"}),
    [](const ::testing::TestParamInfo<BadCase>& info) {
      std::string name = info.param.file;
      name = name.substr(0, name.find('.'));
      return name;
    });

// Mass properties no rigid body has (tests/data/bad_files/urdf, copies of models/a1.urdf
// with one value changed). Before: nan / inf loaded as an all-zero trunk inertia (urdfdom
// logged its error and returned a model without the element), -5 loaded and the robot
// flipped at 1.72 s in the sim. The simulator loads through this loader first, so these
// are its messages too (tests/sim/a1_plant_test.cc).
class UrdfInertiaErrors : public ::testing::TestWithParam<BadCase> {};

TEST_P(UrdfInertiaErrors, NamesLinkValueAndRule) {
  const std::string path = SourcePath(std::string("tests/data/bad_files/urdf/") + GetParam().file);
  try {
    (void)RobotDescription::FromUrdfFile(path);
    FAIL() << "no exception for " << GetParam().file;
  } catch (const std::runtime_error& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find(GetParam().expected), std::string::npos)
        << "message: " << message << "\nexpected to contain: " << GetParam().expected;
    EXPECT_NE(message.find(GetParam().file), std::string::npos)
        << "message does not name the file: " << message;
  }
}

INSTANTIATE_TEST_SUITE_P(
    BadInertias, UrdfInertiaErrors,
    ::testing::Values(
        BadCase{"trunk_ixx_nan.urdf",
                "Inertial: inertia element ixx is not a valid double; Could not parse inertial "
                "element for Link [trunk]"},
        BadCase{"trunk_ixx_inf.urdf", "inertia element ixx is not a valid double"},
        BadCase{"trunk_mass_nan.urdf", "Inertial: mass [nan] is not a float"},
        BadCase{
            "trunk_ixx_negative.urdf",
            "link 'trunk' has inertia (ixx -5, iyy 0.0377999, izz 0.0456542, ixy -3.66e-05, "
            "ixz -6.11e-05, iyz -2.75e-05) that is not positive definite (principal moments -5,"},
        BadCase{"trunk_products.urdf",
                "link 'trunk' has inertia (ixx 0.0158533, iyy 0.0377999, izz 0.0456542, ixy 0.03, "
                "ixz 0, iyz 0) that is not positive definite"},
        BadCase{"trunk_triangle.urdf",
                "that violates the triangle inequality (principal moments 0.0158533, 0.0177999, "
                "0.0456542: 0.0456542 > 0.0158533 + 0.0177999"},
        BadCase{"calf_mass_negative.urdf",
                "link 'FR_calf' has mass -0.166 (must be finite and >= 0)"},
        BadCase{"hip_mass_zero_inertia.urdf",
                "link 'FR_hip' has mass 0 but inertia (ixx 0.000469246"},
        BadCase{
            "hip_massless.urdf",
            "leg body 'FR_hip' of joint 'FR_hip_joint' has no mass (no <inertial> with mass > 0"}),
    [](const ::testing::TestParamInfo<BadCase>& info) {
      std::string name = info.param.file;
      name = name.substr(0, name.find('.'));
      return name;
    });

// The triangle inequality holds with equality for a thin disc about its axis
// (izz = ixx + iyy): allowed, as is a product of inertia that keeps I positive definite.
TEST(UrdfLoader, BoundaryInertiasLoad) {
  std::ifstream file(SourcePath("models/a1.urdf"));
  std::stringstream text;
  text << file.rdbuf();
  std::string xml = text.str();
  const std::string trunk =
      R"(<inertia ixx="0.0158533" ixy="-3.66e-05" ixz="-6.11e-05" iyy="0.0377999" iyz="-2.75e-05" izz="0.0456542"/>)";
  ASSERT_NE(xml.find(trunk), std::string::npos);
  xml.replace(xml.find(trunk), trunk.size(),
              R"(<inertia ixx="0.01" ixy="0" ixz="0" iyy="0.03" iyz="0" izz="0.04"/>)");
  const RobotDescription d = RobotDescription::FromUrdfString(xml, "disc.urdf");
  EXPECT_NEAR(d.trunk_inertia().mass, 6.0, 1e-12);
}

// A non-leg moving joint (here a revolute "lidar" on the trunk) is locked at 0 and its
// link's mass lumped into the trunk.
TEST(UrdfLoader, OtherMovingJointsAreLockedAndLumped) {
  std::ifstream file(SourcePath("models/a1.urdf"));
  std::stringstream text;
  text << file.rdbuf();
  std::string xml = text.str();
  const std::string extra = R"(
  <joint name="lidar_joint" type="revolute">
    <origin xyz="0.1 0 0.1" rpy="0 0 0"/>
    <parent link="trunk"/>
    <child link="lidar"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1" upper="1" effort="1" velocity="1"/>
  </joint>
  <link name="lidar">
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/>
    </inertial>
  </link>
)";
  xml.insert(xml.rfind("</robot>"), extra);
  const RobotDescription d = RobotDescription::FromUrdfString(xml, "a1+lidar");
  ASSERT_EQ(d.locked_joints().size(), 1u);
  EXPECT_EQ(d.locked_joints()[0], "lidar_joint");
  EXPECT_NEAR(d.trunk_inertia().mass, 6.5, 1e-12);
  EXPECT_NEAR(d.total_mass(), 14.24, 1e-9);
  const Eigen::Vector3d com =
      (6.0 * Eigen::Vector3d(0, 0.0041, -0.0005) + 0.5 * Eigen::Vector3d(0.1, 0, 0.1)) / 6.5;
  EXPECT_TRUE(d.trunk_inertia().p_LCom.isApprox(com, 1e-12));
}

TEST(UrdfLoader, MissingFileNamesThePath) {
  try {
    (void)RobotDescription::FromUrdfFile("models/does_not_exist.urdf");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("cannot open URDF file 'models/does_not_exist.urdf'"),
              std::string::npos)
        << e.what();
  }
}

TEST(UrdfLoader, StringSourceNameUsedInErrors) {
  try {
    (void)RobotDescription::FromUrdfString("<robot name=\"x\"><link name=\"trunk\"/></robot>",
                                           "inline-robot");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("joint 'FR_hip_joint' not found in inline-robot"),
              std::string::npos)
        << e.what();
  }
  try {
    (void)RobotDescription::FromUrdfString("this is not xml", "garbage");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("failed to parse URDF garbage"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace quadmpc::model
