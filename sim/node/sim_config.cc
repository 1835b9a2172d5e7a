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
#include <iostream>
#include <iterator>
#include <map>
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

int ParseCommandLine(int argc, char** argv, SimConfig* config) {
  CLI::App app{
      "quadmpc-sim: the Simbody A1 as a DDS participant (RobotState and SensorState out, "
      "JointCommand in)"};
  std::string config_file, mode, start_pose, urdf, profile;
  std::vector<std::string> pushes;
  double rate = 0, step = 0, friction = 0, duration = 0, command_timeout = 0, status_period = 0;
  double resend_period = 0, watchdog_timeout = 0;
  int domain = 0, wait_readers = 0, rt_priority = 0, cpu = 0;
  bool visualize = false, mlockall = false;
  app.add_option("--config", config_file, "YAML config file (flags override it)");
  auto* o_rate = app.add_option("--rate", rate, "RobotState / control rate [Hz] (500)");
  auto* o_step = app.add_option("--step", step, "physics step [s] (0.0005)");
  auto* o_mode = app.add_option("--mode", mode, "lockstep (default) or realtime");
  auto* o_pose = app.add_option("--start-pose", start_pose, "standing (default) or lying");
  auto* o_friction = app.add_option("--friction", friction, "ground friction coefficient (0.8)");
  auto* o_duration =
      app.add_option("--duration", duration, "sim time to run [s]; 0 = until SIGINT (0)");
  auto* o_timeout = app.add_option("--command-timeout", command_timeout,
                                   "lock-step wait for each JointCommand [s wall] (1.0)");
  auto* o_resend =
      app.add_option("--resend-period", resend_period,
                     "lock-step: publish an unanswered state again after [s wall] (0.05)");
  auto* o_wait = app.add_option(
      "--wait-readers", wait_readers,
      "start stepping once this many RobotState + SensorState readers are matched (1)");
  auto* o_watchdog =
      app.add_option("--watchdog-timeout", watchdog_timeout,
                     "motor watchdog: damp after this long without a command [s sim time] "
                     "(0.05 lock-step, 0.25 real time)");
  auto* o_priority = app.add_option("--rt-priority", rt_priority,
                                    "SCHED_FIFO priority 1-99 for the sim's threads (0 = off)");
  auto* o_mlockall = app.add_flag("--mlockall", mlockall, "lock the sim's memory (mlockall)");
  auto* o_cpu = app.add_option("--cpu", cpu, "run on this CPU only (affinity); -1 = any");
  auto* o_status =
      app.add_option("--status-period", status_period, "status line period [s wall]; 0 = off (1)");
  auto* o_push = app.add_option("--push", pushes,
                                "push on the trunk, e.g. t=5.0,fy=60,duration=0.1 (repeatable)");
  std::string platform;
  auto* o_platform =
      app.add_option("--platform", platform,
                     "raised platform for the feet, e.g. x_min=1.0,x_max=3.0,height=0.02 "
                     "(a box across every y; off by default)");
  auto* o_urdf = app.add_option("--urdf", urdf, "robot URDF (models/a1.urdf)");
  auto* o_domain = app.add_option("--domain", domain, "DDS domain id (QUADMPC_DOMAIN, 0)");
  auto* o_profile = app.add_option("--profile", profile,
                                   "DDS profile: default, loopback or FILE.xml (QUADMPC_PROFILE)");
  auto* o_viz =
      app.add_flag("--visualize", visualize, "open the Simbody visualizer (needs a display)");
  std::string robot_interface;
  app.add_option(
         "--robot-interface", robot_interface,
         "dds (default: SensorState/JointCommand), a1-udp (a fake A1 on UDP) or unitree-dds "
         "(rt/lowstate + rt/lowcmd); the last two real time only")
      ->check(CLI::IsMember({"dds", "a1-udp", "unitree-dds"}));
  app.add_option("--unitree-domain", config->unitree_domain,
                 "unitree-dds: DDS domain of rt/lowstate and rt/lowcmd (default: --domain)")
      ->check(CLI::Range(-1, dds::kMaxDomainId));
  app.add_option("--a1-address", config->a1_address, "a1-udp: IPv4 address to bind (127.0.0.1)");
  app.add_option("--a1-port", config->a1_port, "a1-udp: UDP port to bind (8007)")
      ->check(CLI::Range(1, 65535));
  std::string sensor_noise, along_calf;
  int sensor_delay = 0;
  std::uint64_t sensor_seed = 0;
  auto* o_sensor_noise = app.add_option("--sensor-noise", sensor_noise,
                                        "on (default) or off: perfect sensors (the delay stays)")
                             ->group("Sensor model (SensorState)");
  auto* o_sensor_delay =
      app.add_option("--sensor-delay", sensor_delay, "sensor delay [control periods] (1)")
          ->group("Sensor model (SensorState)");
  auto* o_sensor_seed = app.add_option("--sensor-seed", sensor_seed, "seed of the sensor noise (1)")
                            ->group("Sensor model (SensorState)");
  auto* o_along_calf =
      app.add_option("--foot-force-along-calf", along_calf,
                     "on (default): the foot sensor reads the force along the calf")
          ->group("Sensor model (SensorState)");
  std::array<double, std::size(kSensorKeys)> sensor_values{};
  std::array<CLI::Option*, std::size(kSensorKeys)> sensor_options{};
  for (std::size_t i = 0; i < std::size(kSensorKeys); ++i) {
    std::ostringstream help;
    help << kSensorKeys[i].help << " (" << SensorSettings{}.*(kSensorKeys[i].field) << ")";
    sensor_options[i] = app.add_option(FlagName(kSensorKeys[i].key), sensor_values[i], help.str())
                            ->group("Sensor model (SensorState)");
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) { return app.exit(e); }
  try {
    config->dds = dds::DdsOptions::FromEnvironment("sim");
    if (!config_file.empty()) ApplyYamlFile(config_file, config);
    // A flag replaces the file's value, so an error about it is not the file's.
    const std::pair<CLI::Option*, const char*> overrides[] = {{o_rate, "rate"},
                                                              {o_step, "step"},
                                                              {o_friction, "friction"},
                                                              {o_duration, "duration"},
                                                              {o_timeout, "command_timeout"},
                                                              {o_resend, "resend_period"},
                                                              {o_status, "status_period"},
                                                              {o_wait, "wait_readers"},
                                                              {o_urdf, "urdf"},
                                                              {o_domain, "domain"}};
    for (const auto& [option, key] : overrides) {
      if (option->count()) config->source_lines.erase(key);
    }
    if (o_sensor_delay->count()) config->source_lines.erase("sensor_delay");
    for (std::size_t i = 0; i < std::size(kSensorKeys); ++i) {
      if (sensor_options[i]->count()) {
        config->source_lines.erase(kSensorKeys[i].key);
        config->sensors.*(kSensorKeys[i].field) = sensor_values[i];
      }
    }
    if (o_sensor_noise->count()) config->sensors.noise = ParseOnOff("--sensor-noise", sensor_noise);
    if (o_sensor_delay->count()) config->sensors.delay_periods = sensor_delay;
    if (o_sensor_seed->count()) config->sensors.seed = sensor_seed;
    if (o_along_calf->count())
      config->sensors.foot_force_along_calf = ParseOnOff("--foot-force-along-calf", along_calf);
    if (o_rate->count()) config->rate = rate;
    if (o_step->count()) config->plant.step_size = step;
    if (o_mode->count()) config->mode = ParseMode(mode);
    if (o_pose->count()) config->start_pose = ParseStartPose(start_pose);
    if (o_friction->count()) config->plant.friction_coefficient = friction;
    if (o_duration->count()) config->duration = duration;
    if (o_timeout->count()) config->command_timeout = command_timeout;
    if (o_resend->count()) config->resend_period = resend_period;
    if (o_status->count()) config->status_period = status_period;
    if (o_wait->count()) config->wait_readers = wait_readers;
    if (o_watchdog->count()) config->watchdog_timeout = watchdog_timeout;
    if (o_priority->count()) config->scheduling.priority = rt_priority;
    if (o_mlockall->count()) config->scheduling.lock_memory = mlockall;
    if (o_cpu->count()) config->scheduling.cpu = cpu;
    for (const std::string& p : pushes) config->plant.pushes.push_back(ParsePush(p));
    if (o_platform->count()) {
      config->source_lines.erase("platform");
      config->plant.platform = ParsePlatform(platform);
    }
    (void)o_push;
    if (o_urdf->count()) config->plant.urdf_path = urdf;
    if (o_domain->count()) config->dds.domain = domain;
    if (o_profile->count()) config->dds.profile = profile;
    if (o_viz->count()) config->plant.visualize = visualize;
    if (robot_interface == "a1-udp") config->robot_interface = RobotInterface::kA1Udp;
    if (robot_interface == "unitree-dds") config->robot_interface = RobotInterface::kUnitreeDds;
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
