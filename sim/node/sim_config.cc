#include "sim/node/sim_config.h"

#include <unistd.h>

#include <CLI/CLI.hpp>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <iterator>
#include <map>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <utility>

namespace quadmpc::sim {
namespace {

std::string Trim(std::string_view s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string_view::npos) return "";
  const auto e = s.find_last_not_of(" \t");
  return std::string(s.substr(b, e - b + 1));
}

SteppingMode ParseMode(const std::string& text) {
  if (text == "lockstep" || text == "lock-step") return SteppingMode::kLockStep;
  if (text == "realtime" || text == "real-time") return SteppingMode::kRealTime;
  throw std::invalid_argument("mode must be lockstep or realtime, got '" + text + "'");
}

StartPose ParseStartPose(const std::string& text) {
  if (text == "standing") return StartPose::kStanding;
  if (text == "lying") return StartPose::kLying;
  throw std::invalid_argument("start_pose must be standing or lying, got '" + text + "'");
}

bool ParseOnOff(const std::string& key, const std::string& text) {
  if (text == "on" || text == "true" || text == "yes") return true;
  if (text == "off" || text == "false" || text == "no") return false;
  throw std::invalid_argument(key + " must be on or off, got '" + text + "'");
}

/// The sensor model's numeric settings: YAML key (= field name in Validate()'s messages),
/// field, flag help. The flag is the key with '-' for '_'.
struct SensorKey {
  const char* key;
  double SensorSettings::*field;
  const char* help;
};
constexpr SensorKey kSensorKeys[] = {
    {"gyro_noise_density", &SensorSettings::gyro_noise_density,
     "gyro white noise [rad/s/sqrt(Hz)]"},
    {"gyro_bias_random_walk", &SensorSettings::gyro_bias_random_walk,
     "gyro bias random walk [rad/s/sqrt(s)]"},
    {"gyro_bias_initial", &SensorSettings::gyro_bias_initial, "gyro bias std at start [rad/s]"},
    {"accel_noise_density", &SensorSettings::accel_noise_density,
     "accelerometer white noise [m/s^2/sqrt(Hz)]"},
    {"accel_bias_random_walk", &SensorSettings::accel_bias_random_walk,
     "accelerometer bias random walk [m/s^2/sqrt(s)]"},
    {"accel_bias_initial", &SensorSettings::accel_bias_initial,
     "accelerometer bias std at start [m/s^2]"},
    {"tilt_noise", &SensorSettings::tilt_noise, "AHRS roll/pitch noise std [rad]"},
    {"yaw_drift_rate", &SensorSettings::yaw_drift_rate,
     "AHRS yaw drift [rad/s] (1.4544e-4 = 0.5 deg/min)"},
    {"yaw_random_walk", &SensorSettings::yaw_random_walk, "AHRS yaw random walk [rad/sqrt(s)]"},
    {"encoder_resolution", &SensorSettings::encoder_resolution,
     "joint encoder step [rad]; 0 = none"},
    {"torque_noise", &SensorSettings::torque_noise, "estimated torque noise std [N m]"},
    {"foot_force_gain", &SensorSettings::foot_force_gain, "mean foot force gain [counts/N]"},
    {"foot_force_gain_spread", &SensorSettings::foot_force_gain_spread,
     "relative std of each foot's gain"},
    {"foot_force_offset", &SensorSettings::foot_force_offset, "std of each foot's offset [counts]"},
    {"foot_force_noise", &SensorSettings::foot_force_noise, "foot force noise std [counts]"},
    {"imu_stuck_at", &SensorSettings::imu_stuck_at,
     "fault: the IMU repeats its reading from this sim time [s] on; < 0 = never"},
};

std::string FlagName(const char* key) {
  std::string flag = std::string("--") + key;
  for (char& c : flag) c = c == '_' ? '-' : c;
  return flag;
}

std::string ExecutableDir() {
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::string() : exe.parent_path().string();
}

}  // namespace

std::string_view ToString(SteppingMode mode) {
  switch (mode) {
    case SteppingMode::kLockStep:
      return "lockstep";
    case SteppingMode::kRealTime:
      return "realtime";
  }
  return "unknown";
}

std::string_view ToString(RobotInterface robot_interface) {
  switch (robot_interface) {
    case RobotInterface::kDds:
      return "dds";
    case RobotInterface::kA1Udp:
      return "a1-udp";
    case RobotInterface::kUnitreeDds:
      return "unitree-dds";
  }
  return "unknown";
}

PlantSettings SimConfig::plant_settings() const {
  PlantSettings settings = plant;
  if (watchdog_timeout) {
    settings.watchdog_timeout = *watchdog_timeout;
  } else if (mode == SteppingMode::kRealTime) {
    settings.watchdog_timeout = kRealTimeWatchdogTimeout;
  }
  return settings;
}

std::vector<std::string> SimConfig::Validate() const {
  std::vector<std::string> e = plant_settings().Validate();
  for (const std::string& s : scheduling.Validate()) e.push_back(s);
  for (const std::string& s : sensors.Validate()) e.push_back(s);
  for (std::size_t i = 0; i < plant.pushes.size(); ++i) {
    const Push& p = plant.pushes[i];
    std::ostringstream push;
    if (p.force_W.allFinite() && p.force_W.norm() > kMaxPushForce) {
      push << "pushes[" << i << "] force |(" << p.force_W.x() << ", " << p.force_W.y() << ", "
           << p.force_W.z() << ")| = " << p.force_W.norm() << " N must be <= " << kMaxPushForce
           << " N";
    } else if (std::isfinite(p.duration) && p.duration > kMaxPushDuration) {
      push << "pushes[" << i << "].duration must be <= " << kMaxPushDuration << " s, got "
           << p.duration;
    }
    if (!push.str().empty()) e.push_back(push.str());
  }
  std::ostringstream os;
  if (!(std::isfinite(rate) && rate > 0.0 && rate <= 10000.0)) {
    os << "rate must be in (0, 10000] Hz, got " << rate;
    e.push_back(os.str());
  } else if (std::isfinite(plant.step_size) && plant.step_size > 0.0) {
    const double steps = 1.0 / (rate * plant.step_size);
    if (steps < 0.5 || std::abs(steps - std::round(steps)) > 1e-6 * steps) {
      os << "rate " << rate << " Hz is not a whole number of steps of " << plant.step_size
         << " s (1 / (rate step) = " << steps << ")";
      e.push_back(os.str());
    }
  }
  if (!(std::isfinite(duration) && duration >= 0.0)) {
    e.push_back("duration must be >= 0 s, got " + std::to_string(duration));
  }
  if (robot_interface != RobotInterface::kDds && mode != SteppingMode::kRealTime) {
    e.push_back("robot_interface " + std::string(ToString(robot_interface)) +
                " needs mode realtime (a robot bridge runs on the wall clock)");
  }
  if (wait_readers < 1) {
    e.push_back("wait_readers must be >= 1, got " + std::to_string(wait_readers));
  }
  if (!(std::isfinite(command_timeout) && command_timeout > 0.0)) {
    e.push_back("command_timeout must be > 0 s, got " + std::to_string(command_timeout));
  }
  if (!(std::isfinite(resend_period) && resend_period > 0.0)) {
    e.push_back("resend_period must be > 0 s, got " + std::to_string(resend_period));
  }
  if (!(std::isfinite(status_period) && status_period >= 0.0)) {
    e.push_back("status_period must be >= 0 s, got " + std::to_string(status_period));
  }
  if (dds.domain < 0 || dds.domain > dds::kMaxDomainId) {
    e.push_back("domain must be in [0, " + std::to_string(dds::kMaxDomainId) + "], got " +
                std::to_string(dds.domain));
  }
  return e;
}

int SimConfig::steps_per_period() const {
  return static_cast<int>(std::lround(1.0 / (rate * plant.step_size)));
}

namespace {

/// "k1=v1,k2=v2" as (key, number) pairs, in order. Throws std::invalid_argument
/// "<what> '<text>': ..." naming the bad part and the keys allowed (`keys`).
std::vector<std::pair<std::string, double>> ParseNumbers(std::string_view text, const char* what,
                                                         const char* keys) {
  std::vector<std::pair<std::string, double>> items;
  const std::string prefix = std::string(what) + " '" + std::string(text) + "': ";
  std::string_view rest = text;
  while (!rest.empty()) {
    const auto comma = rest.find(',');
    const std::string item = Trim(rest.substr(0, comma));
    rest = comma == std::string_view::npos ? std::string_view() : rest.substr(comma + 1);
    const auto eq = item.find('=');
    if (eq == std::string::npos) {
      throw std::invalid_argument(prefix + "'" + item + "' is not key=value (keys " + keys + ")");
    }
    const std::string key = Trim(item.substr(0, eq));
    const std::string value_text = Trim(item.substr(eq + 1));
    try {
      std::size_t used = 0;
      const double value = std::stod(value_text, &used);
      if (used != value_text.size()) throw std::invalid_argument("trailing characters");
      items.emplace_back(key, value);
    } catch (const std::exception&) {
      throw std::invalid_argument(prefix + key + " = '" + value_text + "' is not a number");
    }
  }
  return items;
}

/// A YAML scalar as is, or a map {k: v, ...} as "k=v,...".
std::string KeyValueText(const YAML::Node& node) {
  if (node.IsScalar()) return node.as<std::string>();
  std::string text;
  for (const auto& kv : node) {
    text +=
        (text.empty() ? "" : ",") + kv.first.as<std::string>() + "=" + kv.second.as<std::string>();
  }
  return text;
}

}  // namespace

Push ParsePush(std::string_view text) {
  constexpr const char* kKeys = "t, fx, fy, fz, duration";
  Push push;
  bool have_time = false;
  for (const auto& [key, value] : ParseNumbers(text, "push", kKeys)) {
    if (key == "t") {
      push.start_time = value;
      have_time = true;
    } else if (key == "fx") {
      push.force_W.x() = value;
    } else if (key == "fy") {
      push.force_W.y() = value;
    } else if (key == "fz") {
      push.force_W.z() = value;
    } else if (key == "duration") {
      push.duration = value;
    } else {
      throw std::invalid_argument("push '" + std::string(text) + "': unknown key '" + key +
                                  "' (keys " + kKeys + ")");
    }
  }
  if (!have_time)
    throw std::invalid_argument("push '" + std::string(text) + "' needs t=<start time>");
  return push;
}

Platform ParsePlatform(std::string_view text) {
  constexpr const char* kKeys = "x_min, x_max, height";
  Platform platform;
  int seen = 0;
  for (const auto& [key, value] : ParseNumbers(text, "platform", kKeys)) {
    if (key == "x_min") {
      platform.x_min = value;
    } else if (key == "x_max") {
      platform.x_max = value;
    } else if (key == "height") {
      platform.height = value;
    } else {
      throw std::invalid_argument("platform '" + std::string(text) + "': unknown key '" + key +
                                  "' (keys " + kKeys + ")");
    }
    ++seen;
  }
  if (seen != 3) {
    throw std::invalid_argument("platform '" + std::string(text) +
                                "' needs x_min, x_max and height");
  }
  return platform;
}

void ApplyYamlFile(const std::string& path, SimConfig* config) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw std::runtime_error(path + ": is a directory, not a sim config file");
  }
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw std::runtime_error(path + ": cannot read the sim config file");
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(path + ":" + std::to_string(e.mark.line + 1) +
                             ": YAML syntax error: " + e.msg);
  }
  if (!root.IsMap() && !root.IsNull()) {
    throw std::runtime_error(path + ":" + std::to_string(root.Mark().line + 1) +
                             ": not a map of keys");
  }
  config->source = path;
  std::map<std::string, int> seen;
  for (const auto& item : root) {
    const std::string key = item.first.as<std::string>();
    const YAML::Node& v = item.second;
    const int line = item.first.Mark().line + 1;
    const std::string where = path + ":" + std::to_string(line) + ": ";
    if (const auto first = seen.find(key); first != seen.end()) {
      throw std::runtime_error(where + "duplicate key '" + key + "' (first at line " +
                               std::to_string(first->second) + ")");
    }
    seen[key] = line;
    config->source_lines[key] = line;
    try {
      if (key == "rate")
        config->rate = v.as<double>();
      else if (key == "step")
        config->plant.step_size = v.as<double>();
      else if (key == "mode")
        config->mode = ParseMode(v.as<std::string>());
      else if (key == "start_pose")
        config->start_pose = ParseStartPose(v.as<std::string>());
      else if (key == "friction")
        config->plant.friction_coefficient = v.as<double>();
      else if (key == "contact_stiffness")
        config->plant.contact_stiffness = v.as<double>();
      else if (key == "contact_dissipation")
        config->plant.contact_dissipation = v.as<double>();
      else if (key == "watchdog_timeout")
        config->watchdog_timeout = v.as<double>();
      else if (key == "rt_priority")
        config->scheduling.priority = v.as<int>();
      else if (key == "mlockall")
        config->scheduling.lock_memory = v.as<bool>();
      else if (key == "cpu")
        config->scheduling.cpu = v.as<int>();
      else if (key == "duration")
        config->duration = v.as<double>();
      else if (key == "command_timeout")
        config->command_timeout = v.as<double>();
      else if (key == "resend_period")
        config->resend_period = v.as<double>();
      else if (key == "status_period")
        config->status_period = v.as<double>();
      else if (key == "wait_readers")
        config->wait_readers = v.as<int>();
      else if (key == "urdf")
        config->plant.urdf_path = v.as<std::string>();
      else if (key == "visualize")
        config->plant.visualize = v.as<bool>();
      else if (key == "domain")
        config->dds.domain = v.as<int>();
      else if (key == "profile")
        config->dds.profile = v.as<std::string>();
      else if (key == "sensor_noise")
        config->sensors.noise = ParseOnOff(key, v.as<std::string>());
      else if (key == "sensor_delay")
        config->sensors.delay_periods = v.as<int>();
      else if (key == "sensor_seed")
        config->sensors.seed = v.as<std::uint64_t>();
      else if (key == "foot_force_along_calf") {
        config->sensors.foot_force_along_calf = ParseOnOff(key, v.as<std::string>());
      } else if (const auto* sensor_key =
                     std::find_if(std::begin(kSensorKeys), std::end(kSensorKeys),
                                  [&](const SensorKey& k) { return key == k.key; });
                 sensor_key != std::end(kSensorKeys)) {
        config->sensors.*(sensor_key->field) = v.as<double>();
      } else if (key == "pushes") {
        if (!v.IsSequence()) throw std::invalid_argument("must be a list");
        for (const auto& p : v) config->plant.pushes.push_back(ParsePush(KeyValueText(p)));
      } else if (key == "platform") {
        config->plant.platform = ParsePlatform(KeyValueText(v));
      } else {
        throw std::runtime_error(where + "unknown key '" + key + "'");
      }
    } catch (const YAML::Exception& e) {
      const YAML::Mark mark = e.mark.line >= 0 ? e.mark : v.Mark();
      const char* expected =
          key == "wait_readers" || key == "domain" || key == "sensor_delay" ? "an integer"
          : key == "sensor_seed" ? "a non-negative integer"
          : key == "visualize"   ? "true or false"
          : key == "mode" || key == "start_pose" || key == "urdf" || key == "profile" ? "a word"
                                                                                      : "a number";
      throw std::runtime_error(
          path + ":" + std::to_string(mark.line + 1) + ": key '" + key + "': expected " + expected +
          (v.IsScalar() ? ", got '" + v.Scalar() + "'"
                        : ", got a " + std::string(v.IsMap() ? "map" : "list")));
    } catch (const std::runtime_error&) {
      throw;  // ours, already "FILE:LINE: ..."
    } catch (const std::exception& e) {
      throw std::runtime_error(where + "key '" + key + "': " + e.what());
    }
  }
}

std::string WithSourceLine(const SimConfig& config, const std::string& error) {
  // Validate()'s field names and the YAML keys that set them.
  static const std::pair<const char*, const char*> kFieldKeys[] = {
      {"rate", "rate"},
      {"step_size", "step"},
      {"friction_coefficient", "friction"},
      {"contact_stiffness", "contact_stiffness"},
      {"contact_dissipation", "contact_dissipation"},
      {"watchdog_timeout", "watchdog_timeout"},
      {"duration", "duration"},
      {"command_timeout", "command_timeout"},
      {"resend_period", "resend_period"},
      {"status_period", "status_period"},
      {"wait_readers", "wait_readers"},
      {"urdf_path", "urdf"},
      {"domain", "domain"},
      {"pushes[", "pushes"},
      {"platform", "platform"},
      {"sensor_delay ", "sensor_delay"},
  };
  auto at_line = [&](const char* key) -> std::optional<std::string> {
    const auto it = config.source_lines.find(key);
    if (it == config.source_lines.end()) return std::nullopt;
    return config.source + ":" + std::to_string(it->second) + ": " + error;
  };
  for (const auto& [field, key] : kFieldKeys) {
    if (error.rfind(field, 0) != 0) continue;
    return at_line(key).value_or(error);
  }
  // The sensor keys are the field names; "foot_force_gain " is not "foot_force_gain_spread".
  for (const SensorKey& k : kSensorKeys) {
    if (error.rfind(std::string(k.key) + " ", 0) != 0) continue;
    return at_line(k.key).value_or(error);
  }
  return error;
}

std::string ResolveUrdfPath(const std::string& path) {
  if (!path.empty()) return path;
  if (const char* env = std::getenv("QUADMPC_URDF"); env != nullptr && *env) return env;
  const std::string installed = ExecutableDir() + "/../share/quadmpc/models/a1.urdf";
  if (std::ifstream(installed).good()) return installed;
  return QUADMPC_SOURCE_DIR "/models/a1.urdf";
}

namespace {

/// The flags of quadmpc-sim. Each replaces one setting of the YAML file (--config), which is
/// read after the command line: a flag's value is kept and applied over the file's, and the
/// file's line for that key is forgotten (an error about the value is then not the file's).
class FlagOverrides {
 public:
  explicit FlagOverrides(CLI::App* app) : app_(app) {}

  /// --name VALUE replaces the file's `key` by set(value, config).
  template <class T, class Set>
  CLI::Option* Add(const std::string& name, const std::string& help, const char* key, Set set) {
    auto value = std::make_shared<T>();
    CLI::Option* option = app_->add_option(name, *value, help);
    Keep(option, key, [value, set](SimConfig* c) { set(*value, c); });
    return option;
  }
  /// --name (no value) sets a bool setting.
  template <class Set>
  CLI::Option* AddFlag(const std::string& name, const std::string& help, const char* key, Set set) {
    auto value = std::make_shared<bool>(false);
    CLI::Option* option = app_->add_flag(name, *value, help);
    Keep(option, key, [value, set](SimConfig* c) { set(*value, c); });
    return option;
  }
  /// The given flags over `config` (in the order they were added).
  void ApplyTo(SimConfig* config) const {
    for (const Override& o : overrides_) {
      if (o.option->count() == 0) continue;
      if (o.key != nullptr) config->source_lines.erase(o.key);
      o.apply(config);
    }
  }

 private:
  struct Override {
    CLI::Option* option;
    const char* key;
    std::function<void(SimConfig*)> apply;
  };
  void Keep(CLI::Option* option, const char* key, std::function<void(SimConfig*)> apply) {
    overrides_.push_back({option, key, std::move(apply)});
  }
  CLI::App* app_;
  std::vector<Override> overrides_;
};

void AddStepFlags(FlagOverrides* f) {
  f->Add<double>("--rate", "RobotState / control rate [Hz] (500)", "rate",
                 [](double v, SimConfig* c) { c->rate = v; });
  f->Add<double>("--step", "physics step [s] (0.0005)", "step",
                 [](double v, SimConfig* c) { c->plant.step_size = v; });
  f->Add<std::string>("--mode", "lockstep (default) or realtime", "mode",
                      [](const std::string& v, SimConfig* c) { c->mode = ParseMode(v); });
  f->Add<double>("--duration", "sim time to run [s]; 0 = until SIGINT (0)", "duration",
                 [](double v, SimConfig* c) { c->duration = v; });
  f->Add<double>("--command-timeout", "lock-step wait for each JointCommand [s wall] (1.0)",
                 "command_timeout", [](double v, SimConfig* c) { c->command_timeout = v; });
  f->Add<double>("--resend-period",
                 "lock-step: publish an unanswered state again after [s wall] (0.05)",
                 "resend_period", [](double v, SimConfig* c) { c->resend_period = v; });
  f->Add<int>("--wait-readers",
              "start stepping once this many RobotState + SensorState readers are matched (1)",
              "wait_readers", [](int v, SimConfig* c) { c->wait_readers = v; });
  f->Add<double>("--watchdog-timeout",
                 "motor watchdog: damp after this long without a command [s sim time] "
                 "(0.05 lock-step, 0.25 real time)",
                 "watchdog_timeout", [](double v, SimConfig* c) { c->watchdog_timeout = v; });
  f->Add<double>("--status-period", "status line period [s wall]; 0 = off (1)", "status_period",
                 [](double v, SimConfig* c) { c->status_period = v; });
  f->Add<int>("--rt-priority", "SCHED_FIFO priority 1-99 for the sim's threads (0 = off)",
              "rt_priority", [](int v, SimConfig* c) { c->scheduling.priority = v; });
  f->AddFlag("--mlockall", "lock the sim's memory (mlockall)", "mlockall",
             [](bool v, SimConfig* c) { c->scheduling.lock_memory = v; });
  f->Add<int>("--cpu", "run on this CPU only (affinity); -1 = any", "cpu",
              [](int v, SimConfig* c) { c->scheduling.cpu = v; });
}

void AddWorldFlags(FlagOverrides* f) {
  f->Add<std::string>(
      "--start-pose", "standing (default) or lying", "start_pose",
      [](const std::string& v, SimConfig* c) { c->start_pose = ParseStartPose(v); });
  f->Add<double>("--friction", "ground friction coefficient (0.8)", "friction",
                 [](double v, SimConfig* c) { c->plant.friction_coefficient = v; });
  // Pushes add to the file's.
  f->Add<std::vector<std::string>>("--push",
                                   "push on the trunk, e.g. t=5.0,fy=60,duration=0.1 (repeatable)",
                                   nullptr, [](const std::vector<std::string>& v, SimConfig* c) {
                                     for (const std::string& p : v)
                                       c->plant.pushes.push_back(ParsePush(p));
                                   });
  f->Add<std::string>(
      "--platform",
      "raised platform for the feet, e.g. x_min=1.0,x_max=3.0,height=0.02 "
      "(a box across every y; off by default)",
      "platform", [](const std::string& v, SimConfig* c) { c->plant.platform = ParsePlatform(v); });
  f->Add<std::string>("--urdf", "robot URDF (models/a1.urdf)", "urdf",
                      [](const std::string& v, SimConfig* c) { c->plant.urdf_path = v; });
  f->AddFlag("--visualize", "open the Simbody visualizer (needs a display)", "visualize",
             [](bool v, SimConfig* c) { c->plant.visualize = v; });
}

void AddSensorFlags(FlagOverrides* f) {
  const char* group = "Sensor model (SensorState)";
  f->Add<std::string>("--sensor-noise", "on (default) or off: perfect sensors (the delay stays)",
                      "sensor_noise",
                      [](const std::string& v, SimConfig* c) {
                        c->sensors.noise = ParseOnOff("--sensor-noise", v);
                      })
      ->group(group);
  f->Add<int>("--sensor-delay", "sensor delay [control periods] (1)", "sensor_delay",
              [](int v, SimConfig* c) { c->sensors.delay_periods = v; })
      ->group(group);
  f->Add<std::uint64_t>("--sensor-seed", "seed of the sensor noise (1)", "sensor_seed",
                        [](std::uint64_t v, SimConfig* c) { c->sensors.seed = v; })
      ->group(group);
  f->Add<std::string>("--foot-force-along-calf",
                      "on (default): the foot sensor reads the force along the calf",
                      "foot_force_along_calf",
                      [](const std::string& v, SimConfig* c) {
                        c->sensors.foot_force_along_calf = ParseOnOff("--foot-force-along-calf", v);
                      })
      ->group(group);
  for (const SensorKey& key : kSensorKeys) {
    std::ostringstream help;
    help << key.help << " (" << SensorSettings{}.*(key.field) << ")";
    f->Add<double>(FlagName(key.key), help.str(), key.key,
                   [field = key.field](double v, SimConfig* c) { c->sensors.*field = v; })
        ->group(group);
  }
}

void AddDdsAndRobotFlags(FlagOverrides* f, CLI::App* app, SimConfig* config) {
  f->Add<int>("--domain", "DDS domain id (QUADMPC_DOMAIN, 0)", "domain",
              [](int v, SimConfig* c) { c->dds.domain = v; });
  f->Add<std::string>("--profile", "DDS profile: default, loopback or FILE.xml (QUADMPC_PROFILE)",
                      "profile", [](const std::string& v, SimConfig* c) { c->dds.profile = v; });
  f->Add<std::string>("--robot-interface",
                      "dds (default: SensorState/JointCommand), a1-udp (a fake A1 on UDP) or "
                      "unitree-dds (rt/lowstate + rt/lowcmd); the last two real time only",
                      nullptr,
                      [](const std::string& v, SimConfig* c) {
                        if (v == "a1-udp") c->robot_interface = RobotInterface::kA1Udp;
                        if (v == "unitree-dds") c->robot_interface = RobotInterface::kUnitreeDds;
                      })
      ->check(CLI::IsMember({"dds", "a1-udp", "unitree-dds"}));
  // Flags only (no file key): they write the config directly.
  app->add_option("--unitree-domain", config->unitree_domain,
                  "unitree-dds: DDS domain of rt/lowstate and rt/lowcmd (default: --domain)")
      ->check(CLI::Range(-1, dds::kMaxDomainId));
  app->add_option("--a1-address", config->a1_address, "a1-udp: IPv4 address to bind (127.0.0.1)");
  app->add_option("--a1-port", config->a1_port, "a1-udp: UDP port to bind (8007)")
      ->check(CLI::Range(1, 65535));
}

}  // namespace

int ParseCommandLine(int argc, char** argv, SimConfig* config) {
  CLI::App app{
      "quadmpc-sim: the Simbody A1 as a DDS participant (RobotState and SensorState out, "
      "JointCommand in)"};
  std::string config_file;
  app.add_option("--config", config_file, "YAML config file (flags override it)");
  FlagOverrides flags(&app);
  AddStepFlags(&flags);
  AddWorldFlags(&flags);
  AddDdsAndRobotFlags(&flags, &app, config);
  AddSensorFlags(&flags);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) { return app.exit(e); }
  try {
    config->dds = dds::DdsOptions::FromEnvironment("sim");
    if (!config_file.empty()) ApplyYamlFile(config_file, config);
    flags.ApplyTo(config);
    config->plant.urdf_path = ResolveUrdfPath(config->plant.urdf_path);
    const std::vector<std::string> errors = config->Validate();
    if (!errors.empty()) {
      for (const std::string& e : errors)
        std::cerr << "quadmpc-sim: " << WithSourceLine(*config, e) << "\n";
      return 2;
    }
  } catch (const std::exception& e) {
    std::cerr << "quadmpc-sim: " << e.what() << "\n";
    return 2;
  }
  return -1;
}

}  // namespace quadmpc::sim
