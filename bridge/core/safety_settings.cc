#include "bridge/core/safety_settings.h"

#include <cmath>
#include <sstream>

namespace quadmpc::bridge {
namespace {

void CheckRange(std::vector<std::string>* errors, const char* name, double value, double low,
                double high, bool low_open, const char* unit) {
  const bool ok = std::isfinite(value) && (low_open ? value > low : value >= low) && value <= high;
  if (ok) return;
  std::ostringstream message;
  message << name << " must be in " << (low_open ? "(" : "[") << low << ", " << high << "] " << unit
          << ", got " << value;
  errors->push_back(message.str());
}

}  // namespace

SafetySettings SafetySettings::FromRobot(const model::RobotDescription& robot) {
  SafetySettings settings;
  for (int j = 0; j < kNumJoints; ++j) {
    settings.q_lower[j] = robot.lower_limits()[j];
    settings.q_upper[j] = robot.upper_limits()[j];
    settings.max_speed[j] = robot.velocity_limits()[j];
    settings.max_torque[j] = robot.effort_limits()[j];
  }
  return settings;
}

std::vector<std::string> SafetySettings::Validate() const {
  std::vector<std::string> errors;
  CheckRange(&errors, "staleness_timeout", staleness_timeout, 0.0, 1.0, true, "s");
  CheckRange(&errors, "soft_start_time", soft_start_time, 0.0, 10.0, false, "s");
  CheckRange(&errors, "quick_resume_within", quick_resume_within, 0.0, 1.0, false, "s");
  CheckRange(&errors, "max_kp", max_kp, 0.0, 1000.0, false, "N·m/rad");
  CheckRange(&errors, "max_kd", max_kd, 0.0, 100.0, false, "N·m·s/rad");
  CheckRange(&errors, "damping_kd", damping_kd, 0.0, max_kd, false, "N·m·s/rad");
  for (int j = 0; j < kNumJoints; ++j) {
    if (!(q_lower[j] < q_upper[j]) || !(max_speed[j] > 0) || !(max_torque[j] > 0)) {
      errors.push_back("joint " + std::to_string(j) +
                       " limits must have lower < upper and "
                       "positive speed and torque limits");
    }
  }
  return errors;
}

}  // namespace quadmpc::bridge
