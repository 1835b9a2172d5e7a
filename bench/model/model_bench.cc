// Robot model hot calls on the A1: per call over all four legs (realistic, non-zero
// joint angles around the standing pose). The description is loaded in SetUp.
#include <array>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "service/model/composite_inertia.h"
#include "service/model/leg_kinematics.h"

namespace quadmpc::model {
namespace {

class A1Model : public benchmark::Fixture {
 public:
  void SetUp(const benchmark::State&) override {
    if (!desc_) {
      desc_ = std::make_unique<RobotDescription>(
          RobotDescription::FromUrdfFile(std::string(QUADMPC_SOURCE_DIR) + "/models/a1.urdf"));
    }
    std::mt19937 rng(7);
    std::normal_distribution<double> noise(0.0, 0.15);
    configurations_.clear();
    targets_.clear();
    for (int i = 0; i < kSamples; ++i) {
      JointVector q;
      for (int leg = 0; leg < kNumLegs; ++leg) {
        q.segment<3>(3 * leg) << noise(rng), 0.8 + noise(rng), -1.6 + noise(rng);
      }
      configurations_.push_back(q);
      std::array<Eigen::Vector3d, kNumLegs> t;
      for (int leg = 0; leg < kNumLegs; ++leg)
        t[leg] = FootPositionInBody(*desc_, leg, LegJoints(q, leg));
      targets_.push_back(t);
    }
  }

 protected:
  static constexpr int kSamples = 256;
  static std::unique_ptr<RobotDescription> desc_;
  std::vector<JointVector> configurations_;
  std::vector<std::array<Eigen::Vector3d, kNumLegs>> targets_;
};
std::unique_ptr<RobotDescription> A1Model::desc_;

// Analytic foot position + Jacobian, four legs.
BENCHMARK_F(A1Model, FootPositionAndJacobian4Legs)(benchmark::State& state) {
  int i = 0;
  for (auto _ : state) {
    const JointVector& q = configurations_[i++ % kSamples];
    for (int leg = 0; leg < kNumLegs; ++leg) {
      Eigen::Vector3d p;
      Eigen::Matrix3d J;
      FootPositionAndJacobianInBody(*desc_, leg, LegJoints(q, leg), &p, &J);
      benchmark::DoNotOptimize(p);
      benchmark::DoNotOptimize(J);
    }
  }
}

// The general URDF-chain reference, four legs (for comparison).
BENCHMARK_F(A1Model, GeneralChain4Legs)(benchmark::State& state) {
  int i = 0;
  for (auto _ : state) {
    const JointVector& q = configurations_[i++ % kSamples];
    for (int leg = 0; leg < kNumLegs; ++leg) {
      LegChainPoses poses = EvaluateLegChain(*desc_, leg, LegJoints(q, leg));
      benchmark::DoNotOptimize(poses);
    }
  }
}

// Analytic IK, four legs, seeded at the standing pose.
BENCHMARK_F(A1Model, InverseKinematics4Legs)(benchmark::State& state) {
  int i = 0;
  const LegJointVector seed(0.0, 0.8, -1.6);
  int failures = 0;
  for (auto _ : state) {
    const auto& t = targets_[i++ % kSamples];
    for (int leg = 0; leg < kNumLegs; ++leg) {
      LegJointVector q;
      if (InverseKinematics(*desc_, leg, t[leg], seed, &q) != IkStatus::kOk) ++failures;
      benchmark::DoNotOptimize(q);
    }
  }
  state.counters["failures"] = failures;
}

BENCHMARK_F(A1Model, CompositeRigidBody)(benchmark::State& state) {
  int i = 0;
  for (auto _ : state) {
    CompositeInertia c = CompositeRigidBody(*desc_, configurations_[i++ % kSamples]);
    benchmark::DoNotOptimize(c);
  }
}

}  // namespace
}  // namespace quadmpc::model
