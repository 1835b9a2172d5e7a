// Realistic MPC problems for the benchmarks: A1-like robot (13 kg, composite inertia)
// trotting at 0.5 m/s while turning, from perturbed (non-zero) states, the gait phase
// advancing by one step per problem as in the receding-horizon loop.
#pragma once

#include <random>
#include <vector>

#include "service/mpc/mpc_problem.h"
#include "service/mpc/reference_trajectory.h"
#include "service/mpc/srb_dynamics.h"

namespace quadmpc::mpc::bench {

enum class Schedule { kTrot, kStand };

inline MpcProblem MakeBenchProblem(Schedule schedule, int N, int phase, unsigned seed) {
  MpcProblem p;
  p.Resize(N);
  p.dt = 0.03;
  p.mass = 13.0;
  p.inertia = Eigen::Vector3d(0.152, 0.369, 0.388).asDiagonal();
  // The benchmark's own cost (fixed, so that figures compare across versions).
  p.state_weight << 0.25, 0.25, 10, 2, 2, 50, 0, 0, 0.3, 0.2, 0.2, 1.0;
  p.force_weight.setConstant(1e-5);
  p.mu = 0.6;
  p.f_min = 1.0;
  p.f_max = 150.0;
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const MotionCommand command{0.5, 0.0, 0.3, 0.3};
  Vector12d x0 = Vector12d::Zero();
  x0 << 0.05 * u(rng), 0.05 * u(rng), 0.3 * u(rng), 0.02 * u(rng), 0.02 * u(rng),
      0.3 + 0.02 * u(rng), 0.2 * u(rng), 0.2 * u(rng), 0.3 + 0.1 * u(rng), 0.5 + 0.1 * u(rng),
      0.1 * u(rng), 0.05 * u(rng);
  p.x0 = x0;
  GenerateReference(x0, command, p.dt, N, &p.x_ref);
  const Eigen::Vector3d hips[kNumLegs] = {
      {0.18, -0.13, 0.0}, {0.18, 0.13, 0.0}, {-0.18, -0.13, 0.0}, {-0.18, 0.13, 0.0}};
  const int offsets[kNumLegs] = {0, 5, 5, 0};  // trot, period 10 steps, duty 0.5
  Eigen::Vector3d last[kNumLegs];
  for (int i = 0; i < N; ++i) {
    const Eigen::Vector3d com = StepCom(p, i);
    const Eigen::Matrix3d R = YawRotation(StepYaw(p, i));
    for (int leg = 0; leg < kNumLegs; ++leg) {
      const bool stance =
          schedule == Schedule::kStand || ((i + phase - offsets[leg]) % 10 + 10) % 10 < 5;
      p.contact(i, leg) = stance;
      if (!(i > 0 && stance && p.contact(i - 1, leg))) {
        last[leg] = com + R * hips[leg];
        last[leg].head<2>() += 0.075 * p.x_ref.row(i).segment<2>(kLinearVelocity).transpose();
        last[leg].z() = 0.0;
      }
      p.foot_positions.row(i).segment<3>(3 * leg) = last[leg].transpose();
    }
  }
  return p;
}

/// `count` consecutive problems (phase 0, 1, …) with different perturbed states.
inline std::vector<MpcProblem> MakeBenchProblems(Schedule schedule, int N, int count = 10) {
  std::vector<MpcProblem> problems;
  for (int k = 0; k < count; ++k) problems.push_back(MakeBenchProblem(schedule, N, k, 100 + k));
  return problems;
}

}  // namespace quadmpc::mpc::bench
