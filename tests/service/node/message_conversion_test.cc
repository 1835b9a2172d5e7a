// The node's message conversions: every field lands where the contract says.
#include "service/node/message_conversion.h"

#include <cmath>

#include <gtest/gtest.h>

namespace quadmpc::node {
namespace {

TEST(MessageConversion, RobotStateToCoreCopiesEveryField) {
  msg::RobotState in;
  in.stamp(3.25);
  in.position({0.1, -0.2, 0.27});
  const double s = std::sqrt(0.5);
  in.orientation({s, 0.0, 0.0, s});  // yaw 90°
  in.linear_velocity({0.5, 0.1, -0.05});
  in.angular_velocity_world({0.01, 0.02, 0.7});
  for (int j = 0; j < 12; ++j) {
    in.q()[j] = 0.1 * j;
    in.qd()[j] = -0.2 * j;
  }
  in.foot_contact({true, false, false, true});
  control::RobotStateSample out;
  ToCore(in, &out);
  EXPECT_EQ(out.time, 3.25);
  EXPECT_EQ(out.p_WB, Eigen::Vector3d(0.1, -0.2, 0.27));
  EXPECT_DOUBLE_EQ(out.q_WB.w(), s);
  EXPECT_DOUBLE_EQ(out.q_WB.z(), s);
  EXPECT_EQ(out.q_WB.x(), 0.0);
  EXPECT_EQ(out.v_WB_W, Eigen::Vector3d(0.5, 0.1, -0.05));
  EXPECT_EQ(out.w_WB_W, Eigen::Vector3d(0.01, 0.02, 0.7));
  for (int j = 0; j < 12; ++j) {
    EXPECT_EQ(out.q[j], 0.1 * j);
    EXPECT_EQ(out.qd[j], -0.2 * j);
  }
  EXPECT_EQ(out.contact, (std::array<bool, 4>{true, false, false, true}));
}

TEST(MessageConversion, GaitCommandDefaultsAndEnums) {
  msg::GaitCommand in;
  in.mode(msg::MODE_LOCOMOTION);
  in.gait(msg::GAIT_BOUND);
  in.vx(0.7);
  in.vy(-0.2);
  in.yaw_rate(0.4);
  in.body_height(0.0);  // 0 = default
  control::LocomotionCommand out;
  ToCore(in, 0.29, &out);
  EXPECT_EQ(out.mode, control::RequestedMode::kLocomotion);
  EXPECT_EQ(out.gait, gait::GaitType::kBound);
  EXPECT_EQ(out.vx, 0.7);
  EXPECT_EQ(out.vy, -0.2);
  EXPECT_EQ(out.yaw_rate, 0.4);
  EXPECT_EQ(out.height, 0.29);
  in.body_height(0.22);
  in.mode(static_cast<msg::Mode>(77));  // outside the contract: the safe choice
  ToCore(in, 0.29, &out);
  EXPECT_EQ(out.height, 0.22);
  EXPECT_EQ(out.mode, control::RequestedMode::kDamp);
}

TEST(MessageConversion, OutputToJointCommandAndForces) {
  control::ControllerOutput out;
  for (int j = 0; j < 12; ++j) {
    out.joint.tau_ff[j] = j + 0.5;
    out.joint.q_des[j] = -j;
    out.joint.qd_des[j] = 2 * j;
    out.joint.kp[j] = 40 + j;
    out.joint.kd[j] = 1 + j;
  }
  for (int leg = 0; leg < 4; ++leg) {
    out.foot_force_W[leg] = Eigen::Vector3d(leg, 2 * leg, 30 + leg);
    out.foothold_W[leg] = Eigen::Vector3d(0.1 * leg, -0.1 * leg, 0.0);
    out.stance[leg] = leg % 2 == 0;
  }
  msg::JointCommand joint;
  msg::FootForces forces;
  ToMessage(out, 11, 42, 1.5, &joint, &forces);
  EXPECT_EQ(joint.seq(), 11u);
  EXPECT_EQ(joint.state_seq(), 42u);
  EXPECT_EQ(joint.stamp(), 1.5);
  for (int j = 0; j < 12; ++j) {
    EXPECT_EQ(joint.tau_ff()[j], j + 0.5);
    EXPECT_EQ(joint.q_des()[j], -j);
    EXPECT_EQ(joint.qd_des()[j], 2 * j);
    EXPECT_EQ(joint.kp()[j], 40 + j);
    EXPECT_EQ(joint.kd()[j], 1 + j);
  }
  for (int leg = 0; leg < 4; ++leg) {
    EXPECT_EQ(forces.stance()[leg], leg % 2 == 0);
    EXPECT_EQ(forces.force()[leg][2], 30 + leg);
    EXPECT_EQ(forces.foothold()[leg][1], -0.1 * leg);
  }
}

// The MPC's and the QP's own outcomes reach the wire as they happened (not squeezed into
// MPC_FAILED), and the IK failures are counted.
TEST(MessageConversion, StatusCarriesTheQpOutcome) {
  struct Case {
    control::PlanStatus plan;
    bool qp_ran;
    qp::SolveStatus qp;
    msg::MpcStatus mpc_expected;
    msg::QpStatus qp_expected;
  };
  const Case cases[] = {
      {control::PlanStatus::kSolved, true, qp::SolveStatus::kSolved, msg::MPC_SOLVED,
       msg::QP_SOLVED},
      {control::PlanStatus::kFailed, true, qp::SolveStatus::kMaxIterations, msg::MPC_FAILED,
       msg::QP_MAX_ITERATIONS},
      {control::PlanStatus::kFailed, true, qp::SolveStatus::kPrimalInfeasible, msg::MPC_FAILED,
       msg::QP_PRIMAL_INFEASIBLE},
      {control::PlanStatus::kFailed, true, qp::SolveStatus::kSolved, msg::MPC_FAILED,
       msg::QP_CONSTRAINTS_VIOLATED},
      {control::PlanStatus::kNonFiniteInput, false, qp::SolveStatus::kNonFiniteInput,
       msg::MPC_NON_FINITE_INPUT, msg::QP_NOT_RUN},
      {control::PlanStatus::kInvalidInput, false, qp::SolveStatus::kInvalidInput,
       msg::MPC_INVALID_PROBLEM, msg::QP_NOT_RUN},
      {control::PlanStatus::kNonFiniteOutput, true, qp::SolveStatus::kSolved,
       msg::MPC_NON_FINITE_OUTPUT, msg::QP_SOLVED},
  };
  for (const Case& c : cases) {
    control::ControllerOutput out;
    out.status.mpc_status = c.plan;
    out.status.qp_ran = c.qp_ran;
    out.status.qp_status = c.qp;
    out.status.ik_failures = 7;
    msg::ControllerStatus status;
    ToMessage(out, control::LocomotionCommand{}, control::RobotStateSample{},
              estimation::EstimatorReport{}, msg::MODE_LOCOMOTION, NodeCounters{}, 1, 1, 0.0,
              &status);
    EXPECT_EQ(status.mpc_status(), c.mpc_expected) << control::ToString(c.plan);
    EXPECT_EQ(status.qp_status(), c.qp_expected) << qp::ToString(c.qp);
    EXPECT_EQ(status.ik_failures(), 7u);
  }
}

TEST(MessageConversion, StatusMeasuresVelocityInHeadingFrame) {
  control::ControllerOutput out;
  out.status.mode = control::ControllerMode::kLocomotion;
  out.status.gait = gait::GaitType::kTrot;
  out.status.mpc_status = control::PlanStatus::kFailed;
  out.status.mpc_failures = 3;
  control::RobotStateSample state;
  state.q_WB = Eigen::Quaterniond(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()));
  state.v_WB_W = Eigen::Vector3d(0.0, 0.5, 0.0);  // facing +y, moving +y: forward
  state.w_WB_W = Eigen::Vector3d(0, 0, 0.3);
  state.p_WB = Eigen::Vector3d(1, 2, 0.27);
  control::LocomotionCommand applied;
  applied.vx = 0.5;
  NodeCounters counters;
  msg::ControllerStatus status;
  const estimation::EstimatorReport ground_truth;
  ToMessage(out, applied, state, ground_truth, msg::MODE_LOCOMOTION, counters, 5, 6, 7.0, &status);
  EXPECT_EQ(status.state(), msg::STATE_LOCOMOTION);
  EXPECT_EQ(status.gait(), msg::GAIT_TROT);
  EXPECT_EQ(status.mpc_status(), msg::MPC_FAILED);
  EXPECT_EQ(status.mpc_failures(), 3u);
  EXPECT_NEAR(status.measured_vx(), 0.5, 1e-12);
  EXPECT_NEAR(status.measured_vy(), 0.0, 1e-12);
  EXPECT_EQ(status.measured_yaw_rate(), 0.3);
  EXPECT_EQ(status.measured_height(), 0.27);
  EXPECT_EQ(status.vx(), 0.5);
  EXPECT_EQ(status.estimation_source(), msg::ESTIMATION_GROUND_TRUTH);
  EXPECT_EQ(status.estimator_health(), msg::ESTIMATOR_OFF);
  EXPECT_EQ(status.estimated_position()[0], 1.0);
  EXPECT_EQ(status.estimated_velocity()[1], 0.5);
  EXPECT_NEAR(status.estimated_orientation()[3], std::sqrt(0.5), 1e-12);
  counters.stale = true;
  ToMessage(out, applied, state, ground_truth, msg::MODE_LOCOMOTION, counters, 5, 6, 7.0, &status);
  EXPECT_EQ(status.state(), msg::STATE_DAMP);
  EXPECT_EQ(status.fault(), msg::FAULT_STALE_STATE);
}

}  // namespace
}  // namespace quadmpc::node
