// quadmpc-sim configuration (flags, YAML, pushes) and the message conversion.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <string>

#include "sim/node/messages.h"
#include "sim/node/sim_config.h"

namespace quadmpc::sim {
namespace {

std::string WriteTemp(const std::string& name, const std::string& text) {
  const std::string path = ::testing::TempDir() + "/" + name;
  std::ofstream(path) << text;
  return path;
}

int Parse(std::vector<std::string> args, SimConfig* config) {
  args.insert(args.begin(), "quadmpc-sim");
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  return ParseCommandLine(static_cast<int>(argv.size()), argv.data(), config);
}

TEST(SimConfigTest, ParsesAPush) {
  const Push p = ParsePush("t=5.0,fy=60,duration=0.25");
  EXPECT_EQ(p.start_time, 5.0);
  EXPECT_EQ(p.duration, 0.25);
  EXPECT_EQ(p.force_W, Eigen::Vector3d(0, 60, 0));
  EXPECT_EQ(ParsePush("fx=-10, t=1").duration, 0.1) << "default duration";
}

TEST(SimConfigTest, BadPushesNameTheProblem) {
  auto message = [](const char* text) {
    try {
      (void)ParsePush(text);
    } catch (const std::invalid_argument& e) { return std::string(e.what()); }
    return std::string("no exception");
  };
  EXPECT_NE(message("t=1,fw=3").find("unknown key 'fw'"), std::string::npos);
  EXPECT_NE(message("t=abc").find("t = 'abc' is not a number"), std::string::npos);
  EXPECT_NE(message("fy=60").find("needs t=<start time>"), std::string::npos);
  EXPECT_NE(message("t=1,fy").find("'fy' is not key=value"), std::string::npos);
}

TEST(SimConfigTest, ParsesAPlatformFromFlagsAndYaml) {
  const Platform p = ParsePlatform("x_min=1.0, x_max=3.0,height=0.02");
  EXPECT_EQ(p.x_min, 1.0);
  EXPECT_EQ(p.x_max, 3.0);
  EXPECT_EQ(p.height, 0.02);
  auto message = [](const char* text) {
    try {
      (void)ParsePlatform(text);
    } catch (const std::invalid_argument& e) { return std::string(e.what()); }
    return std::string("no exception");
  };
  EXPECT_NE(message("x_min=1,x_max=3").find("needs x_min, x_max and height"), std::string::npos);
  EXPECT_NE(message("x_min=1,x_max=3,h=2").find("unknown key 'h' (keys x_min, x_max, height)"),
            std::string::npos);
  EXPECT_NE(message("x_min=1,x_max=far,height=0.02").find("x_max = 'far' is not a number"),
            std::string::npos);

  SimConfig c;
  EXPECT_FALSE(c.plant.platform.enabled()) << "off by default";
  ASSERT_EQ(Parse({"--platform", "x_min=1.0,x_max=3.0,height=0.02", "--urdf", "/x.urdf"}, &c), -1);
  EXPECT_TRUE(c.plant.platform.enabled());
  EXPECT_EQ(c.plant.platform.x_max, 3.0);
  const std::string yaml =
      WriteTemp("platform.yaml", "rate: 500\nplatform: {x_min: -3, x_max: -1, height: 0.03}\n");
  SimConfig y;
  ASSERT_EQ(Parse({"--config", yaml, "--urdf", "/x.urdf"}, &y), -1);
  EXPECT_EQ(y.plant.platform.x_min, -3.0);
  EXPECT_EQ(y.plant.platform.height, 0.03);
  const std::string bad =
      WriteTemp("platform_bad.yaml", "\nplatform: \"x_min=0,x_max=2,height=0.02\"\n");
  SimConfig b;
  ApplyYamlFile(bad, &b);
  b.plant.urdf_path = "/x.urdf";
  ASSERT_EQ(b.Validate().size(), 1u);
  EXPECT_EQ(WithSourceLine(b, b.Validate()[0]),
            bad + ":2: platform [0, 2] m must keep 0.35 m from x = 0, where the robot starts");
  EXPECT_EQ(Parse({"--platform", "x_min=1,x_max=3", "--urdf", "/x.urdf"}, &b), 2);
}

TEST(SimConfigTest, FlagsOverrideYamlWhichOverridesDefaults) {
  const std::string yaml = WriteTemp(
      "sim_ok.yaml",
      "rate: 250\nstep: 0.0004\nmode: realtime\nstart_pose: lying\nfriction: 0.5\nduration: 3\n"
      "pushes:\n  - {t: 1.0, fy: 60, duration: 0.2}\n  - \"t=2,fx=-5\"\ndomain: 7\nprofile: "
      "loopback\n");
  SimConfig c;
  ASSERT_EQ(
      Parse({"--config", yaml, "--friction", "0.9", "--push", "t=3,fz=10", "--urdf", "/x/a1.urdf"},
            &c),
      -1);
  EXPECT_EQ(c.rate, 250.0);
  EXPECT_EQ(c.plant.step_size, 0.0004);
  EXPECT_EQ(c.mode, SteppingMode::kRealTime);
  EXPECT_EQ(c.start_pose, StartPose::kLying);
  EXPECT_EQ(c.plant.friction_coefficient, 0.9);
  EXPECT_EQ(c.duration, 3.0);
  ASSERT_EQ(c.plant.pushes.size(), 3u);
  EXPECT_EQ(c.plant.pushes[0].duration, 0.2);
  EXPECT_EQ(c.plant.pushes[1].force_W.x(), -5.0);
  EXPECT_EQ(c.plant.pushes[2].force_W.z(), 10.0);
  EXPECT_EQ(c.dds.domain, 7);
  EXPECT_EQ(c.dds.profile, "loopback");
  EXPECT_EQ(c.plant.urdf_path, "/x/a1.urdf");
  EXPECT_EQ(c.steps_per_period(), 10);
}

TEST(SimConfigTest, UnknownYamlKeysAreRejected) {
  const std::string yaml = WriteTemp("sim_bad.yaml", "rate: 500\nfriktion: 0.5\n");
  SimConfig c;
  try {
    ApplyYamlFile(yaml, &c);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("unknown key 'friktion'"), std::string::npos) << e.what();
  }
  EXPECT_EQ(Parse({"--config", yaml}, &c), 2);
}

std::string YamlError(const std::string& name, const std::string& text) {
  SimConfig c;
  try {
    ApplyYamlFile(WriteTemp(name, text), &c);
  } catch (const std::runtime_error& e) { return e.what(); }
  return "no error";
}

// Before: duplicate keys accepted (the last won), "bad conversion" without the key's
// value, a directory reported as "basic_filebuf::underflow error".
TEST(SimConfigTest, YamlErrorsNameFileLineAndKey) {
  EXPECT_NE(YamlError("dup.yaml", "rate: 500\nfriction: 0.8\nrate: 250\n")
                .find("dup.yaml:3: duplicate key 'rate' (first at line 1)"),
            std::string::npos);
  EXPECT_NE(YamlError("type.yaml", "step: 0.0005\nrate: fast\n")
                .find("type.yaml:2: key 'rate': expected a number, got 'fast'"),
            std::string::npos)
      << YamlError("type.yaml", "step: 0.0005\nrate: fast\n");
  EXPECT_NE(
      YamlError("unknown.yaml", "\nfriktion: 0.5\n").find("unknown.yaml:2: unknown key 'friktion'"),
      std::string::npos);
  SimConfig c;
  try {
    ApplyYamlFile(::testing::TempDir(), &c);
    FAIL() << "a directory was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("is a directory, not a sim config file"),
              std::string::npos)
        << e.what();
  }
  EXPECT_EQ(Parse({"--config", ::testing::TempDir()}, &c), 2);
}

// Validation errors about a key the file set carry its line (not when a flag replaced it).
TEST(SimConfigTest, RangeErrorsCarryTheLineOfTheirKey) {
  const std::string yaml = WriteTemp("range.yaml", "step: 0.0005\n\nrate: -5\n");
  SimConfig c;
  ApplyYamlFile(yaml, &c);
  c.plant.urdf_path = "/x.urdf";
  const std::vector<std::string> errors = c.Validate();
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(WithSourceLine(c, errors[0]), yaml + ":3: rate must be in (0, 10000] Hz, got -5");
  c.source_lines.erase("rate");  // as when --rate replaces it
  EXPECT_EQ(WithSourceLine(c, errors[0]), "rate must be in (0, 10000] Hz, got -5");
  EXPECT_EQ(Parse({"--config", yaml, "--urdf", "/x.urdf"}, &c), 2);
}

// Before: a 1e9 N push was passed on to the plant.
TEST(SimConfigTest, PushesAreBounded) {
  SimConfig c;
  c.plant.urdf_path = "/x.urdf";
  c.plant.pushes.push_back(ParsePush("t=1,fy=1e9"));
  ASSERT_EQ(c.Validate().size(), 1u);
  EXPECT_EQ(c.Validate()[0], "pushes[0] force |(0, 1e+09, 0)| = 1e+09 N must be <= 1000 N");
  c.plant.pushes[0] = ParsePush("t=1,fx=600,fy=800");  // |f| = 1000 N: the bound itself
  EXPECT_TRUE(c.Validate().empty());
  c.plant.pushes[0] = ParsePush("t=1,fy=50,duration=60");
  EXPECT_EQ(c.Validate()[0], "pushes[0].duration must be <= 10 s, got 60");
  EXPECT_EQ(Parse({"--push", "t=1,fx=1e9", "--urdf", "/x.urdf"}, &c), 2);
}

TEST(SimConfigTest, ValidateNamesEachBadField) {
  SimConfig c;
  c.plant.urdf_path = "/x.urdf";
  EXPECT_TRUE(c.Validate().empty());
  EXPECT_EQ(c.steps_per_period(), 4);
  auto first_error = [](const SimConfig& config) {
    const auto errors = config.Validate();
    return errors.empty() ? std::string() : errors[0];
  };
  SimConfig bad = c;
  bad.rate = 300;  // 1 / (300 * 0.0005) = 6.67 steps
  EXPECT_NE(first_error(bad).find("rate 300 Hz is not a whole number of steps"), std::string::npos);
  bad = c;
  bad.rate = -1;
  EXPECT_NE(first_error(bad).find("rate must be in (0, 10000] Hz, got -1"), std::string::npos);
  bad = c;
  bad.command_timeout = 0;
  EXPECT_NE(first_error(bad).find("command_timeout must be > 0"), std::string::npos);
  bad = c;
  bad.duration = -2;
  EXPECT_NE(first_error(bad).find("duration must be >= 0"), std::string::npos);
  bad = c;
  bad.status_period = -1;
  EXPECT_NE(first_error(bad).find("status_period must be >= 0"), std::string::npos);
  bad = c;
  bad.dds.domain = 500;
  EXPECT_NE(first_error(bad).find("domain must be in [0, 232], got 500"), std::string::npos);
  bad = c;
  bad.plant.friction_coefficient = -1;
  EXPECT_NE(first_error(bad).find("friction_coefficient"), std::string::npos);
  EXPECT_EQ(Parse({"--rate", "300", "--urdf", "/x.urdf"}, &c), 2);
  EXPECT_EQ(Parse({"--mode", "sometimes"}, &c), 2);
}

TEST(SimConfigTest, WatchdogDefaultsPerModeAndRealTimeScheduling) {
  SimConfig lock_step;
  ASSERT_EQ(Parse({"--urdf", "/x.urdf"}, &lock_step), -1);
  EXPECT_EQ(lock_step.plant_settings().watchdog_timeout, 0.05) << "lock-step: the plant's default";
  EXPECT_FALSE(lock_step.scheduling.any());
  SimConfig real_time;
  ASSERT_EQ(Parse({"--urdf", "/x.urdf", "--mode", "realtime"}, &real_time), -1);
  EXPECT_EQ(real_time.plant_settings().watchdog_timeout, kRealTimeWatchdogTimeout);
  EXPECT_GE(kRealTimeWatchdogTimeout, 0.06) << "rides through a 60 ms stall";

  const std::string yaml = WriteTemp("sim_rt.yaml",
                                     "mode: realtime\nwatchdog_timeout: 0.1\nrt_priority: 70\n"
                                     "mlockall: true\ncpu: 1\n");
  SimConfig c;
  ASSERT_EQ(Parse({"--config", yaml, "--urdf", "/x.urdf"}, &c), -1);
  EXPECT_EQ(c.plant_settings().watchdog_timeout, 0.1);
  EXPECT_EQ(c.scheduling.priority, 70);
  EXPECT_TRUE(c.scheduling.lock_memory);
  EXPECT_EQ(c.scheduling.cpu, 1);
  ASSERT_EQ(Parse({"--config", yaml, "--urdf", "/x.urdf", "--watchdog-timeout", "0.3",
                   "--rt-priority", "20", "--cpu", "0"},
                  &c),
            -1);
  EXPECT_EQ(c.plant_settings().watchdog_timeout, 0.3) << "flags override the file";
  EXPECT_EQ(c.scheduling.priority, 20);
  EXPECT_EQ(c.scheduling.cpu, 0);

  SimConfig bad = real_time;
  bad.watchdog_timeout = 0.0;
  bad.scheduling.priority = 100;
  const std::vector<std::string> e = bad.Validate();
  ASSERT_EQ(e.size(), 2u);
  EXPECT_NE(e[0].find("watchdog_timeout must be > 0, got 0"), std::string::npos) << e[0];
  EXPECT_NE(e[1].find("rt_priority must be in [0, 99] (0 = off), got 100"), std::string::npos)
      << e[1];
}

TEST(SimConfigTest, SensorSettingsFromYamlAndFlags) {
  const std::string yaml = WriteTemp(
      "sim_sensors.yaml",
      "sensor_noise: off\nsensor_delay: 0\nsensor_seed: 42\ntilt_noise: 0.003\nfoot_force_gain: 7\n"
      "foot_force_along_calf: off\nencoder_resolution: 0\n");
  SimConfig c;
  ASSERT_EQ(Parse({"--config", yaml, "--urdf", "/x.urdf"}, &c), -1);
  EXPECT_FALSE(c.sensors.noise);
  EXPECT_EQ(c.sensors.delay_periods, 0);
  EXPECT_EQ(c.sensors.seed, 42u);
  EXPECT_EQ(c.sensors.tilt_noise, 0.003);
  EXPECT_EQ(c.sensors.foot_force_gain, 7.0);
  EXPECT_FALSE(c.sensors.foot_force_along_calf);
  EXPECT_EQ(c.sensors.encoder_resolution, 0.0);
  EXPECT_EQ(c.sensors.gyro_noise_density, SensorSettings{}.gyro_noise_density)
      << "untouched: the default";
  SimConfig f;
  ASSERT_EQ(Parse({"--config",
                   yaml,
                   "--urdf",
                   "/x.urdf",
                   "--sensor-noise",
                   "on",
                   "--sensor-delay",
                   "2",
                   "--sensor-seed",
                   "9",
                   "--tilt-noise",
                   "0.004",
                   "--foot-force-along-calf",
                   "on",
                   "--gyro-noise-density",
                   "3e-4",
                   "--foot-force-gain-spread",
                   "0.2",
                   "--imu-stuck-at",
                   "4.5"},
                  &f),
            -1);
  EXPECT_TRUE(f.sensors.noise) << "flags override the file";
  EXPECT_EQ(f.sensors.delay_periods, 2);
  EXPECT_EQ(f.sensors.seed, 9u);
  EXPECT_EQ(f.sensors.tilt_noise, 0.004);
  EXPECT_TRUE(f.sensors.foot_force_along_calf);
  EXPECT_EQ(f.sensors.gyro_noise_density, 3e-4);
  EXPECT_EQ(f.sensors.foot_force_gain_spread, 0.2);
  EXPECT_EQ(f.sensors.imu_stuck_at, 4.5);
  EXPECT_EQ(f.sensors.foot_force_gain, 7.0) << "from the file";
  SimConfig d;
  ASSERT_EQ(Parse({"--urdf", "/x.urdf"}, &d), -1);
  EXPECT_TRUE(d.sensors.noise) << "noise on by default";
  EXPECT_EQ(d.sensors.delay_periods, 1) << "one period late by default";
  EXPECT_EQ(d.sensors.seed, 1u) << "a fixed seed by default: runs repeat";
  EXPECT_LT(d.sensors.imu_stuck_at, 0.0) << "no stuck IMU by default";
  EXPECT_EQ(Parse({"--sensor-noise", "loud", "--urdf", "/x.urdf"}, &d), 2);
  EXPECT_EQ(Parse({"--sensor-delay", "11", "--urdf", "/x.urdf"}, &d), 2);
  EXPECT_EQ(Parse({"--torque-noise", "-1", "--urdf", "/x.urdf"}, &d), 2);
}

TEST(SimConfigTest, SensorErrorsNameFileLineAndKey) {
  const std::string yaml = WriteTemp(
      "sensors_range.yaml", "sensor_delay: 11\nfoot_force_gain_spread: 0.9\nfoot_force_gain: 0\n");
  SimConfig c;
  ApplyYamlFile(yaml, &c);
  c.plant.urdf_path = "/x.urdf";
  const std::vector<std::string> errors = c.Validate();
  ASSERT_EQ(errors.size(), 3u);
  EXPECT_EQ(WithSourceLine(c, errors[0]),
            yaml + ":1: sensor_delay must be in [0, 10] periods, got 11");
  EXPECT_EQ(WithSourceLine(c, errors[1]), yaml + ":3: foot_force_gain must be in (0, 1000], got 0");
  EXPECT_EQ(WithSourceLine(c, errors[2]),
            yaml + ":2: foot_force_gain_spread must be in [0, 0.5], got 0.9")
      << "not the line of foot_force_gain, a prefix of its name";
  EXPECT_NE(
      YamlError("noise.yaml", "\nsensor_noise: maybe\n")
          .find("noise.yaml:2: key 'sensor_noise': sensor_noise must be on or off, got 'maybe'"),
      std::string::npos)
      << YamlError("noise.yaml", "\nsensor_noise: maybe\n");
  EXPECT_NE(YamlError("delay.yaml", "sensor_delay: 1.5\n")
                .find("delay.yaml:1: key 'sensor_delay': expected an integer, got '1.5'"),
            std::string::npos)
      << YamlError("delay.yaml", "sensor_delay: 1.5\n");
  EXPECT_NE(YamlError("seed.yaml", "sensor_seed: -1\n")
                .find("seed.yaml:1: key 'sensor_seed': expected a non-negative integer"),
            std::string::npos)
      << YamlError("seed.yaml", "sensor_seed: -1\n");
  EXPECT_NE(YamlError("gyro.yaml", "gyro_noise_density: lots\n")
                .find("gyro.yaml:1: key 'gyro_noise_density': expected a number, got 'lots'"),
            std::string::npos);
  // A flag replaces the file's value: its error is not the file's.
  SimConfig f;
  ASSERT_EQ(Parse({"--config", yaml, "--urdf", "/x.urdf", "--foot-force-gain-spread", "0.7",
                   "--sensor-delay", "0", "--foot-force-gain", "1"},
                  &f),
            2);
  ASSERT_EQ(f.Validate().size(), 1u);
  EXPECT_EQ(WithSourceLine(f, f.Validate()[0]),
            "foot_force_gain_spread must be in [0, 0.5], got 0.7");
}

TEST(SimMessagesTest, SensorStateCarriesEveryMeasurementField) {
  SensorMeasurement s;
  s.imu_quat_WI = Eigen::Quaterniond(0.5, -0.5, 0.5, 0.5);
  s.imu_gyro_B = {1, 2, 3};
  s.imu_accel_B = {4, 5, 6};
  for (int j = 0; j < kNumJoints; ++j) {
    s.q[j] = j;
    s.qd[j] = 100 + j;
    s.tau_est[j] = 200 + j;
  }
  s.foot_force_raw = {-7, 150, 151, 152};
  StateHeader h{42, 0xabcdu, 1, 2, 3};
  msg::SensorState m;
  ToSensorState(s, 1.25, h, &m);
  EXPECT_EQ(m.seq(), 42u);
  EXPECT_EQ(m.stamp(), 1.25);
  EXPECT_EQ(m.sim_session(), 0xabcdu);
  EXPECT_EQ(m.imu_orientation(), (std::array<double, 4>{0.5, -0.5, 0.5, 0.5})) << "w, x, y, z";
  EXPECT_EQ(m.imu_gyro(), (std::array<double, 3>{1, 2, 3}));
  EXPECT_EQ(m.imu_accel(), (std::array<double, 3>{4, 5, 6}));
  EXPECT_EQ(m.q()[11], 11.0);
  EXPECT_EQ(m.qd()[3], 103.0);
  EXPECT_EQ(m.tau_est()[7], 207.0);
  EXPECT_EQ(m.foot_force_raw(), (std::array<double, 4>{-7, 150, 151, 152}));
  EXPECT_EQ(m.missed_commands(), 1u);
  EXPECT_EQ(m.rejected_commands(), 2u);
  EXPECT_EQ(m.watchdog_trips(), 3u);
}

TEST(SimMessagesTest, RobotStateCarriesEverySampleField) {
  PlantSample s;
  s.time = 1.25;
  s.p_WB = {1, 2, 3};
  s.quat_WB = Eigen::Quaterniond(0.5, 0.5, -0.5, 0.5);
  s.v_WB_W = {4, 5, 6};
  s.w_WB_W = {7, 8, 9};
  s.w_WB_B = {10, 11, 12};
  for (int j = 0; j < kNumJoints; ++j) {
    s.q[j] = j;
    s.qd[j] = 100 + j;
    s.tau[j] = 200 + j;
  }
  s.foot_contact = {true, false, true, false};
  s.foot_normal_force = {1, 0, 3, 0};
  s.imu_gyro_B = {13, 14, 15};
  s.imu_accel_B = {16, 17, 18};
  StateHeader h{42, 0xabcdu, 1, 2, 3};
  msg::RobotState m;
  ToRobotState(s, h, &m);
  EXPECT_EQ(m.seq(), 42u);
  EXPECT_EQ(m.stamp(), 1.25);
  EXPECT_EQ(m.sim_session(), 0xabcdu);
  EXPECT_EQ(m.position()[2], 3.0);
  EXPECT_EQ(m.orientation()[0], 0.5);
  EXPECT_EQ(m.orientation()[2], -0.5);
  EXPECT_EQ(m.linear_velocity()[1], 5.0);
  EXPECT_EQ(m.angular_velocity_world()[2], 9.0);
  EXPECT_EQ(m.angular_velocity_body()[0], 10.0);
  EXPECT_EQ(m.q()[11], 11.0);
  EXPECT_EQ(m.qd()[3], 103.0);
  EXPECT_EQ(m.tau()[7], 207.0);
  EXPECT_TRUE(m.foot_contact()[2]);
  EXPECT_FALSE(m.foot_contact()[3]);
  EXPECT_EQ(m.foot_normal_force()[2], 3.0);
  EXPECT_EQ(m.imu_gyro()[1], 14.0);
  EXPECT_EQ(m.imu_accel()[2], 18.0);
  EXPECT_EQ(m.missed_commands(), 1u);
  EXPECT_EQ(m.rejected_commands(), 2u);
  EXPECT_EQ(m.watchdog_trips(), 3u);

  msg::JointCommand c;
  for (int j = 0; j < kNumJoints; ++j) {
    c.tau_ff()[j] = j;
    c.q_des()[j] = 10 + j;
    c.qd_des()[j] = 20 + j;
    c.kp()[j] = 30 + j;
    c.kd()[j] = 40 + j;
  }
  MotorCommand mc;
  FromJointCommand(c, &mc);
  EXPECT_EQ(mc.tau_ff[5], 5.0);
  EXPECT_EQ(mc.q_des[5], 15.0);
  EXPECT_EQ(mc.qd_des[5], 25.0);
  EXPECT_EQ(mc.kp[11], 41.0);
  EXPECT_EQ(mc.kd[0], 40.0);
}

}  // namespace
}  // namespace quadmpc::sim

namespace quadmpc::sim {
namespace {

TEST(SimConfigTest, TheExampleConfigIsValid) {
  SimConfig c;
  ApplyYamlFile(QUADMPC_SOURCE_DIR "/sim/sim.example.yaml", &c);
  c.plant.urdf_path = "/x.urdf";
  EXPECT_TRUE(c.Validate().empty());
  EXPECT_EQ(c.plant.pushes.size(), 2u);
  EXPECT_EQ(c.plant.pushes[1].force_W.x(), -40.0);
  // The file shows the sensor model's defaults.
  const SensorSettings d;
  EXPECT_EQ(c.source_lines.count("sensor_noise"), 1u);
  EXPECT_EQ(c.sensors.noise, d.noise);
  EXPECT_EQ(c.sensors.delay_periods, d.delay_periods);
  EXPECT_EQ(c.sensors.seed, d.seed);
  EXPECT_EQ(c.sensors.gyro_noise_density, d.gyro_noise_density);
  EXPECT_EQ(c.sensors.gyro_bias_random_walk, d.gyro_bias_random_walk);
  EXPECT_EQ(c.sensors.gyro_bias_initial, d.gyro_bias_initial);
  EXPECT_EQ(c.sensors.accel_noise_density, d.accel_noise_density);
  EXPECT_EQ(c.sensors.accel_bias_random_walk, d.accel_bias_random_walk);
  EXPECT_EQ(c.sensors.accel_bias_initial, d.accel_bias_initial);
  EXPECT_EQ(c.sensors.tilt_noise, d.tilt_noise);
  EXPECT_EQ(c.sensors.yaw_drift_rate, d.yaw_drift_rate);
  EXPECT_EQ(c.sensors.yaw_random_walk, d.yaw_random_walk);
  EXPECT_EQ(c.sensors.encoder_resolution, d.encoder_resolution);
  EXPECT_EQ(c.sensors.torque_noise, d.torque_noise);
  EXPECT_EQ(c.sensors.foot_force_gain, d.foot_force_gain);
  EXPECT_EQ(c.sensors.foot_force_gain_spread, d.foot_force_gain_spread);
  EXPECT_EQ(c.sensors.foot_force_offset, d.foot_force_offset);
  EXPECT_EQ(c.sensors.foot_force_noise, d.foot_force_noise);
  EXPECT_EQ(c.sensors.foot_force_along_calf, d.foot_force_along_calf);
  EXPECT_EQ(c.sensors.imu_stuck_at, d.imu_stuck_at);
}

}  // namespace
}  // namespace quadmpc::sim
