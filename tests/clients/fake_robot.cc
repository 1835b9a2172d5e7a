// A stand-in for quadmpc-sim + quadmpc-service in client tests: publishes RobotState
// (2 ms of sim time per step, faster than real time), answers each with a JointCommand
// (state_seq), publishes FootForces and, every 15th step, a ControllerStatus whose MPC
// solve time cycles 1, 2, 3 ms, and the state it answers as its estimate (ground-truth
// mode). The trunk follows the latest GaitCommand exactly
// (stand up over 1 s, walk at the commanded heading-frame velocity, sit down), so the
// mission summary is known in advance.
//
//   fake_robot DOMAIN [--fall-at T] [--missed N] [--step-us US]
//
// --fall-at T: from sim time T the trunk is at 0.10 m with 40 degrees of roll.
// --missed N: RobotState.missed_commands reports N.
// --step-us US: wall-clock sleep per step (default 500, i.e. 4x real time).
//
//   fake_robot DOMAIN --answer-only
//
// Only the service's part, for a real quadmpc-sim: answers every RobotState with a
// passive JointCommand (zero torque and gains) carrying its state_seq.
#include <signal.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <deque>
#include <string>
#include <thread>

#include "idl/dds/participant.h"

namespace {
std::atomic<bool> g_stop{false};
void OnSignal(int) { g_stop = true; }
}  // namespace

int main(int argc, char** argv) {
  namespace dds = quadmpc::dds;
  namespace msg = quadmpc::msg;
  if (argc < 2) return 2;
  double fall_at = -1.0;
  unsigned missed = 0;
  int step_us = 500;
  for (int i = 2; i + 1 < argc; i += 2) {
    if (!std::strcmp(argv[i], "--fall-at")) fall_at = std::atof(argv[i + 1]);
    if (!std::strcmp(argv[i], "--missed")) missed = std::atoi(argv[i + 1]);
    if (!std::strcmp(argv[i], "--step-us")) step_us = std::atoi(argv[i + 1]);
  }
  signal(SIGTERM, OnSignal);
  signal(SIGINT, OnSignal);
  bool answer_only = false;
  for (int i = 2; i < argc; ++i) answer_only |= !std::strcmp(argv[i], "--answer-only");

  dds::DdsOptions options;
  options.domain = std::atoi(argv[1]);
  options.profile = "loopback";
  dds::Participant participant(options, "fake_robot");
  if (answer_only) {
    auto state_reader = participant.MakeReader<msg::RobotState>();
    auto command_writer = participant.MakeWriter<msg::JointCommand>();
    msg::RobotState in;
    msg::JointCommand passive;
    uint64_t n = 0;
    while (!g_stop) {
      if (!state_reader.WaitForData(std::chrono::milliseconds(100))) continue;
      while (state_reader.Take(&in)) {
        passive.seq(++n);
        passive.state_seq(in.seq());
        passive.stamp(in.stamp());
        (void)command_writer.Write(passive);
      }
    }
    return 0;
  }
  auto state_writer = participant.MakeWriter<msg::RobotState>();
  auto joint_writer = participant.MakeWriter<msg::JointCommand>();
  auto forces_writer = participant.MakeWriter<msg::FootForces>();
  auto status_writer = participant.MakeWriter<msg::ControllerStatus>();
  auto command_reader = participant.MakeReader<msg::GaitCommand>();
  // Wait for the runner (it reads RobotState and JointCommand) before starting the clock.
  state_writer.WaitForMatch(std::chrono::seconds(20));
  joint_writer.WaitForMatch(std::chrono::seconds(5));

  constexpr double kDt = 0.002;
  msg::GaitCommand command;  // passive until something arrives
  msg::RobotState state;
  msg::JointCommand joint;
  msg::FootForces forces;
  msg::ControllerStatus status;
  double x = 0, y = 0, z = 0.08, yaw = 0, t = 0;
  double vx_w = 0, vy_w = 0, yaw_rate = 0;
  uint64_t seq = 0;
  msg::ControllerState controller = msg::STATE_PASSIVE;
  const double stand_rate = 0.2;  // m/s: lying 0.08 m -> 0.28 m in 1 s
  // Like the service: a command with apply_at (sim time) waits until t reaches it; the
  // mission runner publishes its schedule ahead, in t order.
  std::deque<msg::GaitCommand> pending;
  msg::GaitCommand incoming;
  while (!g_stop) {
    while (command_reader.Take(&incoming)) pending.push_back(incoming);  // published in t order
    while (!pending.empty() && !(pending.front().apply_at() > t + 1e-9)) {
      command = pending.front();
      pending.pop_front();
    }
    const double target = command.body_height() > 0 ? command.body_height() : 0.28;
    vx_w = vy_w = yaw_rate = 0;
    switch (command.mode()) {
      case msg::MODE_STAND:
      case msg::MODE_LOCOMOTION:
        if (z < target - 1e-9) {
          z = std::min(target, z + stand_rate * kDt);
          controller = msg::STATE_STANDING_UP;
        } else {
          z = target;
          controller =
              command.mode() == msg::MODE_STAND ? msg::STATE_STANDING : msg::STATE_LOCOMOTION;
          if (controller == msg::STATE_LOCOMOTION) {
            vx_w = std::cos(yaw) * command.vx() - std::sin(yaw) * command.vy();
            vy_w = std::sin(yaw) * command.vx() + std::cos(yaw) * command.vy();
            yaw_rate = command.yaw_rate();
          }
        }
        break;
      case msg::MODE_SIT:
        z = std::max(0.08, z - stand_rate * kDt);
        controller = z > 0.08 ? msg::STATE_SITTING_DOWN : msg::STATE_PASSIVE;
        break;
      default:
        controller = command.mode() == msg::MODE_DAMP ? msg::STATE_DAMP : msg::STATE_PASSIVE;
        break;
    }
    x += vx_w * kDt;
    y += vy_w * kDt;
    yaw += yaw_rate * kDt;
    t += kDt;
    ++seq;
    double roll = 0.0, height = z;
    if (fall_at >= 0 && t >= fall_at) {
      roll = 40.0 * M_PI / 180.0;
      height = 0.10;
    }
    // q = Rz(yaw) * Rx(roll)
    const double cy = std::cos(yaw / 2), sy = std::sin(yaw / 2);
    const double cr = std::cos(roll / 2), sr = std::sin(roll / 2);
    state.seq(seq);
    state.stamp(t);
    state.sim_session(12345);
    state.position({x, y, height});
    state.orientation({cy * cr, cy * sr, sy * sr, sy * cr});
    state.linear_velocity({vx_w, vy_w, 0});
    state.angular_velocity_world({0, 0, yaw_rate});
    state.angular_velocity_body({0, 0, yaw_rate});
    const double phase = std::fmod(t / 0.4, 1.0);
    const bool pair_a = phase < 0.5;
    const bool walking = controller == msg::STATE_LOCOMOTION;
    const bool stance[4] = {!walking || pair_a, !walking || !pair_a, !walking || !pair_a,
                            !walking || pair_a};
    int n_stance = 0;
    for (bool s : stance) n_stance += s;
    for (int i = 0; i < 4; ++i) {
      state.foot_contact()[i] = stance[i];
      state.foot_normal_force()[i] = stance[i] ? 12.0 * 9.81 / n_stance : 0.0;
    }
    state.missed_commands(missed);
    if (!state_writer.Write(state)) continue;

    joint.seq(seq);
    joint.state_seq(seq);
    joint.stamp(t);
    if (!joint_writer.Write(joint)) continue;

    forces.seq(seq);
    forces.state_seq(seq);
    forces.stamp(t);
    for (int i = 0; i < 4; ++i) {
      forces.stance()[i] = stance[i];
      forces.force()[i] = {0.0, 0.0, stance[i] ? 12.0 * 9.81 / n_stance : 0.0};
      const double hx = (i < 2 ? 0.18 : -0.18), hy = (i % 2 == 0 ? -0.13 : 0.13);
      forces.foothold()[i] = {x + std::cos(yaw) * hx - std::sin(yaw) * hy,
                              y + std::sin(yaw) * hx + std::cos(yaw) * hy, 0.0};
    }
    (void)forces_writer.Write(forces);

    if (seq % 15 == 0) {
      static unsigned solves = 0;
      ++solves;
      status.seq(seq / 15);
      status.state_seq(seq);
      status.stamp(t);
      status.state(controller);
      status.mode(command.mode());
      status.gait(command.gait());
      status.phase(phase);
      status.vx(command.vx());
      status.vy(command.vy());
      status.yaw_rate(command.yaw_rate());
      status.body_height(target);
      status.measured_height(height);
      status.mpc_status(msg::MPC_SOLVED);
      status.mpc_solve_time(0.001 * (1 + solves % 3));
      status.mpc_iterations(10 + solves % 7);
      status.mpc_solves(solves);
      status.horizon_steps(16);
      status.mpc_dt(0.03);
      // As the service in ground-truth mode: it steps on the state it received.
      status.estimation_source(msg::ESTIMATION_GROUND_TRUTH);
      status.estimator_health(msg::ESTIMATOR_OFF);
      status.estimated_position() = state.position();
      status.estimated_orientation() = state.orientation();
      status.estimated_velocity() = state.linear_velocity();
      status.contact_believed() = state.foot_contact();
      (void)status_writer.Write(status);
    }
    std::this_thread::sleep_for(std::chrono::microseconds(step_us));
  }
  return 0;
}
