#include "service/estimation/state_estimator.h"

#include <cmath>

#include <gtest/gtest.h>

#include "tests/service/estimation/synthetic_robot.h"
#include "tests/support/alloc_counter.h"

namespace quadmpc::estimation {
namespace {

using testing::A1;
using testing::SyntheticRobot;
using testing::TrunkState;

constexpr double kDt = 0.002;

/// The synthetic robot's sensors: rigid feet, no delay.
EstimationSettings Synthetic() {
  EstimationSettings settings;
  settings.foot_contact_modulus = 0.0;
  settings.sensor_delay = 0.0;
  return settings;
}

/// Runs `ticks` samples of `robot` through `est` (the robot advanced between them);
/// `each` is called after every step.
template <class F>
void RunSamples(SyntheticRobot* robot, StateEstimator* est, int ticks, std::uint64_t* seq, F each) {
  ContactPrior prior;
  for (int k = 0; k < ticks; ++k) {
    ++*seq;
    est->Step(robot->Sense(*seq, kDt * static_cast<double>(*seq)), prior);
    each(k);
    robot->Advance(kDt);
  }
}

TEST(StateEstimator, StandingStillStaysWhereItStarted) {
  SyntheticRobot robot(TrunkState{});
  StateEstimator est(A1(), Synthetic());
  std::uint64_t seq = 0;
  RunSamples(&robot, &est, 1000, &seq, [](int) {});
  const StateEstimate& e = est.estimate();
  EXPECT_NEAR(e.p_WB.x(), 0.0, 1e-6);
  EXPECT_NEAR(e.p_WB.y(), 0.0, 1e-6);
  EXPECT_NEAR(e.p_WB.z(), 0.28, 1e-6) << "height from the kinematics of the feet on the ground";
  EXPECT_LT(e.v_WB_W.norm(), 1e-6);
  EXPECT_EQ(est.report().health, Health::kOk);
  for (int leg = 0; leg < 4; ++leg) EXPECT_TRUE(e.contact[leg]) << leg;
  EXPECT_LT(est.report().innovation_position, 1e-6);
}

TEST(StateEstimator, ConstantVelocityWithAlternatingStance) {
  TrunkState start;
  start.v = Eigen::Vector3d(0.5, 0.1, 0.0);
  SyntheticRobot robot(start);
  StateEstimator est(A1(), Synthetic());
  std::uint64_t seq = 0;
  // Trot-like: diagonal pairs swap every 0.15 s; a foot in the air moves ahead with the
  // trunk (twice its speed), so it lands ahead of the hip.
  double worst_v = 0.0;
  RunSamples(&robot, &est, 2000, &seq, [&](int k) {
    const int phase = (k / 75) % 2;
    for (int leg = 0; leg < 4; ++leg) {
      const bool pair_a = leg == 0 || leg == 3;
      const bool up = (phase == 0) == pair_a && k >= 150;
      robot.contact()[leg] = !up;
      robot.foot_velocity(leg) = up ? Eigen::Vector3d(2 * start.v) : Eigen::Vector3d::Zero();
    }
    if (k > 100) worst_v = std::max(worst_v, (est.estimate().v_WB_W - robot.trunk().v).norm());
  });
  EXPECT_LT(worst_v, 0.01) << "velocity error, m/s";
  const double walked = (robot.trunk().p - TrunkState{}.p).head<2>().norm();
  EXPECT_GT(walked, 1.9);
  EXPECT_LT((est.estimate().p_WB - robot.trunk().p).head<2>().norm(), 0.01 * walked);
  EXPECT_NEAR(est.estimate().p_WB.z(), robot.trunk().p.z(), 0.005);
}

TEST(StateEstimator, TurningInPlaceKeepsPositionAndZeroVelocity) {
  TrunkState start;
  start.w = Eigen::Vector3d(0.0, 0.0, 0.5);
  SyntheticRobot robot(start);
  StateEstimator est(A1(), Synthetic());
  std::uint64_t seq = 0;
  double worst_v = 0.0;
  RunSamples(&robot, &est, 500, &seq,
             [&](int) { worst_v = std::max(worst_v, est.estimate().v_WB_W.norm()); });
  EXPECT_LT(worst_v, 1e-3) << "the trunk turns about its origin: no translation";
  EXPECT_LT((est.estimate().p_WB - start.p).norm(), 1e-3);
  EXPECT_GT(est.estimate().w_WB_W.z(), 0.49);
}

TEST(StateEstimator, ASlippingFootIsLeftOut) {
  SyntheticRobot robot(TrunkState{});
  StateEstimator est(A1(), Synthetic());
  std::uint64_t seq = 0;
  RunSamples(&robot, &est, 200, &seq, [](int) {});
  robot.foot_velocity(2) = Eigen::Vector3d(1.0, 0.0, 0.0);  // RR slides at 1 m/s
  double worst_v = 0.0;
  RunSamples(&robot, &est, 100, &seq,
             [&](int) { worst_v = std::max(worst_v, est.estimate().v_WB_W.norm()); });
  EXPECT_LT(worst_v, 0.01) << "the slide did not pull the trunk's velocity";
  EXPECT_GE(est.filter().slips(), 99);
  EXPECT_EQ(est.report().health, Health::kOk) << "three feet still agree";
}

TEST(StateEstimator, FeetThatDisagreeWithTheImuDiverge) {
  SyntheticRobot robot(TrunkState{});
  StateEstimator est(A1(), Synthetic());
  std::uint64_t seq = 0;
  RunSamples(&robot, &est, 200, &seq, [](int) {});
  ASSERT_EQ(est.report().health, Health::kOk);
  // Every foot's velocity jumps by ±0.8 m/s from tick to tick, all alike (garbage joint
  // speeds; not a slip of one foot): the innovation stays beyond its bound until the
  // estimate is distrusted.
  RunSamples(&robot, &est, 300, &seq, [&](int k) {
    for (int leg = 0; leg < 4; ++leg) {
      robot.foot_velocity(leg) = Eigen::Vector3d(k % 2 ? 0.8 : -0.8, 0.0, 0.0);
    }
  });
  EXPECT_EQ(est.report().health, Health::kDiverged);
  est.Reset();
  EXPECT_EQ(est.report().health, Health::kConverging);
  EXPECT_EQ(est.report().resets, 1);
}

TEST(StateEstimator, ALoadedFootSinksAsHertzSays) {
  // The synthetic feet carry 40 N each, their centres at r: a filter told that feet sink
  // under load puts the trunk lower by that depth δ, where the sim's contact law
  // F = 4/3 E* √r δ^(3/2) gives back the 40 N.
  SyntheticRobot robot(TrunkState{});
  EstimationSettings settings = Synthetic();
  settings.foot_contact_modulus = 5e6;
  settings.contact.force_along_calf = false;  // the synthetic sensor reads the normal force
  StateEstimator est(A1(), settings);
  std::uint64_t seq = 0;
  RunSamples(&robot, &est, 1000, &seq, [](int) {});
  const double depth = robot.trunk().p.z() - est.estimate().p_WB.z();
  const double r = A1().leg(0).foot_radius;
  EXPECT_NEAR(4.0 / 3.0 * 5e6 * std::sqrt(r) * std::pow(depth, 1.5), 40.0, 0.4) << depth;
  EXPECT_GT(depth, 0.5e-3);
}

TEST(StateEstimator, EstimateIsCarriedAheadBySensorDelay) {
  // Walking at 0.5 m/s while turning at 0.5 rad/s: with sensor_delay τ the estimate is the
  // state τ after the sample (p + v τ, yaw + ω τ), the filter's state stays at the sample,
  // and the contacts are handed on as τ old.
  TrunkState start;
  start.v = Eigen::Vector3d(0.5, 0.0, 0.0);
  start.w = Eigen::Vector3d(0.0, 0.0, 0.5);
  EstimationSettings settings = Synthetic();
  settings.sensor_delay = 0.01;
  SyntheticRobot robot(start);
  StateEstimator est(A1(), settings);
  std::uint64_t seq = 0;
  RunSamples(&robot, &est, 100, &seq, [&](int) {
    const StateEstimate& e = est.estimate();
    const Eigen::Vector3d ahead = e.p_WB - est.filter().position();
    EXPECT_NEAR(ahead.x(), est.filter().velocity().x() * 0.01, 1e-6);
    const double yaw_ahead =
        Eigen::AngleAxisd(robot.Sense(seq, 0.0).imu_orientation.inverse() * e.q_WB).angle();
    EXPECT_NEAR(yaw_ahead, 0.5 * 0.01, 1e-9);
    // The contacts are not carried ahead: they say how old they are.
    EXPECT_EQ(e.contact_age, 0.01);
  });
}

/// Trots `est` at 0.4 m/s for `ticks` samples (diagonal pairs swap every 0.15 s) with the
/// accelerometer off by `bias` (body frame); returns the RMS velocity error over the
/// second half.
double TrotWithAccelBias(StateEstimator* est, const Eigen::Vector3d& bias, int ticks) {
  TrunkState start;
  start.v = Eigen::Vector3d(0.4, 0.0, 0.0);
  SyntheticRobot robot(start);
  ContactPrior prior;
  double sum = 0.0;
  for (int k = 1; k <= ticks; ++k) {
    for (int leg = 0; leg < 4; ++leg) {
      const bool up = ((k / 75) % 2 == 0) == (leg == 0 || leg == 3) && k >= 150;
      robot.contact()[leg] = !up;
      robot.foot_velocity(leg) = up ? Eigen::Vector3d(2 * start.v) : Eigen::Vector3d::Zero();
    }
    SensorSample s = robot.Sense(k, kDt * k);
    s.imu_accel += bias;
    est->Step(s, prior);
    if (2 * k > ticks) sum += (est->estimate().v_WB_W - robot.trunk().v).squaredNorm();
    robot.Advance(kDt);
  }
  return std::sqrt(sum / (ticks / 2));
}

TEST(StateEstimator, BiasKalmanFilterEstimatesTheAccelerometerBias) {
  // The legs measure velocity and position; an accelerometer off by 0.3 m/s² makes the
  // 18-state KF lag its measurements, the 21-state one learns the bias instead.
  const Eigen::Vector3d bias(0.3, -0.2, 0.25);
  EstimationSettings settings = Synthetic();
  settings.filter = Filter::kKalman;
  StateEstimator kf(A1(), settings);
  settings.filter = Filter::kBiasKalman;
  StateEstimator bias_kf(A1(), settings);
  const double kf_error = TrotWithAccelBias(&kf, bias, 2500);
  const double bias_kf_error = TrotWithAccelBias(&bias_kf, bias, 2500);
  EXPECT_LT((bias_kf.filter().accel_bias() - bias).norm(), 0.03)
      << bias_kf.filter().accel_bias().transpose();
  EXPECT_EQ(kf.filter().accel_bias(), Eigen::Vector3d::Zero());
  EXPECT_LT(bias_kf_error, 0.5 * kf_error) << kf_error;
  EXPECT_EQ(bias_kf.report().health, Health::kOk);
}

TEST(StateEstimator, StepDoesNotAllocate) {
  TrunkState start;
  start.v = Eigen::Vector3d(0.3, 0.0, 0.0);
  SyntheticRobot robot(start);
  EstimationSettings kf = EstimationSettings{};  // the shipped path, with the other filter
  kf.filter = Filter::kKalman;
  StateEstimator est(A1(), kf);
  std::uint64_t seq = 0;
  std::vector<SensorSample> samples;
  for (int k = 0; k < 200; ++k) {
    ++seq;
    samples.push_back(robot.Sense(seq, kDt * static_cast<double>(seq)));
    robot.Advance(kDt);
  }
  ContactPrior prior;
  EstimationSettings bias = EstimationSettings{};
  bias.filter = Filter::kBiasKalman;
  StateEstimator bias_kf(A1(), bias);
  EstimationSettings invariant = EstimationSettings{};
  invariant.filter = Filter::kInvariant;
  StateEstimator inekf(A1(), invariant);
  const quadmpc::testing::AllocationCounter counter;
  for (const SensorSample& s : samples) est.Step(s, prior);
  est.Reset();
  for (const SensorSample& s : samples) est.Step(s, prior);
  for (const SensorSample& s : samples) bias_kf.Step(s, prior);
  for (const SensorSample& s : samples) inekf.Step(s, prior);
  inekf.Reset();
  for (const SensorSample& s : samples) inekf.Step(s, prior);
  EXPECT_EQ(counter.count(), 0);
}

}  // namespace
}  // namespace quadmpc::estimation
