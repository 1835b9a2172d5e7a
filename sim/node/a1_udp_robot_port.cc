#include "sim/node/a1_udp_robot_port.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "robot/joint_map.h"

namespace quadmpc::sim {
namespace {

namespace a1 = robot::a1;
constexpr std::uint8_t kServoMode = 0x0A;

std::int16_t ToInt16(double value) {
  return static_cast<std::int16_t>(std::clamp(std::round(value), -32768.0, 32767.0));
}

void ToLowState(const SensorMeasurement& m, std::uint32_t tick, a1::LowState* out) {
  *out = a1::LowState{};
  out->imu.quaternion = {
      static_cast<float>(m.imu_quat_WI.w()), static_cast<float>(m.imu_quat_WI.x()),
      static_cast<float>(m.imu_quat_WI.y()), static_cast<float>(m.imu_quat_WI.z())};
  for (int i = 0; i < 3; ++i) {
    out->imu.gyroscope[i] = static_cast<float>(m.imu_gyro_B[i]);
    out->imu.accelerometer[i] = static_cast<float>(m.imu_accel_B[i]);
  }
  for (int j = 0; j < kNumJoints; ++j) {
    a1::MotorState& motor = out->motorState[robot::MotorOfJoint(robot::RobotModel::kA1, j)];
    motor.mode = kServoMode;
    motor.q = static_cast<float>(m.q[j]);
    motor.dq = static_cast<float>(m.qd[j]);
    motor.tauEst = static_cast<float>(m.tau_est[j]);
  }
  for (int leg = 0; leg < kNumLegs; ++leg) out->footForce[leg] = ToInt16(m.foot_force_raw[leg]);
  out->tick = tick;
}

void FromLowCmd(const a1::LowCmd& in, MotorCommand* out) {
  for (int j = 0; j < kNumJoints; ++j) {
    const a1::MotorCmd& motor = in.motorCmd[robot::MotorOfJoint(robot::RobotModel::kA1, j)];
    const bool on = motor.mode == kServoMode;
    const bool position_loop = on && motor.q != a1::kPosStopF;
    const bool velocity_loop = on && motor.dq != a1::kVelStopF;
    out->q_des[j] = position_loop ? motor.q : 0.0;
    out->kp[j] = position_loop ? motor.Kp : 0.0;
    out->qd_des[j] = velocity_loop ? motor.dq : 0.0;
    out->kd[j] = velocity_loop ? motor.Kd : 0.0;
    out->tau_ff[j] = on ? motor.tau : 0.0;
  }
}

}  // namespace

A1UdpRobotPort::A1UdpRobotPort(const std::string& address, int port, double rate)
    : socket_(address, port), period_us_(static_cast<std::uint32_t>(std::lround(1e6 / rate))) {}

bool A1UdpRobotPort::commander_ready() {
  if (peer_.valid()) return true;
  MotorCommand ignored;
  std::uint64_t seq = 0;
  while (TakeCommand(&ignored, &seq)) {}
  return peer_.valid();
}

bool A1UdpRobotPort::SendSensors(const SensorMeasurement& measurement, double,
                                 const StateHeader& header) {
  ToLowState(measurement, static_cast<std::uint32_t>(header.seq * period_us_), &state_);
  return ResendSensors();
}

bool A1UdpRobotPort::ResendSensors() {
  if (!peer_.valid()) return false;
  if (!a1::EncodeLowState(state_, &state_bytes_).ok()) return false;
  if (socket_.SendTo(peer_, state_bytes_.data(), state_bytes_.size())) return true;
  ++send_failures_;
  return false;
}

void A1UdpRobotPort::CountDropped(const robot::WireResult& result, long size) {
  ++dropped_;
  switch (result.status) {
    case robot::WireStatus::kWrongSize:
      ++dropped_size_;
      break;
    case robot::WireStatus::kBadCrc:
      ++dropped_crc_;
      break;
    case robot::WireStatus::kBadLevelFlag:
      ++dropped_flag_;
      break;
    default:
      ++dropped_range_;
      break;
  }
  if (dropped_ <= 5 || dropped_ % 1000 == 0) {
    std::fprintf(stderr, "quadmpc-sim: a1-udp: dropped a %ld-byte LowCmd: %s (%llu dropped)\n",
                 size, robot::Describe(result).c_str(), static_cast<unsigned long long>(dropped_));
  }
}

void A1UdpRobotPort::NoteDamping(const MotorCommand& command, double arrival) {
  // Damping: no position loop, no feed-forward, some kd (what the bridge sends when stale).
  const bool damping = (command.kp.array() == 0.0).all() && (command.tau_ff.array() == 0.0).all() &&
                       (command.kd.array() > 0.0).any();
  if (driving_seen_ && damping) {
    ++damping_events_;
    const double taken =
        std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
    std::printf(
        "quadmpc-sim: a1-udp: damping command received at wall %.6f, taken at %.6f (event %llu)\n",
        arrival > 0.0 ? arrival : taken, taken, static_cast<unsigned long long>(damping_events_));
    std::fflush(stdout);
  }
  driving_seen_ = !damping;
}

bool A1UdpRobotPort::TakeCommand(MotorCommand* command, std::uint64_t* state_seq) {
  robot::UdpEndpoint from;
  while (true) {
    double arrival = 0.0;
    const long size = socket_.Receive(packet_.data(), packet_.size(), std::chrono::microseconds(0),
                                      &from, &arrival);
    if (size < 0) return false;
    const std::size_t length = std::min(static_cast<std::size_t>(size), packet_.size());
    const robot::WireResult result = a1::DecodeLowCmd(packet_.data(), length, &command_);
    if (!result.ok()) {
      CountDropped(result, size);
      continue;
    }
    peer_ = from;
    ++commands_;
    FromLowCmd(command_, command);
    NoteDamping(*command, arrival);
    *state_seq = command_.reserve / period_us_;
    return true;
  }
}

void A1UdpRobotPort::WaitForCommand(std::chrono::nanoseconds timeout) {
  (void)socket_.WaitReadable(std::chrono::duration_cast<std::chrono::microseconds>(timeout));
}

std::string A1UdpRobotPort::Describe() const {
  char text[256];
  std::snprintf(
      text, sizeof text,
      "a1-udp: LowCmds %llu, dropped %llu (size %llu, crc %llu, flag %llu, range %llu), "
      "damping events %llu, send failures %llu",
      static_cast<unsigned long long>(commands_), static_cast<unsigned long long>(dropped_),
      static_cast<unsigned long long>(dropped_size_), static_cast<unsigned long long>(dropped_crc_),
      static_cast<unsigned long long>(dropped_flag_),
      static_cast<unsigned long long>(dropped_range_),
      static_cast<unsigned long long>(damping_events_),
      static_cast<unsigned long long>(send_failures_));
  return text;
}

}  // namespace quadmpc::sim
