#include "service/control/locomotion_controller.h"
#include "service/control/mpc_force_solver.h"

#include <algorithm>
#include <cmath>
#include <thread>

#include <gtest/gtest.h>

#include "tests/service/control/plants.h"
#include "tests/support/alloc_counter.h"

namespace quadmpc::control {
namespace {

using testing::A1;
using testing::KinematicPlant;
using testing::LyingPose;
using testing::SrbPlant;

constexpr double kTick = 0.002;

LocomotionCommand Cmd(RequestedMode mode, gait::GaitType g = gait::GaitType::kTrot,
                      double vx = 0.0) {
  LocomotionCommand c;
  c.mode = mode;
  c.gait = g;
  c.vx = vx;
  c.height = 0.28;
  return c;
}

TEST(LocomotionController, RejectsBadSettings) {
  ControllerSettings s;
  s.mpc.mu = -1;
  try {
    LocomotionController c(A1(), s, nullptr);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("mpc.mu must be in (0, 2], got -1"), std::string::npos)
        << e.what();
  }
}

TEST(LocomotionController, UsesCompositeInertiaAndMass) {
  ControllerSettings rigid;
  rigid.mpc.inertia_scale = 1.0;
  LocomotionController c(A1(), rigid, nullptr);
  EXPECT_NEAR(c.mass(), 13.74, 0.05);
  // About 10x the trunk-only inertia (DESIGN: composite SRB ≈ diag(0.15, 0.37, 0.39)).
  EXPECT_NEAR(c.inertia()(0, 0), 0.15, 0.04);
  EXPECT_NEAR(c.inertia()(1, 1), 0.37, 0.06);
  EXPECT_NEAR(c.inertia()(2, 2), 0.39, 0.06);
  // The default scales it (the A1's heavy legs do not turn rigidly with the trunk).
  const ControllerSettings defaults;
  LocomotionController scaled(A1(), defaults, nullptr);
  EXPECT_LT((scaled.inertia() - defaults.mpc.inertia_scale * c.inertia()).norm(), 1e-12);
  EXPECT_DOUBLE_EQ(scaled.mass(), c.mass());
}

TEST(LocomotionController, StandingPosePutsFeetUnderHipsAtHeight) {
  LocomotionController c(A1(), ControllerSettings{}, nullptr);
  const model::JointVector q = c.StandingPose(0.28);
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector3d p = model::FootPositionInBody(A1(), i, q.segment<3>(3 * i));
    EXPECT_NEAR(p.z(), -0.28 + A1().leg(i).foot_radius, 1e-6);
    EXPECT_NEAR(p.x(), A1().leg(i).p_BH.x(), 1e-6);
  }
}

// Passive → stand-up from lying → standing within 2.5 s of controller time, on a
// kinematic stand-in that tracks q_des perfectly.
TEST(LocomotionController, StandsUpFromLyingWithinTwoAndAHalfSeconds) {
  LocomotionController c(A1(), ControllerSettings{}, nullptr);
  KinematicPlant plant(LyingPose());
  EXPECT_LT(plant.state().p_WB.z(), 0.12);
  const auto& out0 = c.Step(plant.state(), Cmd(RequestedMode::kPassive));
  EXPECT_EQ(out0.status.mode, ControllerMode::kPassive);
  EXPECT_EQ(out0.joint.kp.maxCoeff(), 0.0);
  EXPECT_EQ(out0.joint.tau_ff.cwiseAbs().maxCoeff(), 0.0);
  plant.Apply(out0.joint, kTick);

  const double t0 = plant.state().time;
  double t_standing = -1;
  model::JointVector q_prev = plant.state().q;
  double max_joint_step = 0.0;
  while (plant.state().time < t0 + 3.0) {
    const auto& out = c.Step(plant.state(), Cmd(RequestedMode::kStand));
    if (out.status.mode == ControllerMode::kLocomotion && t_standing < 0)
      t_standing = plant.state().time;
    plant.Apply(out.joint, kTick);
    max_joint_step = std::max(max_joint_step, (plant.state().q - q_prev).cwiseAbs().maxCoeff());
    q_prev = plant.state().q;
  }
  ASSERT_GT(t_standing, 0.0);
  EXPECT_LE(t_standing - t0, 2.5);
  EXPECT_NEAR(plant.state().p_WB.z(), 0.28, 0.01);
  // Smooth: no joint moves more than 0.02 rad in a 2 ms tick (10 rad/s).
  EXPECT_LT(max_joint_step, 0.02);
}

TEST(LocomotionController, LocomotionCommandDuringStandUpWaitsUntilStanding) {
  LocomotionController c(A1(), ControllerSettings{}, nullptr);
  KinematicPlant plant(LyingPose());
  bool saw_stand_up = false;
  for (int k = 0; k < 1000; ++k) {
    const auto& out =
        c.Step(plant.state(), Cmd(RequestedMode::kLocomotion, gait::GaitType::kTrot, 0.5));
    if (out.status.mode == ControllerMode::kStandUp) {
      saw_stand_up = true;
      // Still standing up: every leg in the posture phase, none swinging.
      for (int i = 0; i < 4; ++i) EXPECT_TRUE(out.stance[i]);
    }
    if (out.status.mode == ControllerMode::kLocomotion) break;
    plant.Apply(out.joint, kTick);
  }
  EXPECT_TRUE(saw_stand_up);
  EXPECT_EQ(c.mode(), ControllerMode::kLocomotion);
  // Now the trot begins (from the stand gait the change applies at once).
  plant.Apply(c.output().joint, kTick);
  c.Step(plant.state(), Cmd(RequestedMode::kLocomotion, gait::GaitType::kTrot, 0.5));
  EXPECT_EQ(c.output().status.gait, gait::GaitType::kTrot);
}

TEST(LocomotionController, FaultsDampAndAreCountedByReason) {
  LocomotionController c(A1(), ControllerSettings{}, nullptr);
  KinematicPlant plant(c.StandingPose(0.28));
  for (int k = 0; k < 10; ++k) {
    plant.Apply(c.Step(plant.state(), Cmd(RequestedMode::kStand)).joint, kTick);
  }
  RobotStateSample bad = plant.state();
  bad.time += kTick;
  bad.q[4] = std::nan("");
  const auto& out = c.Step(bad, Cmd(RequestedMode::kStand));
  EXPECT_EQ(out.status.mode, ControllerMode::kDamp);
  EXPECT_EQ(out.status.last_fault, StateFault::kNonFinite);
  EXPECT_EQ(out.status.fault_counts[static_cast<int>(StateFault::kNonFinite)], 1);
  EXPECT_TRUE(out.joint.tau_ff.allFinite());
  EXPECT_TRUE(out.joint.q_des.allFinite());
  EXPECT_EQ(out.joint.kp.maxCoeff(), 0.0);
  EXPECT_GT(out.joint.kd.minCoeff(), 0.0);

  RobotStateSample tilted = plant.state();
  tilted.time = bad.time + kTick;
  tilted.q_WB = Eigen::Quaterniond(0.5, 0.5, 0.5, 0.5);  // not a unit... it is; rotate 120°
  RobotStateSample non_unit = plant.state();
  non_unit.time = tilted.time + kTick;
  non_unit.q_WB = Eigen::Quaterniond(2, 0, 0, 0);
  c.Step(non_unit, Cmd(RequestedMode::kStand));
  EXPECT_EQ(c.output().status.fault_counts[static_cast<int>(StateFault::kBadQuaternion)], 1);
  RobotStateSample fast = plant.state();
  fast.time = non_unit.time + kTick;
  fast.qd[2] = 500;
  c.Step(fast, Cmd(RequestedMode::kStand));
  EXPECT_EQ(c.output().status.fault_counts[static_cast<int>(StateFault::kJointSpeed)], 1);
  RobotStateSample out_of_range = plant.state();
  out_of_range.time = fast.time + kTick;
  out_of_range.q[2] = 1.0;  // calf must be negative
  c.Step(out_of_range, Cmd(RequestedMode::kStand));
  EXPECT_EQ(c.output().status.fault_counts[static_cast<int>(StateFault::kJointOutOfRange)], 1);

  // A stand command is obeyed only after kFaultHoldTime of valid samples.
  RobotStateSample s = plant.state();
  s.time = out_of_range.time;
  const double t_fault = s.time;
  double t_up = -1;
  for (int k = 0; k < 400; ++k) {
    s.time += kTick;
    c.Step(s, Cmd(RequestedMode::kStand));
    if (c.mode() == ControllerMode::kStandUp) {
      t_up = s.time;
      break;
    }
  }
  ASSERT_GT(t_up, 0);
  EXPECT_GE(t_up - t_fault, LocomotionController::kFaultHoldTime - 1e-9);
  EXPECT_LE(t_up - t_fault, LocomotionController::kFaultHoldTime + 2 * kTick);
}

TEST(LocomotionController, TimeNotIncreasingIsIgnored) {
  LocomotionController c(A1(), ControllerSettings{}, nullptr);
  KinematicPlant plant(LyingPose());
  c.Step(plant.state(), Cmd(RequestedMode::kStand));
  c.Step(plant.state(), Cmd(RequestedMode::kStand));
  EXPECT_EQ(c.output().status.ignored_samples, 1);
  EXPECT_EQ(c.output().status.fault_counts[static_cast<int>(StateFault::kNonFinite)], 0);
}

TEST(LocomotionController, ClampIsReportedAndReferenceLimited) {
  LocomotionController c(A1(), ControllerSettings{}, nullptr);
  SrbPlant plant;
  // Straight into locomotion via stand-up from the standing pose.
  LocomotionCommand cmd = Cmd(RequestedMode::kLocomotion, gait::GaitType::kTrot, 5.0);
  for (int k = 0; k < 2000; ++k) {
    const auto& out = c.Step(plant.state(), cmd);
    plant.Apply(out, kTick);
  }
  EXPECT_TRUE(c.output().status.clamp_flags & kClampVx);
  EXPECT_GT(c.output().status.clamped_commands, 1000);
  const auto& ref = c.last_problem().x_ref;
  const double yaw = ref(0, 2);
  const double v_heading = std::cos(yaw) * ref(0, 9) + std::sin(yaw) * ref(0, 10);
  // The command is clamped to vx_max; the integral correction on top is bounded by its own
  // limit, not by vx_max (issue 20: clamping the sum stopped the tracking short at vx_max).
  const double limit = 2.0 + ControllerSettings{}.mpc.velocity_integral_limit;
  EXPECT_LE(v_heading, limit + 1e-9);
}

// τ_ff of a stance leg: τ = −Jᵀ f by virtual work (finite differences of the FK), plus — when switched on — the
// torque that holds the leg's own weight (checked against LegGravityTorque, itself tested
// against the potential energy in the model tests).
class StanceTorque : public ::testing::TestWithParam<bool> {};

TEST_P(StanceTorque, MatchesVirtualWorkPlusLegGravity) {
  const bool compensate = GetParam();
  ControllerSettings settings;
  settings.gains.leg_gravity_compensation = compensate;
  LocomotionController c(A1(), settings, nullptr);
  SrbPlant plant;
  for (int k = 0; k < 900; ++k)
    plant.Apply(c.Step(plant.state(), Cmd(RequestedMode::kStand)), kTick);
  ASSERT_EQ(c.mode(), ControllerMode::kLocomotion);
  // One more sample with the body yawed and rolled, so R_WB matters.
  RobotStateSample s = plant.state();
  s.time += kTick;
  s.q_WB = Eigen::Quaterniond(Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()) *
                              Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitX()));
  // A fresh MPC tick at this sample.
  const ControllerOutput* out = &c.Step(s, Cmd(RequestedMode::kStand));
  ASSERT_EQ(c.mode(), ControllerMode::kLocomotion);

  const Eigen::Matrix3d R = s.q_WB.normalized().toRotationMatrix();
  int checked = 0;
  for (int i = 0; i < 4; ++i) {
    if (!out->stance[i]) continue;
    const Eigen::Vector3d f_W = out->foot_force_W[i];
    ASSERT_GT(f_W.z(), 1.0);
    const Eigen::Vector3d f_B = R.transpose() * f_W;
    const Eigen::Vector3d q = s.q.segment<3>(3 * i);
    for (int j = 0; j < 3; ++j) {
      const double h = 1e-6;
      Eigen::Vector3d qp = q, qm = q;
      qp[j] += h;
      qm[j] -= h;
      const Eigen::Vector3d dp =
          (model::FootPositionInBody(A1(), i, qp) - model::FootPositionInBody(A1(), i, qm)) /
          (2 * h);
      // The motor does work τ·δq on the leg; the leg pushes the ground with −f.
      const double gravity =
          compensate
              ? model::LegGravityTorque(A1(), i, q, R.transpose() * Eigen::Vector3d(0, 0, -9.81))(j)
              : 0.0;
      EXPECT_NEAR(out->joint.tau_ff[3 * i + j], -f_B.dot(dp) + gravity, 1e-6) << i << " " << j;
      if (compensate && j > 0) {
        EXPECT_GT(std::abs(gravity), 1e-3);  // the term is really there
      }
      ++checked;
    }
  }
  EXPECT_EQ(checked, 12);
  // Standing still: the forces carry the weight.
  double fz = 0;
  for (int i = 0; i < 4; ++i) fz += out->foot_force_W[i].z();
  EXPECT_NEAR(fz, c.mass() * 9.81, 0.15 * c.mass() * 9.81);
}

INSTANTIATE_TEST_SUITE_P(LocomotionController, StanceTorque, ::testing::Bool(),
                         [](const ::testing::TestParamInfo<bool>& info) {
                           return info.param ? "WithLegGravity" : "WithoutLegGravity";
                         });

// A foot that touches down takes its planned force over gains.touchdown_force_ramp: the
// same states through a controller without the ramp give the plan, and the ramped force is
// that plan times (t − stance start) / ramp, at least f_min / f_z and at most 1.
TEST(LocomotionController, TouchdownForceRampsIn) {
  ControllerSettings ramped_settings;
  const double ramp = ramped_settings.gains.touchdown_force_ramp;
  ASSERT_GT(ramp, 2 * kTick);
  ControllerSettings step_settings;
  step_settings.gains.touchdown_force_ramp = 0.0;
  LocomotionController ramped(A1(), ramped_settings, nullptr);
  LocomotionController stepped(A1(), step_settings, nullptr);
  SrbPlant plant;
  for (int k = 0; k < 900; ++k) {
    const RobotStateSample s = plant.state();
    (void)stepped.Step(s, Cmd(RequestedMode::kStand));
    plant.Apply(ramped.Step(s, Cmd(RequestedMode::kStand)), kTick);
  }
  ASSERT_EQ(ramped.mode(), ControllerMode::kLocomotion);
  int ramping = 0, full = 0;
  for (int k = 0; k < 600; ++k) {
    const RobotStateSample s = plant.state();
    const ControllerOutput& plan = stepped.Step(s, Cmd(RequestedMode::kLocomotion));
    const ControllerOutput& out = ramped.Step(s, Cmd(RequestedMode::kLocomotion));
    for (int i = 0; i < 4; ++i) {
      ASSERT_EQ(out.stance[i], plan.stance[i]) << k << " " << i;
      if (!out.stance[i]) continue;
      const double since = s.time - ramped.scheduler().leg(i).stance_start_time;
      const double fz = plan.foot_force_W[i].z();
      const double floor = fz > 0.0 ? std::min(1.0, ramped_settings.mpc.f_min / fz) : 1.0;
      const double share = std::max(std::clamp(since / ramp, 0.0, 1.0), floor);
      EXPECT_LT((out.foot_force_W[i] - share * plan.foot_force_W[i]).norm(), 1e-9) << k << " " << i;
      if (share < 1.0 && plan.foot_force_W[i].z() > 10.0) ++ramping;
      if (share >= 1.0) ++full;
    }
    plant.Apply(out, kTick);
  }
  EXPECT_GT(ramping, 8);  // several touchdowns, each ramped over a few samples
  EXPECT_GT(full, 100);
}

TEST(LocomotionController, SitDownEndsPassive) {
  LocomotionController c(A1(), ControllerSettings{}, nullptr);
  SrbPlant plant;
  for (int k = 0; k < 1000; ++k)
    plant.Apply(c.Step(plant.state(), Cmd(RequestedMode::kStand)), kTick);
  ASSERT_EQ(c.mode(), ControllerMode::kLocomotion);
  KinematicPlant kin(plant.state().q);
  kin.mutable_state().time = plant.state().time;
  bool saw_sit = false;
  for (int k = 0; k < 1500; ++k) {
    const auto& out = c.Step(kin.state(), Cmd(RequestedMode::kSit));
    saw_sit = saw_sit || out.status.mode == ControllerMode::kSitDown;
    if (out.status.mode == ControllerMode::kPassive) break;
    kin.Apply(out.joint, kTick);
  }
  EXPECT_TRUE(saw_sit);
  EXPECT_EQ(c.mode(), ControllerMode::kPassive);
  EXPECT_NEAR(kin.state().q[1], c.settings().posture.sit_joint[1], 1e-6);
  // The hips splay outward on both sides: the right legs' hip angle is negated.
  const double hip = c.settings().posture.sit_joint[0];
  ASSERT_GT(hip, 0.0);
  EXPECT_NEAR(kin.state().q[model::JointIndex(model::kFL, model::kHip)], hip, 1e-6);
  EXPECT_NEAR(kin.state().q[model::JointIndex(model::kRL, model::kHip)], hip, 1e-6);
  EXPECT_NEAR(kin.state().q[model::JointIndex(model::kFR, model::kHip)], -hip, 1e-6);
  EXPECT_NEAR(kin.state().q[model::JointIndex(model::kRR, model::kHip)], -hip, 1e-6);
}

// A ForceSolver that fails on demand, to exercise the fallback paths.
class FlakySolver final : public ForceSolver {
 public:
  bool fail = false;
  int calls = 0;
  ForceSolveInfo Solve(const mpc::MpcProblem& p, mpc::TrajectoryMatrix* forces) override {
    ++calls;
    if (fail) {
      ForceSolveInfo info;
      info.status = PlanStatus::kFailed;
      return info;
    }
    return inner_.Solve(p, forces);
  }
  std::string_view name() const override { return "flaky"; }

 private:
  BalanceForceSolver inner_;
};

TEST(LocomotionController, FailedSolveKeepsPreviousPlanThenFallsBack) {
  auto solver = std::make_unique<FlakySolver>();
  FlakySolver* flaky = solver.get();
  ControllerSettings settings;
  LocomotionController c(A1(), settings, std::move(solver));
  SrbPlant plant;
  for (int k = 0; k < 900; ++k)
    plant.Apply(c.Step(plant.state(), Cmd(RequestedMode::kStand)), kTick);
  ASSERT_EQ(c.mode(), ControllerMode::kLocomotion) << ToString(c.output().status.last_fault);
  const int calls_before = flaky->calls;
  EXPECT_GT(calls_before, 0);
  const std::uint64_t plan_seq = c.plan().seq;
  flaky->fail = true;
  // Two MPC periods: failures counted, the old plan stays (shifted), no fallback yet.
  for (int k = 0; k < 30; ++k)
    plant.Apply(c.Step(plant.state(), Cmd(RequestedMode::kStand)), kTick);
  EXPECT_GE(c.output().status.mpc_failures, 1);
  EXPECT_EQ(c.plan().seq, plan_seq);
  EXPECT_EQ(c.output().status.mpc_status, PlanStatus::kFailed);
  EXPECT_EQ(c.output().status.fallback_ticks, 0);
  // Past max_plan_age_periods: the balance fallback takes over, still carrying the weight.
  for (int k = 0; k < 100; ++k)
    plant.Apply(c.Step(plant.state(), Cmd(RequestedMode::kStand)), kTick);
  EXPECT_GT(c.output().status.fallback_ticks, 0);
  EXPECT_TRUE(c.output().status.using_fallback);
  double fz = 0;
  for (int i = 0; i < 4; ++i) fz += c.output().foot_force_W[i].z();
  EXPECT_NEAR(fz, c.mass() * 9.81, 0.2 * c.mass() * 9.81);
  EXPECT_NEAR(plant.state().p_WB.z(), 0.28, 0.03);
}

// Real-time mode: Step() never solves; a worker thread does, through the exchange.
TEST(LocomotionController, ExternalExecutionThroughPlanExchange) {
  ControllerSettings settings;
  LocomotionController c(A1(), settings, nullptr, MpcExecution::kExternal);
  std::atomic<bool> run{true};
  std::atomic<int> solved{0};
  std::thread worker([&] {
    BalanceForceSolver solver;
    PlanRequest req;
    req.problem.Resize(settings.mpc.horizon_steps);
    PlanResult res;
    res.Resize(settings.mpc.horizon_steps);
    while (run) {
      if (c.plan_exchange().WaitForRequest(&req, 0.05)) {
        SolvePlan(solver, req, &res);
        c.plan_exchange().PostResult(res);
        ++solved;
      }
    }
  });
  SrbPlant plant;
  for (int k = 0; k < 1500; ++k) {
    const auto& out = c.Step(plant.state(), Cmd(RequestedMode::kStand));
    // Lock-step style: wait for the answer to the request just posted.
    if (c.last_request_seq() > 0) {
      ASSERT_TRUE(c.plan_exchange().WaitForResult(c.last_request_seq(), 1.0));
    }
    plant.Apply(out, kTick);
  }
  run = false;
  c.plan_exchange().Shutdown();
  worker.join();
  EXPECT_GT(solved.load(), 10);
  EXPECT_GT(c.output().status.mpc_solves, 10);
  EXPECT_EQ(c.mode(), ControllerMode::kLocomotion);
  EXPECT_NEAR(plant.state().p_WB.z(), 0.28, 0.02);
  EXPECT_LT(c.output().status.plan_age_s, 2 * settings.mpc.dt + 1e-9);
}

// A swing target the leg cannot reach is counted (the nearest pose is commanded): none
// in a normal trot; with the trunk measured 0.3 m too high, every swing tick fails.
TEST(LocomotionController, CountsSwingTargetsOutOfReach) {
  LocomotionController c(A1(), ControllerSettings{}, nullptr);
  SrbPlant plant;
  const LocomotionCommand cmd = Cmd(RequestedMode::kLocomotion, gait::GaitType::kTrot, 0.3);
  for (int k = 0; k < 1500; ++k) plant.Apply(c.Step(plant.state(), cmd), kTick);
  ASSERT_EQ(c.mode(), ControllerMode::kLocomotion);
  EXPECT_EQ(c.output().status.ik_failures, 0);
  RobotStateSample lifted = plant.state();
  int swing_ticks = 0;
  for (int k = 0; k < 20; ++k) {
    lifted.time += kTick;
    lifted.p_WB.z() += 0.3 / 20;  // rising, so that the fall check does not trip
    const ControllerOutput& out = c.Step(lifted, cmd);
    for (int leg = 0; leg < 4; ++leg) swing_ticks += out.stance[leg] ? 0 : 1;
  }
  EXPECT_GT(swing_ticks, 0);
  EXPECT_GT(c.output().status.ik_failures, 0);
  EXPECT_LE(c.output().status.ik_failures, swing_ticks);
}

TEST(LocomotionController, StepDoesNotAllocate) {
  LocomotionController c(A1(), ControllerSettings{}, nullptr);
  SrbPlant plant;
  LocomotionCommand cmd = Cmd(RequestedMode::kLocomotion, gait::GaitType::kTrot, 0.3);
  for (int k = 0; k < 1500; ++k) plant.Apply(c.Step(plant.state(), cmd), kTick);  // warm up
  ASSERT_EQ(c.mode(), ControllerMode::kLocomotion);
  ::quadmpc::testing::AllocationCounter counter;
  for (int k = 0; k < 1000; ++k) {
    if (k == 300) cmd.gait = gait::GaitType::kPace;
    if (k == 600) {
      cmd.gait = gait::GaitType::kTrot;
      cmd.vx = 9.0;
    }  // clamped
    const auto& out = c.Step(plant.state(), cmd);
    plant.Apply(out, kTick);
  }
  const auto n = counter.count();
  EXPECT_EQ(n, 0);
  EXPECT_GT(c.output().status.mpc_solves, 30);
}

// The same with the real MPC on each backend (formulation + solver, gait), warm. The
// Riccati IPM backend re-sets its solver up whenever the stage input counts change
// (stance_riccati_ipm.h): proven for a constant stance pattern only; in a trot it allocates.
struct Backend {
  const char* formulation;
  const char* solver;
  gait::GaitType gait;
};
class StepWithMpc : public ::testing::TestWithParam<Backend> {};

TEST_P(StepWithMpc, DoesNotAllocate) {
  ControllerSettings settings;
  ASSERT_TRUE(mpc::ParseFormulation(GetParam().formulation, &settings.mpc.formulation));
  settings.mpc.solver = GetParam().solver;
  LocomotionController c(A1(), settings, MakeMpcForceSolver(settings.mpc));
  SrbPlant plant;
  LocomotionCommand cmd = Cmd(RequestedMode::kLocomotion, GetParam().gait, 0.3);
  for (int k = 0; k < 1500; ++k) plant.Apply(c.Step(plant.state(), cmd), kTick);  // warm up
  ASSERT_EQ(c.mode(), ControllerMode::kLocomotion);
  const std::int64_t solves_before = c.output().status.mpc_solves;
  ::quadmpc::testing::AllocationCounter counter;
  for (int k = 0; k < 500; ++k) plant.Apply(c.Step(plant.state(), cmd), kTick);
  EXPECT_EQ(counter.count(), 0);
  EXPECT_GT(c.output().status.mpc_solves - solves_before, 20) << "the MPC ran";
  EXPECT_FALSE(c.output().status.using_fallback);
}

INSTANTIATE_TEST_SUITE_P(
    Backends, StepWithMpc,
    ::testing::Values(Backend{"condensed", "dual_active_set", gait::GaitType::kTrot},
                      Backend{"sparse_all_legs", "admm", gait::GaitType::kTrot},
                      Backend{"sparse_stance", "riccati_ipm", gait::GaitType::kStand}),
    [](const auto& info) {
      return std::string(info.param.formulation) + "_" + info.param.solver + "_" +
             std::string(gait::ToString(info.param.gait));
    });

}  // namespace
}  // namespace quadmpc::control
