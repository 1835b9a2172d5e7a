// StateEstimator::Step() on the A1 per filter (estimation.filter kf, bias_kf, inekf): a
// trot-like stream of samples (diagonal pairs swapping every 0.15 s at 500 Hz, joint
// angles around the standing pose, IMU readings with noise), built in SetUp; only Step()
// is timed.
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "service/estimation/state_estimator.h"

namespace quadmpc::estimation {
namespace {

constexpr double kDt = 0.002;

class EstimatorStep : public benchmark::Fixture {
 public:
  void SetUp(const benchmark::State& state) override {
    if (!robot_) {
      robot_ = std::make_unique<model::RobotDescription>(model::RobotDescription::FromUrdfFile(
          std::string(QUADMPC_SOURCE_DIR) + "/models/a1.urdf"));
    }
    EstimationSettings settings;
    settings.filter = static_cast<Filter>(state.range(0));
    estimator_ = std::make_unique<StateEstimator>(*robot_, settings);
    std::mt19937 rng(7);
    std::normal_distribution<double> noise(0.0, 1.0);
    samples_.clear();
    for (int k = 0; k < kSamples; ++k) {
      SensorSample s;
      s.seq = static_cast<std::uint64_t>(k + 1);
      s.imu_orientation = Eigen::Quaterniond(
          Eigen::AngleAxisd(0.02 * noise(rng), Eigen::Vector3d(1.0, 1.0, 0.0).normalized()));
      s.imu_gyro = 0.05 * Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
      s.imu_accel = Eigen::Vector3d(0.0, 0.0, 9.81) +
                    0.3 * Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
      const bool pair_a_up = (k / 75) % 2 == 0;
      for (int leg = 0; leg < 4; ++leg) {
        s.q.segment<3>(3 * leg) << 0.01 * noise(rng), 0.8 + 0.01 * noise(rng),
            -1.6 + 0.01 * noise(rng);
        s.qd.segment<3>(3 * leg) = 0.05 * Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
        const bool up = pair_a_up == (leg == 0 || leg == 3);
        s.foot_force_raw[leg] = up ? 0.0 : 5.0 * 60.0;
      }
      samples_.push_back(s);
    }
  }

 protected:
  static constexpr int kSamples = 1500;
  static std::unique_ptr<model::RobotDescription> robot_;
  std::unique_ptr<StateEstimator> estimator_;
  std::vector<SensorSample> samples_;
};
std::unique_ptr<model::RobotDescription> EstimatorStep::robot_;

// One sample through contacts, filter predict + update and the delay extrapolation.
BENCHMARK_DEFINE_F(EstimatorStep, Step)(benchmark::State& state) {
  const ContactPrior prior;
  std::uint64_t k = 0;
  for (auto _ : state) {
    SensorSample s = samples_[k % kSamples];
    s.time = kDt * static_cast<double>(++k);
    benchmark::DoNotOptimize(estimator_->Step(s, prior));
  }
  state.SetLabel(std::string(ToString(static_cast<Filter>(state.range(0)))));
}
BENCHMARK_REGISTER_F(EstimatorStep, Step)
    ->Arg(static_cast<int>(Filter::kKalman))
    ->Arg(static_cast<int>(Filter::kBiasKalman))
    ->Arg(static_cast<int>(Filter::kInvariant));

}  // namespace
}  // namespace quadmpc::estimation
