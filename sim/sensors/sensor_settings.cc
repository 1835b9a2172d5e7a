#include "sim/sensors/sensor_settings.h"

#include <cmath>
#include <cstdio>
#include <sstream>

namespace quadmpc::sim {
namespace {

// Appends "<name> must be in [lo, hi], got v" (lo_open: "(lo, hi]") when v is outside.
void CheckRange(std::vector<std::string>& errors, const char* name, double value, double lo,
                double hi, bool lo_open = false) {
  const bool ok = std::isfinite(value) && (lo_open ? value > lo : value >= lo) && value <= hi;
  if (ok) return;
  std::ostringstream os;
  os << name << " must be in " << (lo_open ? "(" : "[") << lo << ", " << hi << "], got " << value;
  errors.push_back(os.str());
}

}  // namespace

std::vector<std::string> SensorSettings::Validate() const {
  std::vector<std::string> e;
  if (delay_periods < 0 || delay_periods > kMaxSensorDelayPeriods) {
    e.push_back("sensor_delay must be in [0, " + std::to_string(kMaxSensorDelayPeriods) +
                "] periods, got " + std::to_string(delay_periods));
  }
  CheckRange(e, "gyro_noise_density", gyro_noise_density, 0.0, 0.01);
  CheckRange(e, "gyro_bias_random_walk", gyro_bias_random_walk, 0.0, 0.01);
  CheckRange(e, "gyro_bias_initial", gyro_bias_initial, 0.0, 0.1);
  CheckRange(e, "accel_noise_density", accel_noise_density, 0.0, 0.1);
  CheckRange(e, "accel_bias_random_walk", accel_bias_random_walk, 0.0, 0.1);
  CheckRange(e, "accel_bias_initial", accel_bias_initial, 0.0, 1.0);
  CheckRange(e, "tilt_noise", tilt_noise, 0.0, 0.1);
  CheckRange(e, "yaw_drift_rate", yaw_drift_rate, 0.0, 0.01);
  CheckRange(e, "yaw_random_walk", yaw_random_walk, 0.0, 0.01);
  CheckRange(e, "encoder_resolution", encoder_resolution, 0.0, 0.01);
  CheckRange(e, "torque_noise", torque_noise, 0.0, 10.0);
  CheckRange(e, "foot_force_gain", foot_force_gain, 0.0, 1000.0, /*lo_open=*/true);
  CheckRange(e, "foot_force_gain_spread", foot_force_gain_spread, 0.0, 0.5);
  CheckRange(e, "imu_stuck_at", imu_stuck_at, -1.0, 1e6);
  CheckRange(e, "foot_force_offset", foot_force_offset, 0.0, 1000.0);
  CheckRange(e, "foot_force_noise", foot_force_noise, 0.0, 1000.0);
  return e;
}

std::string SensorSettings::Describe() const {
  char line[400];
  if (!noise) {
    std::snprintf(line, sizeof line, "noise off (perfect sensors), delay %d period(s)%s",
                  delay_periods, imu_stuck_at >= 0.0 ? ", IMU stuck (imu_stuck_at)" : "");
    return line;
  }
  std::snprintf(
      line, sizeof line,
      "noise on, delay %d period(s), seed %llu, gyro %.3g rad/s/rtHz (bias walk %.3g), "
      "accel %.3g m/s^2/rtHz (bias walk %.3g), tilt %.3g rad, yaw drift %.3g deg/min, "
      "encoder %.3g rad, tau %.3g N m, foot force %.3g counts/N +-%.0f%% offset %.3g noise "
      "%.3g%s",
      delay_periods, static_cast<unsigned long long>(seed), gyro_noise_density,
      gyro_bias_random_walk, accel_noise_density, accel_bias_random_walk, tilt_noise,
      yaw_drift_rate * 180.0 / M_PI * 60.0, encoder_resolution, torque_noise, foot_force_gain,
      foot_force_gain_spread * 100.0, foot_force_offset, foot_force_noise,
      foot_force_along_calf ? " along the calf" : "");
  std::string text = line;
  if (imu_stuck_at >= 0.0) {
    std::snprintf(line, sizeof line, ", IMU stuck from t=%.3f s", imu_stuck_at);
    text += line;
  }
  return text;
}

}  // namespace quadmpc::sim
