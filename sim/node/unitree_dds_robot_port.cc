#include "sim/node/unitree_dds_robot_port.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "robot/dds/unitree_convert.h"
#include "robot/joint_map.h"

namespace quadmpc::sim {
namespace {

namespace unitree = robot::unitree;
constexpr std::uint8_t kServoMode = 0x01;
constexpr float kPosStopF = 2.146e9f;

void ToLowState(const SensorMeasurement& m, std::uint32_t tick,
                unitree_go::msg::dds_::LowState_* out) {
  auto& imu = out->imu_state();
  imu.quaternion({static_cast<float>(m.imu_quat_WI.w()), static_cast<float>(m.imu_quat_WI.x()),
                  static_cast<float>(m.imu_quat_WI.y()), static_cast<float>(m.imu_quat_WI.z())});
  for (int i = 0; i < 3; ++i) {
    imu.gyroscope()[i] = static_cast<float>(m.imu_gyro_B[i]);
    imu.accelerometer()[i] = static_cast<float>(m.imu_accel_B[i]);
  }
  for (int j = 0; j < kNumJoints; ++j) {
    auto& motor = out->motor_state()[robot::MotorOfJoint(robot::RobotModel::kGo2, j)];
    motor.mode(kServoMode);
    motor.q(static_cast<float>(m.q[j]));
    motor.dq(static_cast<float>(m.qd[j]));
    motor.tau_est(static_cast<float>(m.tau_est[j]));
  }
  for (int leg = 0; leg < kNumLegs; ++leg) {
    out->foot_force()[leg] =
        static_cast<std::int16_t>(std::clamp(std::round(m.foot_force_raw[leg]), -32768.0, 32767.0));
  }
  out->head({0xFE, 0xEF});
  out->level_flag(0xFF);
  out->tick(tick);
}

/// False for a non-finite value or a negative gain in a servo-mode motor.
bool FromLowCmd(const unitree::LowCmd& in, MotorCommand* out) {
  for (int j = 0; j < kNumJoints; ++j) {
    const unitree::MotorCmd& motor = in.motor_cmd[robot::MotorOfJoint(robot::RobotModel::kGo2, j)];
    const bool on = motor.mode == kServoMode;
    if (on && (!std::isfinite(motor.dq) || !std::isfinite(motor.tau) || !std::isfinite(motor.kp) ||
               !std::isfinite(motor.kd) || std::isnan(motor.q) || motor.kp < 0 || motor.kd < 0)) {
      return false;
    }
    const bool position_loop = on && motor.q != kPosStopF;
    out->q_des[j] = position_loop ? motor.q : 0.0;
    out->kp[j] = position_loop ? motor.kp : 0.0;
    out->qd_des[j] = on ? motor.dq : 0.0;
    out->kd[j] = on ? motor.kd : 0.0;
    out->tau_ff[j] = on ? motor.tau : 0.0;
  }
  return true;
}

}  // namespace

UnitreeDdsRobotPort::UnitreeDdsRobotPort(const dds::DdsOptions& robot_dds, double rate)
    : participant_(robot_dds, "quadmpc-sim-unitree"),
      state_writer_(participant_.MakeWriter<unitree_go::msg::dds_::LowState_>()),
      command_reader_(participant_.MakeReader<unitree_go::msg::dds_::LowCmd_>()),
      period_us_(static_cast<std::uint32_t>(std::lround(1e6 / rate))) {}

bool UnitreeDdsRobotPort::SendSensors(const SensorMeasurement& measurement, double,
                                      const StateHeader& header) {
  ToLowState(measurement, static_cast<std::uint32_t>(header.seq * period_us_), &state_msg_);
  return state_writer_.Write(state_msg_);
}

void UnitreeDdsRobotPort::NoteDamping(const MotorCommand& command) {
  const bool damping = (command.kp.array() == 0.0).all() && (command.tau_ff.array() == 0.0).all() &&
                       (command.kd.array() > 0.0).any();
  if (driving_seen_ && damping) {
    ++damping_events_;
    const double wall =
        std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
    std::printf("quadmpc-sim: unitree-dds: damping command received at wall %.6f (event %llu)\n",
                wall, static_cast<unsigned long long>(damping_events_));
    std::fflush(stdout);
  }
  driving_seen_ = !damping;
}

bool UnitreeDdsRobotPort::TakeCommand(MotorCommand* command, std::uint64_t* state_seq) {
  while (command_reader_.Take(&command_msg_)) {
    command_ = unitree::FromDds(command_msg_);
    if (unitree::LowCmdCrc(command_) != command_.crc) {
      if (++bad_crc_ <= 5)
        std::fprintf(stderr, "quadmpc-sim: unitree-dds: LowCmd_ with a bad CRC dropped\n");
      continue;
    }
    if (!FromLowCmd(command_, command)) {
      if (++bad_values_ <= 5)
        std::fprintf(stderr, "quadmpc-sim: unitree-dds: LowCmd_ out of range dropped\n");
      continue;
    }
    ++commands_;
    NoteDamping(*command);
    *state_seq = command_.reserve / period_us_;
    return true;
  }
  return false;
}

void UnitreeDdsRobotPort::WaitForCommand(std::chrono::nanoseconds timeout) {
  (void)command_reader_.WaitForData(timeout);  // false on timeout: the caller looks at the clock
}

std::string UnitreeDdsRobotPort::Describe() const {
  char text[192];
  std::snprintf(text, sizeof text,
                "unitree-dds: LowCmds %llu, dropped bad CRC %llu, out of range %llu, "
                "damping events %llu",
                static_cast<unsigned long long>(commands_),
                static_cast<unsigned long long>(bad_crc_),
                static_cast<unsigned long long>(bad_values_),
                static_cast<unsigned long long>(damping_events_));
  return text;
}

}  // namespace quadmpc::sim
