// The invariant EKF (estimation.filter: inekf) through the StateEstimator, on the
// synthetic robot's known trajectories (as state_estimator_test.cc for the linear KF).
#include "service/estimation/invariant_ekf.h"

#include <cmath>

#include <gtest/gtest.h>

#include "service/estimation/state_estimator.h"
#include "tests/service/estimation/synthetic_robot.h"

namespace quadmpc::estimation {
namespace {

using testing::A1;
using testing::SyntheticRobot;
using testing::TrunkState;

constexpr double kDt = 0.002;

/// The synthetic robot's sensors (rigid feet, no delay), the invariant EKF.
EstimationSettings Invariant() {
  EstimationSettings settings;
  settings.filter = Filter::kInvariant;
  settings.foot_contact_modulus = 0.0;
  settings.sensor_delay = 0.0;
  return settings;
}

/// Angle between two orientations, rad.
double AngleBetween(const Eigen::Quaterniond& a, const Eigen::Quaterniond& b) {
  return Eigen::AngleAxisd(a.inverse() * b).angle();
}

/// Trot-like stance: diagonal pairs swap every 0.15 s from tick 150 on; a foot in the air
/// moves ahead at twice the trunk's velocity `v`, so it lands ahead of the hip.
void Trot(SyntheticRobot* robot, int k, const Eigen::Vector3d& v) {
  const int phase = (k / 75) % 2;
  for (int leg = 0; leg < 4; ++leg) {
    const bool pair_a = leg == 0 || leg == 3;
    const bool up = (phase == 0) == pair_a && k >= 150;
    robot->contact()[leg] = !up;
    robot->foot_velocity(leg) = up ? Eigen::Vector3d(2 * v) : Eigen::Vector3d::Zero();
  }
}

/// Runs `ticks` samples of `robot` through `est`; `sense` may alter each sample and
/// `each` is called after every step (both with the tick).
template <class Sense, class Each>
void RunSamples(SyntheticRobot* robot, StateEstimator* est, int ticks, std::uint64_t* seq,
                Sense sense, Each each) {
  ContactPrior prior;
  for (int k = 0; k < ticks; ++k) {
    ++*seq;
    SensorSample s = robot->Sense(*seq, kDt * static_cast<double>(*seq));
    sense(k, &s);
    est->Step(s, prior);
    each(k);
    robot->Advance(kDt);
  }
}
const auto kAsSensed = [](int, SensorSample*) {};
const auto kNothing = [](int) {};

TEST(InvariantEkf, StandingStillStaysWhereItStarted) {
  SyntheticRobot robot(TrunkState{});
  StateEstimator est(A1(), Invariant());
  std::uint64_t seq = 0;
  RunSamples(&robot, &est, 1000, &seq, kAsSensed, kNothing);
  const StateEstimate& e = est.estimate();
  EXPECT_NEAR(e.p_WB.x(), 0.0, 1e-6);
  EXPECT_NEAR(e.p_WB.y(), 0.0, 1e-6);
  EXPECT_NEAR(e.p_WB.z(), 0.28, 1e-6) << "height from the kinematics of the feet on the ground";
  EXPECT_LT(e.v_WB_W.norm(), 1e-6);
  EXPECT_LT(AngleBetween(e.q_WB, robot.trunk().q), 1e-6);
  EXPECT_EQ(est.report().health, Health::kOk);
  EXPECT_LT(est.report().innovation_position, 1e-6);
}

TEST(InvariantEkf, ConstantVelocityWithAlternatingStance) {
  TrunkState start;
  start.v = Eigen::Vector3d(0.5, 0.1, 0.0);
  SyntheticRobot robot(start);
  StateEstimator est(A1(), Invariant());
  std::uint64_t seq = 0;
  double worst_v = 0.0, worst_angle = 0.0;
  RunSamples(&robot, &est, 2000, &seq, kAsSensed, [&](int k) {
    Trot(&robot, k, start.v);
    if (k <= 100) return;
    worst_v = std::max(worst_v, (est.estimate().v_WB_W - robot.trunk().v).norm());
    worst_angle = std::max(worst_angle, AngleBetween(est.estimate().q_WB, robot.trunk().q));
  });
  EXPECT_LT(worst_v, 0.01) << "velocity error, m/s";
  EXPECT_LT(worst_angle, 1e-3) << "rad";
  const double walked = (robot.trunk().p - TrunkState{}.p).head<2>().norm();
  EXPECT_GT(walked, 1.9);
  EXPECT_LT((est.estimate().p_WB - robot.trunk().p).head<2>().norm(), 0.01 * walked);
  EXPECT_NEAR(est.estimate().p_WB.z(), robot.trunk().p.z(), 0.005);
}

TEST(InvariantEkf, TurningInPlaceFollowsTheGyro) {
  TrunkState start;
  start.w = Eigen::Vector3d(0.0, 0.0, 0.5);
  SyntheticRobot robot(start);
  StateEstimator est(A1(), Invariant());
  std::uint64_t seq = 0;
  double worst_v = 0.0, worst_angle = 0.0;
  RunSamples(&robot, &est, 500, &seq, kAsSensed, [&](int) {
    worst_v = std::max(worst_v, est.estimate().v_WB_W.norm());
    worst_angle = std::max(worst_angle, AngleBetween(est.estimate().q_WB, robot.trunk().q));
  });
  EXPECT_LT(worst_v, 1e-3) << "the trunk turns about its origin: no translation";
  EXPECT_LT((est.estimate().p_WB - start.p).norm(), 1e-3);
  EXPECT_LT(worst_angle, 1e-4) << "0.5 rad turned";
  EXPECT_GT(est.estimate().w_WB_W.z(), 0.49);
}

TEST(InvariantEkf, ASlippingFootIsLeftOut) {
  SyntheticRobot robot(TrunkState{});
  StateEstimator est(A1(), Invariant());
  std::uint64_t seq = 0;
  RunSamples(&robot, &est, 200, &seq, kAsSensed, kNothing);
  robot.foot_velocity(2) = Eigen::Vector3d(1.0, 0.0, 0.0);  // RR slides at 1 m/s
  double worst_v = 0.0;
  RunSamples(&robot, &est, 100, &seq, kAsSensed,
             [&](int) { worst_v = std::max(worst_v, est.estimate().v_WB_W.norm()); });
  EXPECT_LT(worst_v, 0.01) << "the slide did not pull the trunk's velocity";
  EXPECT_GE(est.invariant_filter().slips(), 99);
  EXPECT_EQ(est.report().health, Health::kOk) << "three feet still agree";
}

TEST(InvariantEkf, RollAndPitchAreObservedThroughGravity) {
  // Started from an AHRS 0.05 rad off in roll and pitch (its tilt not measured later, and
  // the feet's heights, which would show the tilt too, as good as unmeasured): the
  // accelerometer's integral disagrees with the legs until the filter's tilt is right.
  // Turning in place, ±0.5 rad (the feet stay put), as a tilt and an accelerometer bias
  // are told apart only when the trunk turns about the vertical (standing still, 20 % of
  // the tilt stays as bias).
  TrunkState start;
  start.w = Eigen::Vector3d(0.0, 0.0, 0.5);
  SyntheticRobot robot(start);
  EstimationSettings settings = Invariant();
  settings.inekf.ahrs_tilt = 0.0;
  settings.inekf.foot_height = 1.0;
  StateEstimator est(A1(), settings);
  std::uint64_t seq = 0;
  const Eigen::Quaterniond tilted(Eigen::AngleAxisd(0.05, Eigen::Vector3d(1, 1, 0).normalized()));
  RunSamples(
      &robot, &est, 5000, &seq,
      [&](int k, SensorSample* s) {
        if (k == 0) s->imu_orientation = tilted * s->imu_orientation;
      },
      [&](int k) { robot.trunk().w.z() = ((k + 500) / 1000) % 2 ? -0.5 : 0.5; });
  EXPECT_LT(AngleBetween(est.estimate().q_WB, robot.trunk().q), 0.002);
  EXPECT_LT(est.estimate().v_WB_W.norm(), 0.01);
}

TEST(InvariantEkf, LearnsTheImuBiases) {
  // Trotting at 0.4 m/s with the gyro off by 0.01 rad/s in roll and pitch and the
  // accelerometer by 0.3 m/s²: the biases are learned, the attitude stays right. (The
  // gyro's z bias is observed only through the AHRS's heading.)
  const Eigen::Vector3d gyro_bias(0.01, -0.01, 0.0);
  const Eigen::Vector3d accel_bias(0.3, -0.2, 0.25);
  TrunkState start;
  start.v = Eigen::Vector3d(0.4, 0.0, 0.0);
  SyntheticRobot robot(start);
  StateEstimator est(A1(), Invariant());
  std::uint64_t seq = 0;
  double sum = 0.0;
  RunSamples(
      &robot, &est, 5000, &seq,
      [&](int, SensorSample* s) {
        s->imu_gyro += gyro_bias;
        s->imu_accel += accel_bias;
      },
      [&](int k) {
        Trot(&robot, k + 1, start.v);
        if (k >= 2500) sum += (est.estimate().v_WB_W - robot.trunk().v).squaredNorm();
      });
  const InvariantEkf& f = est.invariant_filter();
  EXPECT_LT((f.gyro_bias() - gyro_bias).head<2>().norm(), 1e-3) << f.gyro_bias().transpose();
  EXPECT_LT((f.accel_bias() - accel_bias).norm(), 0.03) << f.accel_bias().transpose();
  EXPECT_LT(AngleBetween(est.estimate().q_WB, robot.trunk().q), 2e-3);
  EXPECT_LT(std::sqrt(sum / 2500), 0.01) << "velocity RMS, m/s";
  EXPECT_EQ(est.report().health, Health::kOk);
}

}  // namespace
}  // namespace quadmpc::estimation
