// The sensor model alone, on synthetic ground truth: noise and bias statistics against
// their settings, AHRS yaw drift with accurate roll and pitch, encoder quantization and
// finite differences, the foot force sensor's offset, gain and calf-angle dependence, the
// delay line, seeds, perfect sensors, settings validation and allocation-free Measure().
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <stdexcept>
#include <string>
#include <vector>

#include "sim/sensors/sensor_model.h"
#include "tests/support/alloc_counter.h"

namespace quadmpc::sim {
namespace {

constexpr double kPeriod = 0.002;  // 500 Hz

/// A standing robot: tilted trunk, joints at the stand pose, calves vertical above the feet.
PlantSample Truth(int k = 0) {
  PlantSample s;
  s.time = k * kPeriod;
  s.imu_quat_WI = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()) *
                  Eigen::AngleAxisd(-0.05, Eigen::Vector3d::UnitY()) *
                  Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitX());
  s.imu_gyro_B = Eigen::Vector3d(0.01, -0.02, 0.03);
  s.imu_accel_B = Eigen::Vector3d(0.2, -0.1, 9.81);
  for (int j = 0; j < kNumJoints; ++j) {
    s.q[j] = 0.1 * j - 0.5;
    s.qd[j] = 0.01 * j;
    s.tau[j] = 1.5 - 0.25 * j;
  }
  for (int leg = 0; leg < kNumLegs; ++leg) {
    s.foot_normal_force[leg] = 30.0 + leg;
    s.p_WF[leg] = Eigen::Vector3d(0.2 * leg, 0.1, 0.02);
    s.p_WK[leg] = s.p_WF[leg] + Eigen::Vector3d(0, 0, 0.2);
  }
  return s;
}

SensorSettings Settings() { return SensorSettings{}; }

struct Stats {
  double mean = 0.0;
  double std = 0.0;
};
Stats Of(const std::vector<double>& v) {
  Stats s;
  for (double x : v) s.mean += x;
  s.mean /= static_cast<double>(v.size());
  for (double x : v) s.std += (x - s.mean) * (x - s.mean);
  s.std = std::sqrt(s.std / static_cast<double>(v.size() - 1));
  return s;
}

/// Yaw of R (Z-Y-X) [rad].
double Yaw(const Eigen::Quaterniond& q) {
  const Eigen::Matrix3d R = q.toRotationMatrix();
  return std::atan2(R(1, 0), R(0, 0));
}
/// Angle between the gravity directions two orientations see in their body frames [rad].
double TiltError(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  const Eigen::Vector3d ga = a.conjugate() * Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d gb = b.conjugate() * Eigen::Vector3d::UnitZ();
  return std::atan2(ga.cross(gb).norm(), ga.dot(gb));
}

TEST(SensorModelTest, WithoutNoiseEveryValueIsExact) {
  SensorSettings settings = Settings();
  settings.noise = false;
  settings.delay_periods = 0;
  SensorModel model(settings, kPeriod);
  for (int k = 0; k < 50; ++k) {
    PlantSample t = Truth(k);
    t.q *= 1.0 + 1e-3 * k;  // not on any encoder step
    t.foot_normal_force[1] = 12.345678 * k;
    t.p_WK[2] = t.p_WF[2] + Eigen::Vector3d(0.1, 0, 0.1);  // a tilted calf: not projected
    const SensorMeasurement& m = model.Measure(t);
    ASSERT_EQ(m.imu_quat_WI.coeffs(), t.imu_quat_WI.coeffs());
    ASSERT_EQ(m.imu_gyro_B, t.imu_gyro_B);
    ASSERT_EQ(m.imu_accel_B, t.imu_accel_B);
    ASSERT_EQ(m.q, t.q);
    ASSERT_EQ(m.qd, t.qd);
    ASSERT_EQ(m.tau_est, t.tau);
    ASSERT_EQ(m.foot_force_raw, SensorSettings{}.foot_force_gain * t.foot_normal_force)
        << "raw = the nominal gain × the true normal force";
  }
  EXPECT_EQ(model.foot_force_gain(), Eigen::Vector4d::Ones());
  EXPECT_EQ(model.foot_force_offset(), Eigen::Vector4d::Zero());
}

TEST(SensorModelTest, DelaysByTheSetNumberOfPeriodsAndTheFirstCarriesItsOwn) {
  for (const int delay : {0, 1, 3}) {
    SCOPED_TRACE("delay " + std::to_string(delay));
    SensorSettings settings = Settings();
    settings.noise = false;
    settings.delay_periods = delay;
    SensorModel model(settings, kPeriod);
    for (int k = 0; k < 20; ++k) {
      PlantSample t = Truth(k);
      t.q[0] = k;  // tags the period
      const SensorMeasurement& m = model.Measure(t);
      EXPECT_EQ(m.q[0], std::max(k - delay, 0)) << "period " << k;
    }
  }
  // The default: one period, with noise too.
  EXPECT_EQ(Settings().delay_periods, 1);
  SensorModel noisy(Settings(), kPeriod);
  PlantSample t = Truth();
  t.q[5] = 0.25;
  (void)noisy.Measure(t);
  t.q[5] = -0.75;
  EXPECT_NEAR(noisy.Measure(t).q[5], 0.25, 1e-4) << "period 1 carries period 0";
  EXPECT_NEAR(noisy.Measure(t).q[5], -0.75, 1e-4);
}

TEST(SensorModelTest, ImuWhiteNoiseHasTheSetDensity) {
  // No bias: the error is white noise of std density * sqrt(rate).
  SensorSettings settings = Settings();
  settings.delay_periods = 0;
  settings.gyro_bias_initial = settings.gyro_bias_random_walk = 0.0;
  settings.accel_bias_initial = settings.accel_bias_random_walk = 0.0;
  SensorModel model(settings, kPeriod);
  const PlantSample t = Truth();
  constexpr int kSamples = 20000;
  std::vector<std::vector<double>> gyro(3), accel(3), tau(1);
  for (int k = 0; k < kSamples; ++k) {
    const SensorMeasurement& m = model.Measure(t);
    for (int a = 0; a < 3; ++a) {
      gyro[a].push_back(m.imu_gyro_B[a] - t.imu_gyro_B[a]);
      accel[a].push_back(m.imu_accel_B[a] - t.imu_accel_B[a]);
    }
    tau[0].push_back(m.tau_est[7] - t.tau[7]);
  }
  // The std of a std estimate is std / sqrt(2 n) = 0.5 %: 3 % is 6 sigma.
  const double gyro_std = settings.gyro_noise_density / std::sqrt(kPeriod);
  const double accel_std = settings.accel_noise_density / std::sqrt(kPeriod);
  for (int a = 0; a < 3; ++a) {
    const Stats g = Of(gyro[a]), f = Of(accel[a]);
    EXPECT_NEAR(g.std, gyro_std, 0.03 * gyro_std) << "gyro axis " << a;
    EXPECT_NEAR(g.mean, 0.0, 6 * gyro_std / std::sqrt(kSamples)) << "gyro axis " << a;
    EXPECT_NEAR(f.std, accel_std, 0.03 * accel_std) << "accel axis " << a;
    EXPECT_NEAR(f.mean, 0.0, 6 * accel_std / std::sqrt(kSamples)) << "accel axis " << a;
    if (a == 0) {
      std::printf("gyro noise std %.4g rad/s (setting %.4g), accel %.4g m/s^2 (setting %.4g)\n",
                  g.std, gyro_std, f.std, accel_std);
    }
  }
  const Stats torque = Of(tau[0]);
  EXPECT_NEAR(torque.std, settings.torque_noise, 0.03 * settings.torque_noise);
  EXPECT_NEAR(torque.mean, 0.0, 6 * settings.torque_noise / std::sqrt(kSamples));
}

TEST(SensorModelTest, AConstantBiasShowsInTheMeanOfTheReadings) {
  SensorSettings settings = Settings();
  settings.delay_periods = 0;
  settings.gyro_bias_random_walk = settings.accel_bias_random_walk = 0.0;
  settings.gyro_bias_initial = 0.01;
  settings.accel_bias_initial = 0.2;
  SensorModel model(settings, kPeriod);
  const PlantSample t = Truth();
  Eigen::Vector3d gyro_sum = Eigen::Vector3d::Zero(), accel_sum = Eigen::Vector3d::Zero();
  constexpr int kSamples = 20000;
  for (int k = 0; k < kSamples; ++k) {
    const SensorMeasurement& m = model.Measure(t);
    gyro_sum += m.imu_gyro_B - t.imu_gyro_B;
    accel_sum += m.imu_accel_B - t.imu_accel_B;
  }
  EXPECT_GT(model.gyro_bias().norm(), 1e-3) << "a bias was drawn";
  EXPECT_LT((gyro_sum / kSamples - model.gyro_bias()).norm(), 1e-4);
  EXPECT_LT((accel_sum / kSamples - model.accel_bias()).norm(), 2e-3);
}

TEST(SensorModelTest, BiasVarianceGrowsLinearlyWithTime) {
  // A random walk: over many seeds, var(b(t)) = walk^2 t, per axis.
  SensorSettings settings = Settings();
  settings.delay_periods = 0;
  settings.gyro_bias_initial = settings.accel_bias_initial = 0.0;
  constexpr int kSeeds = 600;
  constexpr int kShort = 250, kLong = 1000;  // periods: 0.5 s and 2 s
  std::vector<double> gyro_short, gyro_long, accel_long;
  const PlantSample t = Truth();
  for (int seed = 1; seed <= kSeeds; ++seed) {
    settings.seed = static_cast<std::uint64_t>(seed);
    SensorModel model(settings, kPeriod);
    for (int k = 0; k <= kLong; ++k) {
      (void)model.Measure(t);
      if (k == kShort) gyro_short.push_back(model.gyro_bias().x());
    }
    gyro_long.push_back(model.gyro_bias().y());
    accel_long.push_back(model.accel_bias().z());
  }
  const double var_short = std::pow(Of(gyro_short).std, 2);
  const double var_long = std::pow(Of(gyro_long).std, 2);
  const double expected_long = std::pow(settings.gyro_bias_random_walk, 2) * kLong * kPeriod;
  // The std of a variance estimate from n samples is var sqrt(2 / n) = 5.8 %.
  EXPECT_NEAR(var_long, expected_long, 0.2 * expected_long);
  EXPECT_NEAR(var_long / var_short, static_cast<double>(kLong) / kShort, 0.35 * kLong / kShort);
  const double accel_expected = std::pow(settings.accel_bias_random_walk, 2) * kLong * kPeriod;
  EXPECT_NEAR(std::pow(Of(accel_long).std, 2), accel_expected, 0.2 * accel_expected);
  std::printf("gyro bias std after 0.5 s %.3g, after 2 s %.3g rad/s (walk %.3g rad/s/rt(s))\n",
              std::sqrt(var_short), std::sqrt(var_long), settings.gyro_bias_random_walk);
}

TEST(SensorModelTest, YawDriftsWhileRollAndPitchStayAccurate) {
  SensorSettings settings = Settings();
  settings.delay_periods = 0;
  SensorModel model(settings, kPeriod);
  constexpr int kMinute = 30000;  // 60 s at 500 Hz
  double tilt_square_sum = 0.0, tilt_max = 0.0, yaw_error = 0.0;
  double tilt_first = 0.0, tilt_last = 0.0;
  for (int k = 0; k < kMinute; ++k) {
    PlantSample t = Truth(k);
    // The trunk turns and rocks: the errors must not depend on the pose.
    t.imu_quat_WI = Eigen::AngleAxisd(0.001 * k, Eigen::Vector3d::UnitZ()) *
                    Eigen::AngleAxisd(0.1 * std::sin(0.01 * k), Eigen::Vector3d::UnitX());
    const SensorMeasurement& m = model.Measure(t);
    const double tilt = TiltError(m.imu_quat_WI, t.imu_quat_WI);
    tilt_square_sum += tilt * tilt;
    tilt_max = std::max(tilt_max, tilt);
    if (k < kMinute / 10) tilt_first += tilt;
    if (k >= kMinute * 9 / 10) tilt_last += tilt;
    yaw_error = std::remainder(Yaw(m.imu_quat_WI) - Yaw(t.imu_quat_WI), 2 * M_PI);
  }
  const double drift_deg = yaw_error * 180.0 / M_PI;
  const double expected_deg = settings.yaw_drift_rate * 60.0 * 180.0 / M_PI;  // 0.5 deg
  // The random walk adds 1e-4 * sqrt(60) = 0.044 deg (1 sigma).
  EXPECT_NEAR(std::abs(drift_deg), expected_deg, 0.2) << "yaw drifts about 0.5 deg per minute";
  // The tilt noise on a rolled trunk moves the Z-Y-X yaw a little (tilt_noise * sin(roll)).
  EXPECT_NEAR(yaw_error, model.yaw_error(), 1e-3);
  // Roll and pitch: white noise of tilt_noise per axis, the tilt angle's RMS sqrt(2) of it,
  // no growth over the minute.
  const double tilt_rms = std::sqrt(tilt_square_sum / kMinute);
  EXPECT_NEAR(tilt_rms, std::sqrt(2.0) * settings.tilt_noise,
              0.05 * std::sqrt(2.0) * settings.tilt_noise);
  EXPECT_LT(tilt_max, 6 * settings.tilt_noise);
  EXPECT_NEAR(tilt_last / tilt_first, 1.0, 0.1) << "roll and pitch do not drift";
  std::printf(
      "yaw drift after 60 s %.3f deg (setting %.3f deg/min); tilt error rms %.3g rad, max %.3g "
      "rad\n",
      drift_deg, expected_deg, tilt_rms, tilt_max);
}

TEST(SensorModelTest, YawDriftSignComesFromTheSeed) {
  int positive = 0;
  for (int seed = 1; seed <= 40; ++seed) {
    SensorSettings settings = Settings();
    settings.seed = static_cast<std::uint64_t>(seed);
    const SensorModel model(settings, kPeriod);
    EXPECT_EQ(std::abs(model.yaw_drift_rate()), settings.yaw_drift_rate);
    positive += model.yaw_drift_rate() > 0;
  }
  EXPECT_GT(positive, 5);
  EXPECT_LT(positive, 35);
}

TEST(SensorModelTest, EncodersAreQuantizedAndQdIsTheirFiniteDifference) {
  SensorSettings settings = Settings();
  settings.delay_periods = 0;
  SensorModel model(settings, kPeriod);
  const double step = settings.encoder_resolution;
  JointVector previous = JointVector::Zero();
  std::vector<double> levels;
  for (int k = 0; k < 2000; ++k) {
    PlantSample t = Truth(k);
    for (int j = 0; j < kNumJoints; ++j)
      t.q[j] = 0.3 + 0.05 * j + 1.3e-5 * k + 0.01 * std::sin(0.003 * k * (j + 1));
    const SensorMeasurement& m = model.Measure(t);
    for (int j = 0; j < kNumJoints; ++j) {
      const double steps = m.q[j] / step;
      ASSERT_NEAR(steps, std::round(steps), 1e-6) << "q is a whole number of encoder steps";
      ASSERT_LE(std::abs(m.q[j] - t.q[j]), 0.5 * step + 1e-12);
      if (k == 0) {
        ASSERT_EQ(m.qd[j], t.qd[j]) << "the first period has no difference: the true qd";
      } else {
        ASSERT_EQ(m.qd[j], (m.q[j] - previous[j]) / kPeriod) << "finite difference, joint " << j;
        const double qd_steps = m.qd[j] * kPeriod / step;
        ASSERT_NEAR(qd_steps, std::round(qd_steps), 1e-6) << "qd comes in steps of step / dt";
      }
    }
    previous = m.q;
    if (levels.empty() || levels.back() != m.q[0]) levels.push_back(m.q[0]);
  }
  // q[0] rises 1.3e-5 rad a period (plus a wobble): about 0.3 steps, so it sits on a level
  // for several periods and the steps show.
  EXPECT_GT(levels.size(), 100u);
  EXPECT_LT(levels.size(), 1500u);
  EXPECT_NEAR(std::abs(levels[1] - levels[0]), step, 1e-12);
}

TEST(SensorModelTest, FootForceHasOffsetGainAndReadsAlongTheCalf) {
  SensorSettings settings = Settings();
  settings.delay_periods = 0;
  settings.foot_force_noise = 0.0;
  SensorModel model(settings, kPeriod);
  auto reading = [&](double normal, double calf_angle) {
    PlantSample t = Truth();
    for (int leg = 0; leg < kNumLegs; ++leg) {
      t.foot_normal_force[leg] = normal;
      t.p_WK[leg] =
          t.p_WF[leg] + 0.2 * Eigen::Vector3d(std::sin(calf_angle), 0, std::cos(calf_angle));
    }
    return model.Measure(t).foot_force_raw;
  };
  const Eigen::Vector4d unloaded = reading(0.0, 0.0);
  const Eigen::Vector4d vertical = reading(100.0, 0.0);
  const Eigen::Vector4d slanted = reading(100.0, M_PI / 4);
  for (int leg = 0; leg < kNumLegs; ++leg) {
    SCOPED_TRACE("leg " + std::to_string(leg));
    const double o = model.foot_force_offset()[leg], g = model.foot_force_gain()[leg];
    EXPECT_EQ(unloaded[leg], std::round(o)) << "unloaded: the offset, in whole counts";
    EXPECT_EQ(vertical[leg], std::round(o + 100.0 * g));
    EXPECT_EQ(slanted[leg], std::round(o + 100.0 * g * std::cos(M_PI / 4)));
    // The calf-angle dependence, independent of the model's accessors.
    EXPECT_NEAR((slanted[leg] - unloaded[leg]) / (vertical[leg] - unloaded[leg]),
                std::cos(M_PI / 4), 0.01);
    EXPECT_NEAR(g, settings.foot_force_gain, 0.5 * settings.foot_force_gain);
  }
  EXPECT_NE(model.foot_force_offset()[0], model.foot_force_offset()[1])
      << "offsets differ per foot";
  EXPECT_NE(model.foot_force_gain()[2], model.foot_force_gain()[3]) << "gains differ per foot";

  // Over many seeds: offsets of std foot_force_offset, gains of mean foot_force_gain and
  // relative std foot_force_gain_spread.
  std::vector<double> offsets, gains;
  for (int seed = 1; seed <= 500; ++seed) {
    settings.seed = static_cast<std::uint64_t>(seed);
    const SensorModel m(settings, kPeriod);
    for (int leg = 0; leg < kNumLegs; ++leg) {
      offsets.push_back(m.foot_force_offset()[leg]);
      gains.push_back(m.foot_force_gain()[leg] / settings.foot_force_gain);
    }
  }
  EXPECT_NEAR(Of(offsets).std, settings.foot_force_offset, 0.1 * settings.foot_force_offset);
  EXPECT_NEAR(Of(offsets).mean, 0.0, 2.0);
  EXPECT_NEAR(Of(gains).mean, 1.0, 0.01);
  EXPECT_NEAR(Of(gains).std, settings.foot_force_gain_spread,
              0.1 * settings.foot_force_gain_spread);
}

TEST(SensorModelTest, FootForceNoiseAndWholeCounts) {
  SensorSettings settings = Settings();
  settings.delay_periods = 0;
  SensorModel model(settings, kPeriod);
  std::vector<double> values;
  const PlantSample t = Truth();
  for (int k = 0; k < 20000; ++k) {
    const double raw = model.Measure(t).foot_force_raw[2];
    ASSERT_EQ(raw, std::round(raw)) << "raw counts are integers";
    values.push_back(raw);
  }
  const Stats s = Of(values);
  // Rounding adds 1/12 count^2 of variance.
  const double expected_std = std::sqrt(std::pow(settings.foot_force_noise, 2) + 1.0 / 12.0);
  EXPECT_NEAR(s.std, expected_std, 0.03 * expected_std);
  const double calf_vertical = 1.0;
  EXPECT_NEAR(s.mean,
              model.foot_force_offset()[2] +
                  model.foot_force_gain()[2] * t.foot_normal_force[2] * calf_vertical,
              0.1);
  std::printf("foot force noise std %.3f counts (setting %.3f, + rounding)\n", s.std,
              settings.foot_force_noise);
}

/// Bytes of every field of a measurement, for bit-identical comparisons.
std::vector<double> Flatten(const SensorMeasurement& m) {
  std::vector<double> v(m.imu_quat_WI.coeffs().data(), m.imu_quat_WI.coeffs().data() + 4);
  v.insert(v.end(), m.imu_gyro_B.data(), m.imu_gyro_B.data() + 3);
  v.insert(v.end(), m.imu_accel_B.data(), m.imu_accel_B.data() + 3);
  v.insert(v.end(), m.q.data(), m.q.data() + kNumJoints);
  v.insert(v.end(), m.qd.data(), m.qd.data() + kNumJoints);
  v.insert(v.end(), m.tau_est.data(), m.tau_est.data() + kNumJoints);
  v.insert(v.end(), m.foot_force_raw.data(), m.foot_force_raw.data() + kNumLegs);
  return v;
}

std::vector<double> Stream(std::uint64_t seed, int periods) {
  SensorSettings settings = Settings();
  settings.seed = seed;
  SensorModel model(settings, kPeriod);
  std::vector<double> out;
  for (int k = 0; k < periods; ++k) {
    PlantSample t = Truth(k);
    t.q[3] += 1e-4 * k;
    const std::vector<double> v = Flatten(model.Measure(t));
    out.insert(out.end(), v.begin(), v.end());
  }
  return out;
}

TEST(SensorModelTest, TheSameSeedGivesABitIdenticalStreamAnotherSeedAnother) {
  const std::vector<double> a = Stream(7, 1000), b = Stream(7, 1000), c = Stream(8, 1000);
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(double)), 0)
      << "same seed: bit-identical";
  std::size_t differ = 0;
  for (std::size_t i = 0; i < a.size(); ++i) differ += a[i] != c[i];
  // Everything noisy differs; quantized q and qd may agree by chance.
  EXPECT_GT(differ, a.size() / 2) << "another seed: another stream";
}

TEST(SensorModelTest, ResetRestartsTheStream) {
  SensorModel model(Settings(), kPeriod);
  std::vector<double> first, again;
  for (int k = 0; k < 100; ++k) {
    const std::vector<double> v = Flatten(model.Measure(Truth(k)));
    first.insert(first.end(), v.begin(), v.end());
  }
  model.Reset();
  for (int k = 0; k < 100; ++k) {
    const std::vector<double> v = Flatten(model.Measure(Truth(k)));
    again.insert(again.end(), v.begin(), v.end());
  }
  EXPECT_EQ(first, again);
}

TEST(SensorModelTest, MeasureDoesNotAllocate) {
  SensorModel model(Settings(), kPeriod);
  const PlantSample t = Truth();
  for (int k = 0; k < 20; ++k) (void)model.Measure(t);
  testing::AllocationCounter counter;
  double sum = 0.0;
  for (int k = 0; k < 1000; ++k) sum += model.Measure(t).q[0];
  EXPECT_EQ(counter.count(), 0);
  EXPECT_TRUE(std::isfinite(sum));
}

TEST(SensorModelTest, AStuckImuRepeatsItsReadingBitForBitTheRestGoesOn) {
  SensorSettings settings = Settings();
  settings.imu_stuck_at = 10 * kPeriod;
  SensorModel model(settings, kPeriod);
  SensorModel healthy(Settings(), kPeriod);
  SensorMeasurement frozen;
  for (int k = 0; k < 40; ++k) {
    PlantSample t = Truth(k);
    t.imu_gyro_B.x() += 0.1 * k;  // the truth moves on
    const SensorMeasurement m = model.Measure(t);
    const SensorMeasurement& h = healthy.Measure(t);
    EXPECT_EQ(m.q, h.q) << "the encoders are not affected, the random stream neither";
    EXPECT_EQ(m.foot_force_raw, h.foot_force_raw);
    // Delay 1: sample k carries the measurement of period k - 1.
    if (k - 1 < 10) {
      EXPECT_EQ(m.imu_gyro_B, h.imu_gyro_B) << k;
      frozen = m;
    } else {
      EXPECT_EQ(m.imu_gyro_B, frozen.imu_gyro_B) << k;
      EXPECT_EQ(m.imu_accel_B, frozen.imu_accel_B) << k;
      EXPECT_EQ(m.imu_quat_WI.coeffs(), frozen.imu_quat_WI.coeffs()) << k;
    }
  }
  EXPECT_NE(settings.Describe().find("IMU stuck from t=0.020 s"), std::string::npos)
      << settings.Describe();
}

TEST(SensorModelTest, EveryBadSettingHasItsMessage) {
  struct Case {
    void (*spoil)(SensorSettings&);
    const char* message;
  };
  const Case cases[] = {
      {[](SensorSettings& s) { s.delay_periods = 11; },
       "sensor_delay must be in [0, 10] periods, got 11"},
      {[](SensorSettings& s) { s.delay_periods = -1; },
       "sensor_delay must be in [0, 10] periods, got -1"},
      {[](SensorSettings& s) { s.gyro_noise_density = -1e-4; },
       "gyro_noise_density must be in [0, 0.01], got -0.0001"},
      {[](SensorSettings& s) { s.gyro_bias_random_walk = NAN; },
       "gyro_bias_random_walk must be in [0, 0.01], got nan"},
      {[](SensorSettings& s) { s.gyro_bias_initial = 1; },
       "gyro_bias_initial must be in [0, 0.1], got 1"},
      {[](SensorSettings& s) { s.accel_noise_density = 1; },
       "accel_noise_density must be in [0, 0.1], got 1"},
      {[](SensorSettings& s) { s.accel_bias_random_walk = -1; },
       "accel_bias_random_walk must be in [0, 0.1], got -1"},
      {[](SensorSettings& s) { s.accel_bias_initial = INFINITY; },
       "accel_bias_initial must be in [0, 1], got inf"},
      {[](SensorSettings& s) { s.tilt_noise = 0.2; }, "tilt_noise must be in [0, 0.1], got 0.2"},
      {[](SensorSettings& s) { s.yaw_drift_rate = -1e-3; },
       "yaw_drift_rate must be in [0, 0.01], got -0.001"},
      {[](SensorSettings& s) { s.yaw_random_walk = 0.5; },
       "yaw_random_walk must be in [0, 0.01], got 0.5"},
      {[](SensorSettings& s) { s.encoder_resolution = -1e-5; },
       "encoder_resolution must be in [0, 0.01], got -1e-05"},
      {[](SensorSettings& s) { s.torque_noise = 11; }, "torque_noise must be in [0, 10], got 11"},
      {[](SensorSettings& s) { s.foot_force_gain = 0; },
       "foot_force_gain must be in (0, 1000], got 0"},
      {[](SensorSettings& s) { s.foot_force_gain_spread = 0.6; },
       "foot_force_gain_spread must be in [0, 0.5], got 0.6"},
      {[](SensorSettings& s) { s.foot_force_offset = -3; },
       "foot_force_offset must be in [0, 1000], got -3"},
      {[](SensorSettings& s) { s.foot_force_noise = 2000; },
       "foot_force_noise must be in [0, 1000], got 2000"},
      {[](SensorSettings& s) { s.imu_stuck_at = -2; },
       "imu_stuck_at must be in [-1, 1e+06], got -2"},
  };
  EXPECT_TRUE(Settings().Validate().empty());
  for (const Case& c : cases) {
    SensorSettings s = Settings();
    c.spoil(s);
    const std::vector<std::string> errors = s.Validate();
    ASSERT_EQ(errors.size(), 1u) << c.message;
    EXPECT_NE(errors[0].find(c.message), std::string::npos) << errors[0];
    try {
      SensorModel model(s, kPeriod);
      ADD_FAILURE() << "no exception for " << c.message;
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(c.message), std::string::npos) << e.what();
    }
  }
  try {
    SensorModel model(Settings(), 0.0);
    ADD_FAILURE() << "no exception for a zero period";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("period must be > 0 s"), std::string::npos) << e.what();
  }
}

TEST(SensorModelTest, DescribeIsOneLine) {
  const std::string on = Settings().Describe();
  EXPECT_EQ(on.find('\n'), std::string::npos);
  EXPECT_NE(on.find("noise on, delay 1 period(s), seed 1"), std::string::npos) << on;
  EXPECT_NE(on.find("yaw drift 0.5 deg/min"), std::string::npos) << on;
  SensorSettings off = Settings();
  off.noise = false;
  off.delay_periods = 0;
  EXPECT_EQ(off.Describe(), "noise off (perfect sensors), delay 0 period(s)");
}

}  // namespace
}  // namespace quadmpc::sim
