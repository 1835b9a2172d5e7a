// Tests of the Simbody A1 plant against independent references: the URDF's masses (summed
// here with urdfdom), hand-written leg kinematics, m g at rest, -g in free fall.
#include "sim/plant/a1_plant.h"

#include <gtest/gtest.h>
#include <urdf_parser/urdf_parser.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <string>

#include "service/model/robot_description.h"

namespace quadmpc::sim {
namespace {

constexpr double kG = 9.81;

std::string UrdfPath() {
  const char* override_path = std::getenv("QUADMPC_TEST_URDF");
  return override_path != nullptr ? override_path : QUADMPC_SOURCE_DIR "/models/a1.urdf";
}

PlantSettings DefaultSettings() {
  PlantSettings s;
  s.urdf_path = UrdfPath();
  return s;
}

// Total mass as written in the URDF, summed over every link.
double UrdfTotalMass() {
  const urdf::ModelInterfaceSharedPtr model = urdf::parseURDFFile(UrdfPath());
  double m = 0.0;
  for (const auto& [name, link] : model->links_) {
    if (link->inertial) m += link->inertial->mass;
  }
  return m;
}

// Foot centre in the trunk frame from the A1's published kinematics (not from the plant):
// hip at (+-0.1805, +-0.047, 0), abduction about x, thigh offset +-0.0838 in y, thigh and
// calf 0.2 m, pitch about y.
Eigen::Vector3d FootInTrunk(int leg, double q_hip, double q_thigh, double q_calf) {
  const double sx = leg == 0 || leg == 1 ? 1.0 : -1.0;  // front / rear
  const double sy = leg == 1 || leg == 3 ? 1.0 : -1.0;  // left / right
  using Eigen::AngleAxisd;
  using Eigen::Vector3d;
  const Vector3d p_calf =
      Vector3d(0, 0, -0.2) + AngleAxisd(q_calf, Vector3d::UnitY()) * Vector3d(0, 0, -0.2);
  const Vector3d p_thigh =
      Vector3d(0, sy * 0.0838, 0) + AngleAxisd(q_thigh, Vector3d::UnitY()) * p_calf;
  return Vector3d(sx * 0.1805, sy * 0.047, 0) + AngleAxisd(q_hip, Vector3d::UnitX()) * p_thigh;
}

const JointVector kStand = JointPoseFromLeg(kStandJointPose);

// Holds the stand pose with a PD law for `seconds`, calling `each` after every 2 ms period.
void HoldStand(A1Plant& plant, double seconds,
               const std::function<void(const PlantSample&)>& each = {}) {
  const int steps_per_period = static_cast<int>(std::lround(0.002 / plant.settings().step_size));
  const int periods = static_cast<int>(std::lround(seconds / 0.002));
  for (int i = 0; i < periods; ++i) {
    ASSERT_EQ(plant.SetCommand(PoseHoldCommand(kStand, 300.0, 5.0)), CommandStatus::kAccepted);
    plant.Advance(steps_per_period);
    if (each) each(plant.sample());
  }
}

TEST(PlantSettingsTest, DefaultsWithAPathAreValid) {
  EXPECT_TRUE(DefaultSettings().Validate().empty());
}

TEST(PlantSettingsTest, EachBadFieldHasItsOwnMessage) {
  struct Case {
    std::function<void(PlantSettings&)> spoil;
    const char* message;
  };
  const Case cases[] = {
      {[](PlantSettings& s) { s.urdf_path.clear(); }, "urdf_path must name a URDF file"},
      {[](PlantSettings& s) { s.step_size = 0.002; }, "step_size must be in (0, 0.001], got 0.002"},
      {[](PlantSettings& s) { s.step_size = 0.0; }, "step_size must be in (0, 0.001], got 0"},
      {[](PlantSettings& s) { s.gravity = -1; }, "gravity must be in [0, 20], got -1"},
      {[](PlantSettings& s) { s.friction_coefficient = NAN; },
       "friction_coefficient must be in [0, 3]"},
      {[](PlantSettings& s) { s.contact_stiffness = 10; },
       "contact_stiffness must be in [100000, 1e+10], got 10"},
      {[](PlantSettings& s) { s.contact_dissipation = -1; },
       "contact_dissipation must be in [0, 100]"},
      {[](PlantSettings& s) { s.friction_transition_velocity = 0; },
       "friction_transition_velocity must be in (0, 1]"},
      {[](PlantSettings& s) { s.contact_force_threshold = -1; },
       "contact_force_threshold must be in [0, 1000]"},
      {[](PlantSettings& s) { s.trunk_sphere_radius = 0; },
       "trunk_sphere_radius must be in (0, 0.1]"},
      {[](PlantSettings& s) { s.knee_sphere_radius = 1; },
       "knee_sphere_radius must be in (0, 0.1]"},
      {[](PlantSettings& s) { s.shoulder_sphere_radius = -1; },
       "shoulder_sphere_radius must be in (0, 0.1]"},
      {[](PlantSettings& s) { s.joint_limit_stiffness = 0; },
       "joint_limit_stiffness must be in (0, 1e+06]"},
      {[](PlantSettings& s) { s.joint_limit_dissipation = -1; },
       "joint_limit_dissipation must be in [0, 100]"},
      {[](PlantSettings& s) { s.joint_friction_velocity = 0; },
       "joint_friction_velocity must be in (0, 10]"},
      {[](PlantSettings& s) { s.watchdog_timeout = 0; }, "watchdog_timeout must be > 0, got 0"},
      {[](PlantSettings& s) { s.watchdog_damping = -1; }, "watchdog_damping must be in [0, 100]"},
      {[](PlantSettings& s) { s.max_kp = 0; }, "max_kp must be > 0"},
      {[](PlantSettings& s) { s.max_kd = -2; }, "max_kd must be > 0, got -2"},
      {[](PlantSettings& s) { s.max_abs_q_des = 0; }, "max_abs_q_des must be > 0"},
      {[](PlantSettings& s) { s.max_abs_qd_des = 0; }, "max_abs_qd_des must be > 0"},
      {[](PlantSettings& s) {
         s.pushes.push_back({-1.0, 0.1, Eigen::Vector3d::Zero()});
       },
       "pushes[0].start_time must be >= 0, got -1"},
      {[](PlantSettings& s) {
         s.pushes.push_back({1.0, 0.0, Eigen::Vector3d::Zero()});
       },
       "pushes[0].duration must be > 0, got 0"},
      {[](PlantSettings& s) {
         s.pushes.push_back({1.0, 0.1, Eigen::Vector3d(NAN, 0, 0)});
       },
       "pushes[0].force_W must be finite"},
  };
  for (const Case& c : cases) {
    PlantSettings s = DefaultSettings();
    c.spoil(s);
    const std::vector<std::string> errors = s.Validate();
    ASSERT_EQ(errors.size(), 1u) << c.message;
    EXPECT_NE(errors[0].find(c.message), std::string::npos) << errors[0];
  }
}

TEST(A1PlantTest, InvalidSettingsThrowListingTheField) {
  PlantSettings s = DefaultSettings();
  s.step_size = 0.01;
  try {
    A1Plant plant(s);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("step_size must be in (0, 0.001], got 0.01"),
              std::string::npos);
  }
}

TEST(A1PlantTest, MissingUrdfThrowsNamingThePath) {
  PlantSettings s = DefaultSettings();
  s.urdf_path = "/nonexistent/a1.urdf";
  try {
    A1Plant plant(s);
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("'/nonexistent/a1.urdf' cannot be opened"),
              std::string::npos);
  }
}

// The plant loads its URDF through the shared loader first: a file with mass properties
// no rigid body has is refused with the service's message, word for word. Before: ixx
// "nan" / "inf" gave "URDF link 'trunk' has no box/cylinder/sphere collision geometry",
// -5 a SimTK assertion, a negative leg mass was skipped as massless and simulated.
TEST(A1PlantTest, BadInertiasAreRefusedWithTheSharedLoadersMessage) {
  for (const char* file : {"trunk_ixx_nan", "trunk_ixx_inf", "trunk_ixx_negative", "trunk_triangle",
                           "trunk_products", "calf_mass_negative", "hip_massless"}) {
    const std::string path =
        std::string(QUADMPC_SOURCE_DIR "/tests/data/bad_files/urdf/") + file + ".urdf";
    std::string loader_message;
    try {
      (void)model::RobotDescription::FromUrdfFile(path);
    } catch (const std::runtime_error& e) { loader_message = e.what(); }
    ASSERT_FALSE(loader_message.empty()) << file;
    PlantSettings s = DefaultSettings();
    s.urdf_path = path;
    try {
      A1Plant plant(s);
      ADD_FAILURE() << "expected std::runtime_error for " << file;
    } catch (const std::runtime_error& e) {
      EXPECT_EQ(std::string(e.what()), loader_message) << file;
    }
  }
}

// The motor layer refuses exactly what the controller's settings may not hold.
TEST(PlantSettingsTest, GainBoundsAreTheControllersMotorLimits) {
  EXPECT_EQ(PlantSettings{}.max_kp, model::kMaxJointKp);
  EXPECT_EQ(PlantSettings{}.max_kd, model::kMaxJointKd);
}

TEST(A1PlantTest, ModelMatchesTheUrdf) {
  A1Plant plant(DefaultSettings());
  const PlantInfo& info = plant.info();
  EXPECT_NEAR(info.total_mass, UrdfTotalMass(), 1e-12);
  EXPECT_NEAR(info.total_mass, 13.741, 0.01);
  EXPECT_EQ(info.num_mobilized_bodies, 13);
  EXPECT_EQ(info.num_q, 19);
  EXPECT_EQ(info.num_u, 18);
  ASSERT_EQ(info.joint_names.size(), 12u);
  EXPECT_EQ(info.joint_names[0], "FR_hip_joint");
  EXPECT_EQ(info.joint_names[4], "FL_thigh_joint");
  EXPECT_EQ(info.joint_names[8], "RR_calf_joint");
  EXPECT_EQ(info.joint_names[9], "RL_hip_joint");
  for (int j = 0; j < kNumJoints; ++j) {
    EXPECT_DOUBLE_EQ(info.effort_limit[j], 33.5);
    EXPECT_DOUBLE_EQ(info.damping[j], 0.01);
    EXPECT_DOUBLE_EQ(info.friction[j], 0.2);
  }
  EXPECT_NEAR(info.lower_limit[2], -2.6965, 1e-4);
  EXPECT_NEAR(info.upper_limit[1], 4.1888, 1e-4);
  EXPECT_DOUBLE_EQ(info.foot_radius[3], 0.02);
}

TEST(A1PlantTest, FootPositionsMatchHandWrittenKinematics) {
  A1Plant plant(DefaultSettings());
  JointVector q;
  q << 0.2, 0.5, -1.2, -0.3, 1.1, -2.0, 0.1, -0.4, -1.0, -0.25, 2.0, -1.5;
  const Eigen::Quaterniond quat(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()) *
                                Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitX()));
  const Eigen::Vector3d p(0.5, -0.2, 1.5);
  plant.Reset(p, quat, q);
  const PlantSample& s = plant.sample();
  EXPECT_TRUE(s.p_WB.isApprox(p, 1e-12));
  EXPECT_NEAR(std::abs(s.quat_WB.dot(quat)), 1.0, 1e-12);
  for (int leg = 0; leg < kNumLegs; ++leg) {
    const Eigen::Vector3d expected =
        p + quat * FootInTrunk(leg, q[3 * leg], q[3 * leg + 1], q[3 * leg + 2]);
    EXPECT_LT((s.p_WF[leg] - expected).norm(), 1e-9) << "leg " << leg;
  }
  EXPECT_TRUE(s.q.isApprox(q, 0));
}

TEST(A1PlantTest, StandingPdHoldCarriesTheWeightAtTheKinematicHeight) {
  A1Plant plant(DefaultSettings());
  const double mg = UrdfTotalMass() * kG;
  // Analytic stand height: both links 0.2 m at +-0.8 rad from vertical, plus the foot radius.
  const double expected_height = 2 * 0.2 * std::cos(0.8) + 0.02;
  EXPECT_NEAR(plant.StandingHeight(kStand), expected_height, 1e-9);
  EXPECT_NEAR(plant.sample().p_WB.z(), expected_height, 1e-9);

  HoldStand(plant, 2.0);
  const Eigen::Vector3d p_settled = plant.sample().p_WB;
  double max_dev = 0.0;
  HoldStand(plant, 8.0, [&](const PlantSample& s) {
    max_dev = std::max(max_dev, (s.p_WB - p_settled).norm());
  });
  const PlantSample& s = plant.sample();
  EXPECT_NEAR(s.time, 10.0, 1e-9);
  // Simbody's compliant friction has no true stiction (the force is a function of slip
  // speed, transition velocity 0.05 m/s), so the stance feet creep while the unequal
  // front/rear leg loads relax; a few mm over 8 s, slowing down.
  EXPECT_LT(max_dev, 5e-3) << "drift over 8 s";
  EXPECT_NEAR(s.p_WB.z(), expected_height, 0.01);
  EXPECT_NEAR(s.foot_normal_force.sum(), mg, 0.02 * mg);
  EXPECT_NEAR(s.body_normal_force, 0.0, 1e-9);
  for (int leg = 0; leg < kNumLegs; ++leg) {
    EXPECT_TRUE(s.foot_contact[leg]);
    EXPECT_NEAR(s.foot_normal_force[leg], mg / 4, 0.25 * mg / 4) << "leg " << leg;
  }
  EXPECT_LT(s.v_WB_W.norm(), 1e-3);
  EXPECT_LT(s.w_WB_B.norm(), 1e-3);
  EXPECT_NEAR(std::abs(s.quat_WB.w()), 1.0, 1e-4);
}

// A standing foot sinks as Hertz's sphere on a flat does, F = 4/3 E* sqrt(r) d^(3/2), with
// Simbody's E* for two surfaces of modulus E: their E^(2/3) in series, E* = (E^(2/3) / 2)^(3/2)
// = E / 2^(3/2) (HuntCrossleyForce's documentation), 3.54e6 Pa for the default 1e7; not the
// textbook E / 2 (5e6) of two Poisson-ratio-0 halves. estimation.foot_contact_modulus is it.
TEST(A1PlantTest, StandingFeetSinkAsHertzWithSimbodysEffectiveModulus) {
  A1Plant plant(DefaultSettings());
  HoldStand(plant, 2.0);
  const double modulus = plant.settings().contact_stiffness / std::pow(2.0, 1.5);
  EXPECT_NEAR(modulus, 3.5355e6, 1e2);
  const PlantSample& s = plant.sample();
  for (int leg = 0; leg < kNumLegs; ++leg) {
    const double r = plant.info().foot_radius[leg];
    const double depth = r - s.p_WF[leg].z();
    ASSERT_GT(depth, 0.0) << "leg " << leg;
    const double measured =
        3.0 * s.foot_normal_force[leg] / (4.0 * std::sqrt(r) * std::pow(depth, 1.5));
    EXPECT_NEAR(measured / modulus, 1.0, 1e-3)
        << "leg " << leg << ": E* " << measured << " Pa, " << s.foot_normal_force[leg]
        << " N, sinks " << depth * 1e3 << " mm";
  }
}

TEST(A1PlantTest, ImuAtRestReadsGravityUp) {
  A1Plant plant(DefaultSettings());
  HoldStand(plant, 1.0);
  const PlantSample& s = plant.sample();
  EXPECT_NEAR(s.imu_accel_B.z(), kG, 0.05);
  EXPECT_NEAR(s.imu_accel_B.head<2>().norm(), 0.0, 0.05);
  EXPECT_LT(s.imu_gyro_B.norm(), 1e-3);
  EXPECT_NEAR(std::abs(s.imu_quat_WI.dot(s.quat_WB)), 1.0, 1e-12);
}

TEST(A1PlantTest, FreeFallAcceleratesAtMinusG) {
  A1Plant plant(DefaultSettings());
  plant.Reset(Eigen::Vector3d(0, 0, 1.0), Eigen::Quaterniond::Identity(), kStand);
  plant.Advance(100);  // 0.05 s; no motor torque, joints at rest relative to each other
  const PlantSample a = plant.sample();
  plant.Advance(100);
  const PlantSample b = plant.sample();
  EXPECT_NEAR((b.v_WB_W.z() - a.v_WB_W.z()) / (b.time - a.time), -kG, 1e-3);
  EXPECT_NEAR(b.v_WB_W.z(), -kG * b.time, 1e-6);
  EXPECT_LT(b.imu_accel_B.norm(), 1e-3) << "an accelerometer in free fall reads zero";
  for (int leg = 0; leg < kNumLegs; ++leg) {
    EXPECT_FALSE(b.foot_contact[leg]);
    EXPECT_EQ(b.foot_normal_force[leg], 0.0);
  }
}

TEST(A1PlantTest, PassiveDropCollapsesAndComesToRest) {
  A1Plant plant(DefaultSettings());
  plant.Reset(Eigen::Vector3d(0, 0, 0.4), Eigen::Quaterniond::Identity(), kStand);
  double max_height = 0.0;
  for (int i = 0; i < 2000; ++i) {  // 4 s with no command: watchdog damping only
    plant.Advance(4);
    const PlantSample& s = plant.sample();
    ASSERT_TRUE(s.p_WB.allFinite() && s.q.allFinite() && s.qd.allFinite()) << "t = " << s.time;
    if (s.time > 0.3) max_height = std::max(max_height, s.p_WB.z());
  }
  const PlantSample& s = plant.sample();
  EXPECT_EQ(s.motor_mode, MotorMode::kDamping);
  EXPECT_LT(max_height, 0.4) << "no energy gain after the impact";
  EXPECT_LT(s.p_WB.z(), 0.2) << "collapsed";
  EXPECT_LT(s.v_WB_W.norm(), 0.01) << "at rest";
  EXPECT_LT(s.qd.norm(), 0.05);
  const double mg = UrdfTotalMass() * kG;
  EXPECT_NEAR(s.foot_normal_force.sum() + s.body_normal_force, mg, 0.02 * mg);
}

TEST(A1PlantTest, LyingPoseRestsOnTheGround) {
  A1Plant plant(DefaultSettings());
  plant.Reset(StartPose::kLying);
  const JointVector lying = JointPoseFromLeg(kLyingJointPose);
  const double z0 = plant.sample().p_WB.z();
  EXPECT_LT(z0, 0.15);
  for (int i = 0; i < 1000; ++i) {
    ASSERT_EQ(plant.SetCommand(PoseHoldCommand(lying, 40.0, 2.0)), CommandStatus::kAccepted);
    plant.Advance(4);
  }
  const PlantSample& s = plant.sample();
  const double mg = UrdfTotalMass() * kG;
  EXPECT_NEAR(s.p_WB.z(), z0, 0.01);
  EXPECT_LT(s.v_WB_W.norm(), 1e-3);
  EXPECT_NEAR(s.foot_normal_force.sum() + s.body_normal_force, mg, 0.02 * mg);
  EXPECT_GT(s.body_normal_force, 0.1 * mg) << "the trunk or knees carry part of the weight";
}

TEST(A1PlantTest, TorqueIsClampedToTheEffortLimitAndJointLimitsHold) {
  A1Plant plant(DefaultSettings());
  MotorCommand c = PoseHoldCommand(kStand, 0.0, 0.0);
  c.tau_ff.setConstant(100.0);               // saturate every joint positively
  c.tau_ff.segment<3>(3).setConstant(-1e6);  // and one leg negatively
  auto expected_sign = [](int j) { return j >= 3 && j < 6 ? -1.0 : 1.0; };
  ASSERT_EQ(plant.SetCommand(c), CommandStatus::kAccepted);
  plant.Advance(1);  // from rest: the full effort limit
  for (int j = 0; j < kNumJoints; ++j)
    EXPECT_EQ(plant.sample().tau[j], expected_sign(j) * 33.5) << j;

  const PlantInfo& info = plant.info();
  double worst_violation = 0.0;
  for (int i = 0; i < 500; ++i) {
    ASSERT_EQ(plant.SetCommand(c), CommandStatus::kAccepted);
    plant.Advance(4);
    const PlantSample& s = plant.sample();
    ASSERT_TRUE(s.q.allFinite() && s.p_WB.allFinite());
    for (int j = 0; j < kNumJoints; ++j) {
      EXPECT_LE(std::abs(s.tau[j]), 33.5);
      EXPECT_GE(s.tau[j] * expected_sign(j), 0.0);
      worst_violation =
          std::max({worst_violation, s.q[j] - info.upper_limit[j], info.lower_limit[j] - s.q[j]});
    }
  }
  EXPECT_LT(worst_violation, 0.1) << "stop stiffness 2000 N m/rad, hit at up to 21 rad/s";
  EXPECT_GT(worst_violation, 0.0) << "the joints did reach their stops";
  // At the stops the joints are still: the torque is back at the effort limit, derated only
  // by the residual speed along the motor's torque-speed line.
  const PlantSample& s = plant.sample();
  for (int j = 0; j < kNumJoints; ++j) { EXPECT_NEAR(std::abs(s.tau[j]), 33.5, 33.5 * 0.05) << j; }
  EXPECT_DOUBLE_EQ(info.velocity_limit[0], 21.0);
}

TEST(A1PlantTest, SameInputsGiveABitIdenticalTrajectory) {
  auto run = [](std::vector<PlantSample>& out) {
    PlantSettings settings = DefaultSettings();
    settings.pushes.push_back({0.3, 0.1, Eigen::Vector3d(20.0, -40.0, 0.0)});
    A1Plant plant(settings);
    for (int i = 0; i < 400; ++i) {
      JointVector q = kStand;
      q += JointVector::Constant(0.2 * std::sin(0.01 * i));
      (void)plant.SetCommand(PoseHoldCommand(q, 100.0, 2.0));
      plant.Advance(4);
      out.push_back(plant.sample());
    }
  };
  std::vector<PlantSample> a, b;
  run(a);
  run(b);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    ASSERT_EQ(std::memcmp(a[i].q.data(), b[i].q.data(), sizeof(double) * kNumJoints), 0) << i;
    ASSERT_EQ(std::memcmp(a[i].qd.data(), b[i].qd.data(), sizeof(double) * kNumJoints), 0) << i;
    ASSERT_EQ(std::memcmp(a[i].tau.data(), b[i].tau.data(), sizeof(double) * kNumJoints), 0) << i;
    ASSERT_EQ(std::memcmp(a[i].p_WB.data(), b[i].p_WB.data(), sizeof(double) * 3), 0) << i;
    ASSERT_EQ(
        std::memcmp(a[i].quat_WB.coeffs().data(), b[i].quat_WB.coeffs().data(), sizeof(double) * 4),
        0)
        << i;
    ASSERT_EQ(std::memcmp(a[i].foot_normal_force.data(), b[i].foot_normal_force.data(),
                          sizeof(double) * 4),
              0)
        << i;
  }
  EXPECT_GT((a.back().q - kStand).norm(), 0.01) << "the trajectory is not trivial";
}

TEST(A1PlantTest, WatchdogDampsAfterFiftyMillisecondsAndRecovers) {
  A1Plant plant(DefaultSettings());
  EXPECT_EQ(plant.sample().motor_mode, MotorMode::kDamping) << "no command yet";
  HoldStand(plant, 0.2);
  EXPECT_EQ(plant.sample().motor_mode, MotorMode::kCommanded);
  EXPECT_EQ(plant.counters().watchdog_trips, 0u);
  plant.Advance(96);  // 48 ms without a command
  EXPECT_EQ(plant.sample().motor_mode, MotorMode::kCommanded);
  plant.Advance(8);  // 52 ms
  const PlantSample& s = plant.sample();
  EXPECT_EQ(s.motor_mode, MotorMode::kDamping);
  EXPECT_EQ(plant.counters().watchdog_trips, 1u);
  const JointVector qd_before = plant.sample().qd;
  plant.Advance(1);
  for (int j = 0; j < kNumJoints; ++j) {
    // Damping only, from the velocity at the start of that step.
    EXPECT_DOUBLE_EQ(plant.sample().tau[j], -plant.settings().watchdog_damping * qd_before[j]) << j;
  }
  plant.Advance(200);  // stays damped, counted once
  EXPECT_EQ(plant.counters().watchdog_trips, 1u);
  HoldStand(plant, 0.01);
  EXPECT_EQ(plant.sample().motor_mode, MotorMode::kCommanded);
  EXPECT_EQ(plant.counters().watchdog_trips, 1u);
}

TEST(A1PlantTest, InvalidCommandsAreRejectedCountedAndNotApplied) {
  A1Plant plant(DefaultSettings());
  MotorCommand good = PoseHoldCommand(kStand, 0.0, 0.0);
  good.tau_ff.setConstant(1.5);
  ASSERT_EQ(plant.SetCommand(good), CommandStatus::kAccepted);

  MotorCommand nan = good;
  nan.q_des[4] = NAN;
  EXPECT_EQ(plant.SetCommand(nan), CommandStatus::kRejectedNonFinite);
  MotorCommand inf = good;
  inf.tau_ff[0] = INFINITY;
  EXPECT_EQ(plant.SetCommand(inf), CommandStatus::kRejectedNonFinite);
  MotorCommand negative = good;
  negative.kd[7] = -1.0;
  EXPECT_EQ(plant.SetCommand(negative), CommandStatus::kRejectedNegativeGain);
  MotorCommand big_kp = good;
  big_kp.kp[2] = 1e4;
  EXPECT_EQ(plant.SetCommand(big_kp), CommandStatus::kRejectedOutOfRange);
  MotorCommand far_q = good;
  far_q.q_des[11] = 50.0;
  EXPECT_EQ(plant.SetCommand(far_q), CommandStatus::kRejectedOutOfRange);
  MotorCommand huge_tau = good;
  huge_tau.tau_ff[5] = 1e9;  // finite torque: accepted, then clamped by the motor
  EXPECT_EQ(plant.SetCommand(huge_tau), CommandStatus::kAccepted);
  ASSERT_EQ(plant.SetCommand(good), CommandStatus::kAccepted);

  const PlantCounters& c = plant.counters();
  EXPECT_EQ(c.commands_accepted, 3u);
  EXPECT_EQ(c.commands_rejected, 5u);
  EXPECT_EQ(c.rejected_non_finite, 2u);
  EXPECT_EQ(c.rejected_negative_gain, 1u);
  EXPECT_EQ(c.rejected_out_of_range, 2u);

  (void)plant.SetCommand(nan);  // the good command stays in force
  plant.Advance(4);
  for (int j = 0; j < kNumJoints; ++j) EXPECT_DOUBLE_EQ(plant.sample().tau[j], 1.5);
  EXPECT_EQ(std::string(ToString(CommandStatus::kRejectedNegativeGain)), "rejected_negative_gain");
}

TEST(A1PlantTest, PushMovesTheTrunk) {
  auto final_y = [](bool push) {
    PlantSettings settings = DefaultSettings();
    if (push) settings.pushes.push_back({0.5, 0.1, Eigen::Vector3d(0.0, 60.0, 0.0)});
    A1Plant plant(settings);
    double max_vy = 0.0;
    HoldStand(plant, 1.0, [&](const PlantSample& s) {
      if (s.time > 0.4) max_vy = std::max(max_vy, s.v_WB_W.y());  // after settling
    });
    return std::make_pair(plant.sample().p_WB.y(), max_vy);
  };
  const auto [y_still, vy_still] = final_y(false);
  const auto [y_pushed, vy_pushed] = final_y(true);
  EXPECT_LT(std::abs(y_still), 1e-3);
  EXPECT_LT(vy_still, 5e-3);
  EXPECT_GT(vy_pushed, 0.05);
  EXPECT_GT(y_pushed - y_still, 0.002);
}

TEST(A1PlantTest, ContactFlagsFollowTheNormalForce) {
  A1Plant plant(DefaultSettings());
  HoldStand(plant, 0.5);
  for (int leg = 0; leg < kNumLegs; ++leg) EXPECT_TRUE(plant.sample().foot_contact[leg]);
  // Feet positions follow the leg order: FR (+x, -y), FL (+x, +y), RR (-x, -y), RL (-x, +y).
  const auto& p = plant.sample().p_WF;
  EXPECT_TRUE(p[0].x() > 0 && p[0].y() < 0);
  EXPECT_TRUE(p[1].x() > 0 && p[1].y() > 0);
  EXPECT_TRUE(p[2].x() < 0 && p[2].y() < 0);
  EXPECT_TRUE(p[3].x() < 0 && p[3].y() > 0);
  // Lift the front-right foot: thigh forward-up and the knee folded.
  JointVector q = kStand;
  q[1] = 1.6;
  q[2] = -2.6;
  for (int i = 0; i < 250; ++i) {
    ASSERT_EQ(plant.SetCommand(PoseHoldCommand(q, 300.0, 5.0)), CommandStatus::kAccepted);
    plant.Advance(4);
  }
  const PlantSample& s = plant.sample();
  EXPECT_FALSE(s.foot_contact[0]);
  EXPECT_EQ(s.foot_normal_force[0], 0.0);
  EXPECT_GT(s.p_WF[0].z(), 0.05);
  // The centre of mass sits on the FL-RR diagonal: those two carry the robot, RL little.
  EXPECT_TRUE(s.foot_contact[1] && s.foot_contact[2]);
  const double mg = UrdfTotalMass() * kG;
  EXPECT_NEAR(s.foot_normal_force.sum() + s.body_normal_force, mg, 0.05 * mg);
}

TEST(PlantSettingsTest, PlatformIsValidated) {
  PlantSettings s = DefaultSettings();
  s.platform = {1.0, 3.0, 0.02};
  EXPECT_TRUE(s.Validate().empty());
  s.platform.height = 0.2;
  ASSERT_EQ(s.Validate().size(), 1u);
  EXPECT_EQ(s.Validate()[0], "platform.height must be in [0, 0.1] m (0 = none), got 0.2");
  s.platform = {3.0, 1.0, 0.02};
  ASSERT_EQ(s.Validate().size(), 1u);
  EXPECT_EQ(s.Validate()[0], "platform.x_min must be < platform.x_max, got 3 and 1");
  s.platform = {-1.0, 0.2, 0.02};
  ASSERT_EQ(s.Validate().size(), 1u);
  EXPECT_EQ(s.Validate()[0],
            "platform [-1, 0.2] m must keep 0.35 m from x = 0, where the robot starts");
  s.platform = {-1.0, 0.2, 0.0};
  EXPECT_TRUE(s.Validate().empty()) << "height 0: no platform, x ignored";
}

// The trunk origin when the plant stands under PD for `seconds` from a level pose at p_WB
// (z: the kinematic standing height above the surface under the feet).
PlantSample StandFrom(const PlantSettings& settings, const Eigen::Vector3d& p_WB, double seconds) {
  A1Plant plant(settings);
  plant.Reset(p_WB, Eigen::Quaterniond::Identity(), kStand);
  HoldStand(plant, seconds);
  return plant.sample();
}

TEST(A1PlantTest, ARobotOnThePlatformStandsItsHeightHigher) {
  PlantSettings settings = DefaultSettings();
  settings.platform = {1.0, 3.0, 0.02};
  const double height = 2 * 0.2 * std::cos(0.8) + 0.02;
  const PlantSample ground = StandFrom(DefaultSettings(), {2.0, 0.0, height}, 2.0);
  const PlantSample raised = StandFrom(settings, {2.0, 0.0, height + 0.02}, 2.0);
  const double mg = UrdfTotalMass() * kG;
  EXPECT_NEAR(raised.p_WB.z() - ground.p_WB.z(), 0.02, 1e-3)
      << "the platform's top is as stiff as the ground";
  EXPECT_NEAR(raised.foot_normal_force.sum(), mg, 0.02 * mg) << "the platform carries the robot";
  for (int leg = 0; leg < kNumLegs; ++leg) {
    EXPECT_TRUE(raised.foot_contact[leg]) << "leg " << leg;
    // The same load sinks a foot as deep (0.26 mm less with the platform at E / 2).
    EXPECT_NEAR(raised.p_WF[leg].z(), ground.p_WF[leg].z() + 0.02, 5e-5) << "leg " << leg;
  }
  EXPECT_LT(raised.v_WB_W.norm(), 1e-2);
  std::printf("on the platform: trunk %.4f m (ground %.4f m), feet load %.1f N (m g %.1f N)\n",
              raised.p_WB.z(), ground.p_WB.z(), raised.foot_normal_force.sum(), mg);
}

TEST(A1PlantTest, FrontFeetOnThePlatformRearFeetOnTheGround) {
  // The trunk at x = 0.9 with the platform from 1.0: the front feet (x ~ 1.08) stand on it,
  // the rear ones (x ~ 0.72) on the ground, 2 cm lower; the trunk pitches nose up.
  PlantSettings settings = DefaultSettings();
  settings.platform = {1.0, 3.0, 0.02};
  const double height = 2 * 0.2 * std::cos(0.8) + 0.02;
  const PlantSample s = StandFrom(settings, {0.9, 0.0, height + 0.02}, 2.0);
  for (int leg = 0; leg < kNumLegs; ++leg) {
    SCOPED_TRACE("leg " + std::to_string(leg));
    EXPECT_TRUE(s.foot_contact[leg]);
    const bool front = leg < 2;
    EXPECT_EQ(s.p_WF[leg].x() > 1.0, front);
    EXPECT_NEAR(s.p_WF[leg].z(), front ? 0.039 : 0.019, 1.5e-3)
        << "on the platform's top / the ground";
  }
  const Eigen::Matrix3d R = s.quat_WB.toRotationMatrix();
  const double pitch = std::asin(-R(2, 0));
  EXPECT_LT(pitch, -0.5 * std::atan2(0.02, 0.36)) << "nose up (negative pitch about y)";
}

TEST(A1PlantTest, APlatformsSideStopsAFootThatSlidesIntoIt) {
  // Front feet 1 mm short of the platform's side; a 60 N push forward makes the stance
  // feet creep (the friction has no true stiction). Without a platform they slide on by
  // centimetres; with it the side holds them (a toe is pushed back, not lifted).
  auto front_foot_travel = [](bool with_platform, double* top_load) {
    PlantSettings settings = DefaultSettings();
    if (with_platform) settings.platform = {1.0, 3.0, 0.02};
    Push push;
    push.start_time = 0.3;
    push.duration = 0.6;
    push.force_W = Eigen::Vector3d(60.0, 0.0, 0.0);
    settings.pushes.push_back(push);
    A1Plant plant(settings);
    const double height = 2 * 0.2 * std::cos(0.8) + 0.02;
    plant.Reset(Eigen::Vector3d(0.7, 0.0, height), Eigen::Quaterniond::Identity(), kStand);
    const double shift = 1.0 - 0.02 - 0.001 - plant.sample().p_WF[0].x();
    plant.Reset(Eigen::Vector3d(0.7 + shift, 0.0, height), Eigen::Quaterniond::Identity(), kStand);
    const double start = plant.sample().p_WF[0].x();
    double farthest = start;
    *top_load = 0.0;
    HoldStand(plant, 1.0, [&](const PlantSample& s) {
      farthest = std::max({farthest, s.p_WF[0].x(), s.p_WF[1].x()});
      *top_load = std::max(*top_load, s.p_WF[0].z() > 0.03 ? s.foot_normal_force[0] : 0.0);
    });
    return farthest - start;
  };
  double load_without = 0.0, load_with = 0.0;
  const double without = front_foot_travel(false, &load_without);
  const double with = front_foot_travel(true, &load_with);
  EXPECT_GT(without, 0.005) << "the push makes the feet creep";
  // 1 mm of gap plus the Hertz indentation under 60 N, (60 / (4/3 * 3.54e6 * sqrt(0.02)))^(2/3)
  // = 2.0 mm: 3.0 mm.
  EXPECT_LT(with, 0.004) << "the side stops them within its compliance";
  EXPECT_EQ(load_with, 0.0) << "no foot was lifted onto the top";
  std::printf("front feet creep %.4f m on the ground, %.4f m against the platform's side\n",
              without, with);
}

TEST(A1PlantTest, VisualizerWithoutADisplayIsOff) {
  unsetenv("DISPLAY");
  PlantSettings settings = DefaultSettings();
  settings.visualize = true;
  A1Plant plant(settings);
  EXPECT_FALSE(plant.visualizer_active());
  HoldStand(plant, 0.1);
  EXPECT_NEAR(plant.time(), 0.1, 1e-9);
}

TEST(A1PlantTest, StepSizeIsConfigurable) {
  PlantSettings settings = DefaultSettings();
  settings.step_size = 0.25e-3;
  A1Plant plant(settings);
  HoldStand(plant, 0.5);
  EXPECT_EQ(plant.sample().step_count, 2000u);
  EXPECT_NEAR(plant.time(), 0.5, 1e-12);
  EXPECT_NEAR(plant.sample().p_WB.z(), 2 * 0.2 * std::cos(0.8) + 0.02, 0.01);
}

}  // namespace
}  // namespace quadmpc::sim
