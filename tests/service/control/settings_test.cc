#include "service/control/settings_yaml.h"

#include <string>

#include <gtest/gtest.h>

namespace quadmpc::control {
namespace {

bool Contains(const std::vector<std::string>& messages, const std::string& needle) {
  for (const std::string& m : messages) {
    if (m.find(needle) != std::string::npos) return true;
  }
  return false;
}

std::string Joined(const std::vector<std::string>& messages) {
  std::string all;
  for (const std::string& m : messages) all += m + "\n";
  return all;
}

TEST(ControllerSettings, DefaultsAreValid) {
  EXPECT_TRUE(ControllerSettings{}.Validate().empty()) << Joined(ControllerSettings{}.Validate());
}

TEST(ControllerSettings, OneMessagePerBadField) {
  struct Case {
    void (*mutate)(ControllerSettings*);
    const char* message;
  };
  const Case cases[] = {
      {[](ControllerSettings* s) { s->mpc.mu = -1; }, "mpc.mu must be in (0, 2], got -1"},
      {[](ControllerSettings* s) { s->mpc.horizon_steps = 0; },
       "mpc.horizon_steps must be in [1, 200], got 0"},
      {[](ControllerSettings* s) { s->mpc.dt = 0.5; }, "mpc.dt must be in [0.005, 0.1], got 0.5"},
      {[](ControllerSettings* s) { s->mpc.inertia_scale = 0.0; },
       "mpc.inertia_scale must be in [0.01, 10], got 0"},
      {[](ControllerSettings* s) { s->mpc.f_min = 200; }, "mpc.f_min must be < mpc.f_max"},
      {[](ControllerSettings* s) { s->mpc.force_weight[2] = 0; },
       "mpc.force_weight[2] must be > 0, got 0"},
      {[](ControllerSettings* s) { s->mpc.state_weight[5] = -2; },
       "mpc.state_weight[5] must be >= 0, got -2"},
      {[](ControllerSettings* s) { s->mpc.solver = "qpoases"; },
       "mpc.solver must be one of dual_active_set, admm, riccati_ipm, got 'qpoases'"},
      {[](ControllerSettings* s) { s->mpc.solver = "admm"; },
       "mpc.solver 'admm' cannot solve formulation 'condensed'"},
      {[](ControllerSettings* s) { s->mpc.eps_abs = 0; }, "mpc.eps_abs must be > 0, got 0"},
      {[](ControllerSettings* s) { s->mpc.max_iterations = -1; },
       "mpc.max_iterations must be >= 0, got -1"},
      {[](ControllerSettings* s) { s->gait.period[1] = 5.0; },
       "gait.period.trot must be in [0.2, 1], got 5"},
      {[](ControllerSettings* s) { s->mpc.height_integral_limit = 0.5; },
       "mpc.height_integral_limit must be in [0, 0.1], got 0.5"},
      {[](ControllerSettings* s) { s->mpc.reference_blend_accel = -1; },
       "mpc.reference_blend_accel must be in [0, 50], got -1"},
      {[](ControllerSettings* s) { s->gait.duty[5] = 1.0; },
       "gait.duty.pronk must be in [0.2, 0.95], got 1"},
      {[](ControllerSettings* s) { s->gait.scheduler.liftoff_window = 0.9; },
       "gait.liftoff_window must be in [0, 0.5], got 0.9"},
      {[](ControllerSettings* s) { s->gains.swing_kp[1] = -1; },
       "gains.swing_kp[1] must be in [0, 1000], got -1"},
      // Gains the sim's motor layer would refuse (before: stand_kp 5000 accepted, then 751
      // JointCommands rejected as out of range in the sim, unnoticed).
      {[](ControllerSettings* s) { s->gains.stand_kp[0] = 5000; },
       "gains.stand_kp[0] must be in [0, 1000], got 5000"},
      {[](ControllerSettings* s) { s->gains.swing_kd[2] = 150; },
       "gains.swing_kd[2] must be in [0, 100], got 150"},
      {[](ControllerSettings* s) { s->gains.damp_kd = 1e9; },
       "gains.damp_kd must be in [0, 100], got 1e+09"},
      {[](ControllerSettings* s) { s->gains.touchdown_force_ramp = 0.5; },
       "gains.touchdown_force_ramp must be in [0, 0.1], got 0.5"},
      {[](ControllerSettings* s) { s->posture.stand_up_duration = 3.0; },
       "posture.stand_up_duration must be in (0, 2.5], got 3"},
      {[](ControllerSettings* s) { s->limits.height_min = 0.4; },
       "limits.height_min must be < limits.height_max"},
      {[](ControllerSettings* s) { s->limits.vx_max = std::nan(""); },
       "limits.vx_max must be in (0, 5], got nan"},
      {[](ControllerSettings* s) { s->limits.vx_max = 50; },
       "limits.vx_max must be in (0, 5], got 50"},
      // Before: 1e300 accepted (a check that checks nothing).
      {[](ControllerSettings* s) { s->state_check.max_speed = 1e300; },
       "state_check.max_speed must be in (0, 20], got 1e+300"},
      {[](ControllerSettings* s) { s->state_check.max_joint_speed = 500; },
       "state_check.max_joint_speed must be in (0, 100], got 500"},
      {[](ControllerSettings* s) { s->gait.period[1] = 0.1; },
       "gait.period.trot must be in [0.2, 1], got 0.1 (bounds from limits.period_min, "
       "limits.period_max)"},
      {[](ControllerSettings* s) { s->state_check.max_tilt = 0; },
       "state_check.max_tilt must be in (0, 3.2], got 0"},
      {[](ControllerSettings* s) { s->estimation.noise.accel = 0; },
       "estimation.noise.accel must be in (0, 100], got 0"},
      {[](ControllerSettings* s) { s->estimation.contact.force_gain[2] = -1; },
       "estimation.contact.force_gain[2] must be in (0, 1000], got -1"},
      {[](ControllerSettings* s) { s->estimation.contact.force_off = 50; },
       "estimation.contact.force_off must be < estimation.contact.force_on_stance"},
      {[](ControllerSettings* s) { s->estimation.divergence.max_time = std::nan(""); },
       "estimation.divergence.max_time must be in (0, 10], got nan"},
      {[](ControllerSettings* s) { s->estimation.noise.accel_bias_walk = -1; },
       "estimation.noise.accel_bias_walk must be in [0, 1], got -1"},
      {[](ControllerSettings* s) { s->estimation.inekf.gyro = 0; },
       "estimation.inekf.gyro must be in (0, 1], got 0"},
      {[](ControllerSettings* s) { s->estimation.inekf.accel_bias_walk = -1; },
       "estimation.inekf.accel_bias_walk must be in [0, 1], got -1"},
      {[](ControllerSettings* s) { s->estimation.inekf.orientation_initial = std::nan(""); },
       "estimation.inekf.orientation_initial must be in (0, 3.2], got nan"},
      {[](ControllerSettings* s) { s->estimation.inekf.ahrs_heading = -0.1; },
       "estimation.inekf.ahrs_heading must be in [0, 3.2], got -0.1"},
      {[](ControllerSettings* s) { s->estimation.sensor_delay = 0.1; },
       "estimation.sensor_delay must be in [0, 0.05], got 0.1"},
      {[](ControllerSettings* s) { s->estimation.foot_contact_modulus = -1; },
       "estimation.foot_contact_modulus must be in [0, 1e+12], got -1"},
  };
  for (const Case& c : cases) {
    ControllerSettings s;
    c.mutate(&s);
    const std::vector<std::string> m = s.Validate();
    EXPECT_TRUE(Contains(m, c.message)) << "wanted: " << c.message << "\ngot:\n" << Joined(m);
    EXPECT_GE(m.size(), 1u);
  }
  // Two bad fields: two messages.
  ControllerSettings s;
  s.mpc.mu = 0;
  s.gains.damp_kd = -1;
  EXPECT_EQ(s.Validate().size(), 2u) << Joined(s.Validate());
}

// The bounds the robot sets: the motor torque limit (A1: 33.5 N·m, the URDF effort) and
// the joint limits. Before: torque_limit 1000 accepted.
TEST(ControllerSettings, ValidateForRobotChecksTheMotorTorqueAndJointLimits) {
  const model::RobotDescription a1 =
      model::RobotDescription::FromUrdfFile(QUADMPC_SOURCE_DIR "/models/a1.urdf");
  EXPECT_TRUE(ControllerSettings{}.ValidateForRobot(a1).empty())
      << Joined(ControllerSettings{}.ValidateForRobot(a1));
  ControllerSettings s;
  s.gains.torque_limit = 1000;
  EXPECT_TRUE(s.Validate().empty());  // no robot, no bound
  std::vector<std::string> m = s.ValidateForRobot(a1);
  ASSERT_EQ(m.size(), 1u) << Joined(m);
  EXPECT_TRUE(Contains(m,
                       "gains.torque_limit must be in (0, 33.5], got 1000 (the motor torque limit: "
                       "the smallest joint effort in"))
      << Joined(m);
  s.gains.torque_limit = 33.5;
  EXPECT_TRUE(s.ValidateForRobot(a1).empty());
  s.posture.sit_joint[2] = -3.0;  // A1 calf: [-2.6965, -0.9163]
  m = s.ValidateForRobot(a1);
  EXPECT_TRUE(Contains(m, "posture.sit_joint[2] must be in [-2.69653, -0.916298], got -3"))
      << Joined(m);
  // Validate()'s messages come first.
  s.mpc.mu = -1;
  EXPECT_EQ(s.ValidateForRobot(a1).front(), "mpc.mu must be in (0, 2], got -1");
}

TEST(SettingsYaml, ShippedA1FileLoadsAndMatchesDefaults) {
  ControllerSettings s;
  const auto errors =
      LoadControllerSettings(std::string(QUADMPC_SOURCE_DIR) + "/deploy/config/a1.yaml", &s);
  ASSERT_TRUE(errors.empty()) << Joined(errors);
  const ControllerSettings d;
  EXPECT_EQ(s.mpc.formulation, d.mpc.formulation);
  EXPECT_EQ(s.mpc.solver, d.mpc.solver);
  EXPECT_EQ(s.mpc.horizon_steps, d.mpc.horizon_steps);
  EXPECT_EQ(s.mpc.dt, d.mpc.dt);
  EXPECT_EQ(s.mpc.eps_abs, d.mpc.eps_abs);
  EXPECT_EQ(s.mpc.eps_rel, d.mpc.eps_rel);
  EXPECT_EQ(s.mpc.max_iterations, d.mpc.max_iterations);
  EXPECT_EQ(s.mpc.warm_start, d.mpc.warm_start);
  EXPECT_EQ(s.mpc.warm_start_shift, d.mpc.warm_start_shift);
  EXPECT_EQ(s.mpc.f_min, d.mpc.f_min);
  EXPECT_EQ(s.mpc.f_max, d.mpc.f_max);
  EXPECT_EQ(s.mpc.state_weight, d.mpc.state_weight);
  EXPECT_EQ(s.mpc.force_weight, d.mpc.force_weight);
  EXPECT_EQ(s.mpc.mu, d.mpc.mu);
  EXPECT_EQ(s.gait.period, d.gait.period);
  EXPECT_EQ(s.gait.duty, d.gait.duty);
  EXPECT_EQ(s.mpc.height_integral_gain, d.mpc.height_integral_gain);
  EXPECT_EQ(s.mpc.height_integral_limit, d.mpc.height_integral_limit);
  EXPECT_EQ(s.mpc.reference_blend_accel, d.mpc.reference_blend_accel);
  EXPECT_EQ(s.gains.swing_kp, d.gains.swing_kp);
  EXPECT_EQ(s.posture.sit_joint, d.posture.sit_joint);
  EXPECT_EQ(s.limits.vx_max, 2.0);
  EXPECT_EQ(s.limits.vy_max, 0.8);
  EXPECT_EQ(s.limits.yaw_rate_max, 2.5);
  EXPECT_EQ(s.limits.height_min, 0.18);
  EXPECT_EQ(s.limits.height_max, 0.32);
  EXPECT_EQ(s.state_check.max_tilt, d.state_check.max_tilt);
  EXPECT_EQ(s.estimation.source, d.estimation.source);
  EXPECT_EQ(s.estimation.noise.kinematics_velocity, d.estimation.noise.kinematics_velocity);
  EXPECT_EQ(s.estimation.contact.force_on_swing, d.estimation.contact.force_on_swing);
  EXPECT_EQ(s.estimation.contact.force_gain, d.estimation.contact.force_gain);
  EXPECT_EQ(s.estimation.divergence.max_velocity_innovation,
            d.estimation.divergence.max_velocity_innovation);
  EXPECT_EQ(s.estimation.filter, d.estimation.filter);
  EXPECT_EQ(s.estimation.noise.accel_bias_walk, d.estimation.noise.accel_bias_walk);
  EXPECT_EQ(s.estimation.inekf.accel, d.estimation.inekf.accel);
  EXPECT_EQ(s.estimation.inekf.foot, d.estimation.inekf.foot);
  EXPECT_EQ(s.estimation.inekf.ahrs_heading, d.estimation.inekf.ahrs_heading);
  EXPECT_EQ(s.estimation.sensor_delay, d.estimation.sensor_delay);
  EXPECT_EQ(s.estimation.foot_contact_modulus, d.estimation.foot_contact_modulus);
}

TEST(SettingsYaml, EstimationSection) {
  ControllerSettings s;
  auto errors = ParseControllerSettings(
      "estimation:\n  source: ground_truth\n  filter: bias_kf\n  noise:\n    accel: 0.7\n"
      "  contact:\n    force_gain: [0.5, 0.5, 0.6, 0.6]\n",
      &s);
  ASSERT_TRUE(errors.empty()) << Joined(errors);
  EXPECT_EQ(s.estimation.source, estimation::Source::kGroundTruth);
  EXPECT_EQ(s.estimation.filter, estimation::Filter::kBiasKalman);
  EXPECT_EQ(s.estimation.noise.accel, 0.7);
  EXPECT_EQ(s.estimation.contact.force_gain[2], 0.6);
  errors = ParseControllerSettings("estimation:\n  source: truth\n", &s);
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_NE(
      errors[0].find("<yaml>:2: estimation.source: expected sensors or ground_truth, got 'truth'"),
      std::string::npos)
      << errors[0];
  errors = ParseControllerSettings("estimation:\n  filter: ukf\n", &s);
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_NE(errors[0].find("estimation.filter: expected kf, bias_kf or inekf, got 'ukf'"),
            std::string::npos)
      << errors[0];
  errors = ParseControllerSettings(
      "estimation:\n  filter: inekf\n  inekf:\n    gyro: 2.0e-3\n    ahrs_tilt: 0.01\n", &s);
  EXPECT_TRUE(errors.empty()) << errors[0];
  EXPECT_EQ(s.estimation.filter, estimation::Filter::kInvariant);
  EXPECT_EQ(s.estimation.inekf.gyro, 2.0e-3);
  EXPECT_EQ(s.estimation.inekf.ahrs_tilt, 0.01);
}

TEST(SettingsYaml, ValuesAreApplied) {
  ControllerSettings s;
  const auto errors = ParseControllerSettings(
      "mpc:\n  mu: 0.6\n  horizon_steps: 16\n  force_weight: [1e-4, 1e-4, 2e-4]\n"
      "gait:\n  period:\n    bound: 0.3\n  duty:\n    pronk: 0.7\n  use_contact_sensing: false\n",
      &s);
  ASSERT_TRUE(errors.empty()) << Joined(errors);
  EXPECT_EQ(s.gait.duty[static_cast<int>(gait::GaitType::kPronk)], 0.7);
  EXPECT_EQ(s.mpc.mu, 0.6);
  EXPECT_EQ(s.mpc.horizon_steps, 16);
  EXPECT_EQ(s.mpc.force_weight.z(), 2e-4);
  EXPECT_EQ(s.gait.period[static_cast<int>(gait::GaitType::kBound)], 0.3);
  EXPECT_FALSE(s.gait.scheduler.use_contact_sensing);
}

// The QP solver's options are part of the one settings tree: set from YAML, they are
// the ones the MPC is set up with (its mpc::MpcSettings part).
TEST(SettingsYaml, SolverOptionsReachTheMpc) {
  ControllerSettings s;
  auto errors = ParseControllerSettings(
      "mpc:\n  formulation: sparse_stance\n  solver: riccati_ipm\n  eps_abs: 1.0e-5\n"
      "  eps_rel: 0\n  max_iterations: 7\n  warm_start: false\n  warm_start_shift: false\n",
      &s);
  ASSERT_TRUE(errors.empty()) << Joined(errors);
  const mpc::MpcSettings& m = s.mpc;
  EXPECT_EQ(m.formulation, mpc::Formulation::kSparseStance);
  EXPECT_EQ(m.solver, "riccati_ipm");
  EXPECT_EQ(m.eps_abs, 1e-5);
  EXPECT_EQ(m.eps_rel, 0.0);
  EXPECT_EQ(m.max_iterations, 7);
  EXPECT_FALSE(m.warm_start);
  EXPECT_FALSE(m.warm_start_shift);
  errors = ParseControllerSettings("mpc:\n  formulation: dense\n", &s);
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_NE(errors[0].find("<yaml>:2: mpc.formulation: expected condensed, sparse_all_legs or "
                           "sparse_stance, got 'dense'"),
            std::string::npos)
      << errors[0];
}

TEST(SettingsYaml, ErrorsNameLineAndField) {
  ControllerSettings s;
  const std::string text =
      "mpc:\n"                    // 1
      "  mu: lots\n"              // 2
      "  horizon: 10\n"           // 3
      "  state_weight: [1, 2]\n"  // 4
      "gait:\n"                   // 5
      "  period:\n"               // 6
      "    canter: 0.3\n"         // 7
      "  step_height: 0.5\n"      // 8
      "wheels: {}\n";             // 9
  const auto errors = ParseControllerSettings(text, &s, "x.yaml");
  EXPECT_TRUE(Contains(errors, "x.yaml:2: mpc.mu: expected a number, got 'lots'"))
      << Joined(errors);
  EXPECT_TRUE(Contains(errors, "x.yaml:3: unknown key 'mpc.horizon'")) << Joined(errors);
  EXPECT_TRUE(Contains(
      errors, "x.yaml:4: mpc.state_weight: expected a sequence of 12 numbers, got 2 elements"))
      << Joined(errors);
  EXPECT_TRUE(Contains(errors, "x.yaml:7: unknown key 'gait.period.canter'")) << Joined(errors);
  EXPECT_TRUE(Contains(errors, "x.yaml:9: unknown section 'wheels'")) << Joined(errors);
  // A well-formed but out-of-range value is reported by validation, at its line.
  EXPECT_TRUE(Contains(errors, "x.yaml:8: gait.step_height must be in [0.02, 0.15], got 0.5"))
      << Joined(errors);
  EXPECT_EQ(errors.size(), 6u) << Joined(errors);
  // Nothing applied on error.
  EXPECT_EQ(s.mpc.mu, ControllerSettings{}.mpc.mu);
}

// Every error carries a line (before: range errors had none): the field's own, else that
// of a key its bound comes from, else its section's.
TEST(SettingsYaml, RangeErrorsNameTheLineOfTheKey) {
  const model::RobotDescription a1 =
      model::RobotDescription::FromUrdfFile(QUADMPC_SOURCE_DIR "/models/a1.urdf");
  ControllerSettings s;
  const std::string text =
      "gains:\n"                      // 1
      "  stand_kp: [80, 5000, 80]\n"  // 2
      "  torque_limit: 1000\n"        // 3
      "limits:\n"                     // 4
      "  period_max: 0.25\n"          // 5  trot's default 0.28 now beyond it
      "  height_min: 0.5\n"           // 6  above height_max
      "state_check:\n"                // 7
      "  max_speed: 1.0e300\n";       // 8
  const auto errors = ParseControllerSettings(text, &s, "x.yaml", &a1);
  EXPECT_TRUE(Contains(errors, "x.yaml:2: gains.stand_kp[1] must be in [0, 1000], got 5000"))
      << Joined(errors);
  EXPECT_TRUE(Contains(errors, "x.yaml:3: gains.torque_limit must be in (0, 33.5], got 1000"))
      << Joined(errors);
  EXPECT_TRUE(Contains(errors,
                       "x.yaml:5: gait.period.trot must be in [0.2, 0.25], got 0.28 (bounds from "
                       "limits.period_min, limits.period_max)"))
      << Joined(errors);
  EXPECT_TRUE(Contains(errors, "x.yaml:6: limits.height_min must be < limits.height_max"))
      << Joined(errors);
  EXPECT_TRUE(Contains(errors, "x.yaml:8: state_check.max_speed must be in (0, 20], got 1e+300"))
      << Joined(errors);
  for (const std::string& e : errors) EXPECT_EQ(e.rfind("x.yaml:", 0), 0u) << e;
  for (const std::string& e : errors) EXPECT_NE(e.substr(0, 8), "x.yaml: ") << e;
  // Without the robot the torque limit has no bound.
  EXPECT_FALSE(Contains(ParseControllerSettings(text, &s, "x.yaml"), "torque_limit"));
}

// Before: duplicate keys were accepted, the last one winning.
TEST(SettingsYaml, DuplicateKeysAreRefused) {
  ControllerSettings s;
  const std::string text =
      "gains:\n"         // 1
      "  damp_kd: 2\n"   // 2
      "  damp_kd: 3\n"   // 3
      "gait:\n"          // 4
      "  period:\n"      // 5
      "    trot: 0.3\n"  // 6
      "    trot: 0.4\n"  // 7
      "gains: {}\n";     // 8
  const auto errors = ParseControllerSettings(text, &s, "d.yaml");
  EXPECT_TRUE(Contains(errors, "d.yaml:3: duplicate key 'gains.damp_kd' (first at line 2)"))
      << Joined(errors);
  EXPECT_TRUE(Contains(errors, "d.yaml:7: duplicate key 'gait.period.trot' (first at line 6)"))
      << Joined(errors);
  EXPECT_TRUE(Contains(errors, "d.yaml:8: duplicate key 'gains' (first at line 1)"))
      << Joined(errors);
  EXPECT_EQ(errors.size(), 3u) << Joined(errors);
  EXPECT_EQ(s.gains.damp_kd, ControllerSettings{}.gains.damp_kd);
}

// Before: a directory read as an empty file, i.e. all defaults.
TEST(SettingsYaml, ADirectoryIsRefused) {
  ControllerSettings s;
  const auto errors = LoadControllerSettings(QUADMPC_SOURCE_DIR "/deploy/config", &s);
  ASSERT_EQ(errors.size(), 1u) << Joined(errors);
  EXPECT_NE(errors[0].find("is a directory, not a YAML file"), std::string::npos) << errors[0];
}

TEST(SettingsYaml, SyntaxErrorAndMissingFile) {
  ControllerSettings s;
  EXPECT_TRUE(Contains(ParseControllerSettings("mpc: [1, 2\n", &s, "bad.yaml"), "bad.yaml:"));
  EXPECT_TRUE(Contains(ParseControllerSettings("- 1\n- 2\n", &s, "list.yaml"),
                       "list.yaml: expected a map of sections"));
  EXPECT_TRUE(Contains(LoadControllerSettings("/nonexistent/a1.yaml", &s),
                       "cannot read settings file '/nonexistent/a1.yaml'"));
  EXPECT_THROW(LoadControllerSettingsOrThrow("/nonexistent/a1.yaml"), std::runtime_error);
  EXPECT_TRUE(ParseControllerSettings("", &s).empty());
}

}  // namespace
}  // namespace quadmpc::control
