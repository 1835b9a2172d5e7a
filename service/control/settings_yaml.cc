#include "service/control/settings_yaml.h"

#include <cctype>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>
#include <stdexcept>

#include <yaml-cpp/yaml.h>

namespace quadmpc::control {
namespace {

using Setter = std::function<bool(const YAML::Node&, std::string* why)>;

std::string Where(const std::string& source, const YAML::Node& node) {
  const YAML::Mark mark = node.Mark();
  return source + ":" + std::to_string(mark.line + 1);
}

std::string Text(const YAML::Node& node) {
  if (node.IsScalar()) return "'" + node.Scalar() + "'";
  if (node.IsSequence()) return "a sequence";
  if (node.IsMap()) return "a map";
  return "nothing";
}

Setter Number(double* v) {
  return [v](const YAML::Node& n, std::string* why) {
    double x;
    if (!n.IsScalar() || !YAML::convert<double>::decode(n, x)) {
      *why = "expected a number, got " + Text(n);
      return false;
    }
    *v = x;
    return true;
  };
}
Setter Integer(int* v) {
  return [v](const YAML::Node& n, std::string* why) {
    int x;
    if (!n.IsScalar() || !YAML::convert<int>::decode(n, x)) {
      *why = "expected an integer, got " + Text(n);
      return false;
    }
    *v = x;
    return true;
  };
}
Setter Boolean(bool* v) {
  return [v](const YAML::Node& n, std::string* why) {
    bool x;
    if (!n.IsScalar() || !YAML::convert<bool>::decode(n, x)) {
      *why = "expected true or false, got " + Text(n);
      return false;
    }
    *v = x;
    return true;
  };
}
Setter String(std::string* v) {
  return [v](const YAML::Node& n, std::string* why) {
    if (!n.IsScalar()) {
      *why = "expected a name, got " + Text(n);
      return false;
    }
    *v = n.Scalar();
    return true;
  };
}
template <int N>
Setter Vector(Eigen::Matrix<double, N, 1>* v) {
  return [v](const YAML::Node& n, std::string* why) {
    if (!n.IsSequence() || n.size() != static_cast<std::size_t>(N)) {
      *why = "expected a sequence of " + std::to_string(N) + " numbers, got " +
             (n.IsSequence() ? std::to_string(n.size()) + " elements" : Text(n));
      return false;
    }
    Eigen::Matrix<double, N, 1> x;
    for (int i = 0; i < N; ++i) {
      if (!n[i].IsScalar() || !YAML::convert<double>::decode(n[i], x[i])) {
        *why = "element " + std::to_string(i) + ": expected a number, got " + Text(n[i]);
        return false;
      }
    }
    *v = x;
    return true;
  };
}

template <std::size_t N>
Setter Array(std::array<double, N>* v) {
  return [v](const YAML::Node& n, std::string* why) {
    Eigen::Matrix<double, static_cast<int>(N), 1> x;
    if (!Vector<static_cast<int>(N)>(&x)(n, why)) return false;
    for (std::size_t i = 0; i < N; ++i) (*v)[i] = x[static_cast<int>(i)];
    return true;
  };
}
Setter Source(estimation::Source* v) {
  return [v](const YAML::Node& n, std::string* why) {
    if (n.IsScalar() && estimation::ParseSource(n.Scalar(), v)) return true;
    *why = "expected sensors or ground_truth, got " + Text(n);
    return false;
  };
}

Setter FormulationName(mpc::Formulation* v) {
  return [v](const YAML::Node& n, std::string* why) {
    if (n.IsScalar() && mpc::ParseFormulation(n.Scalar(), v)) return true;
    *why = "expected condensed, sparse_all_legs or sparse_stance, got " + Text(n);
    return false;
  };
}

Setter Filter(estimation::Filter* v) {
  return [v](const YAML::Node& n, std::string* why) {
    if (n.IsScalar() && estimation::ParseFilter(n.Scalar(), v)) return true;
    *why = "expected kf, bias_kf or inekf, got " + Text(n);
    return false;
  };
}

using Section = std::map<std::string, Setter>;

Section EstimationSection(estimation::EstimationSettings* e) {
  estimation::KalmanNoise& n = e->noise;
  estimation::ContactSettings& c = e->contact;
  estimation::DivergenceSettings& d = e->divergence;
  estimation::InvariantEkfNoise& i = e->inekf;
  return {
      {"source", Source(&e->source)},
      {"filter", Filter(&e->filter)},
      {"noise.accel", Number(&n.accel)},
      {"noise.position", Number(&n.position)},
      {"noise.foot", Number(&n.foot)},
      {"noise.kinematics_position", Number(&n.kinematics_position)},
      {"noise.kinematics_velocity", Number(&n.kinematics_velocity)},
      {"noise.foot_height", Number(&n.foot_height)},
      {"noise.zero_velocity", Number(&n.zero_velocity)},
      {"noise.accel_bias_walk", Number(&n.accel_bias_walk)},
      {"noise.accel_bias_initial", Number(&n.accel_bias_initial)},
      {"inekf.gyro", Number(&i.gyro)},
      {"inekf.accel", Number(&i.accel)},
      {"inekf.foot", Number(&i.foot)},
      {"inekf.gyro_bias_walk", Number(&i.gyro_bias_walk)},
      {"inekf.accel_bias_walk", Number(&i.accel_bias_walk)},
      {"inekf.gyro_bias_initial", Number(&i.gyro_bias_initial)},
      {"inekf.accel_bias_initial", Number(&i.accel_bias_initial)},
      {"inekf.orientation_initial", Number(&i.orientation_initial)},
      {"inekf.kinematics_position", Number(&i.kinematics_position)},
      {"inekf.kinematics_velocity", Number(&i.kinematics_velocity)},
      {"inekf.foot_height", Number(&i.foot_height)},
      {"inekf.zero_velocity", Number(&i.zero_velocity)},
      {"inekf.ahrs_heading", Number(&i.ahrs_heading)},
      {"inekf.ahrs_tilt", Number(&i.ahrs_tilt)},
      {"contact.force_offset", Array<4>(&c.force_offset)},
      {"contact.force_gain", Array<4>(&c.force_gain)},
      {"contact.force_on_stance", Number(&c.force_on_stance)},
      {"contact.force_on_swing", Number(&c.force_on_swing)},
      {"contact.force_off", Number(&c.force_off)},
      {"contact.offset_tracking_time", Number(&c.offset_tracking_time)},
      {"contact.force_along_calf", Boolean(&c.force_along_calf)},
      {"divergence.slip_velocity", Number(&d.slip_velocity)},
      {"divergence.max_velocity_innovation", Number(&d.max_velocity_innovation)},
      {"divergence.max_position_innovation", Number(&d.max_position_innovation)},
      {"divergence.max_time", Number(&d.max_time)},
      {"divergence.converge_time", Number(&d.converge_time)},
      {"stationary_gyro", Number(&e->stationary_gyro)},
      {"stationary_accel", Number(&e->stationary_accel)},
      {"stuck_imu_samples", Integer(&e->stuck_imu_samples)},
      {"sensor_delay", Number(&e->sensor_delay)},
      {"foot_contact_modulus", Number(&e->foot_contact_modulus)},
  };
}

std::map<std::string, Section> Schema(ControllerSettings* s) {
  std::map<std::string, Section> schema;
  MpcSettings& m = s->mpc;
  schema["mpc"] = {
      {"formulation", FormulationName(&m.formulation)},
      {"solver", String(&m.solver)},
      {"horizon_steps", Integer(&m.horizon_steps)},
      {"dt", Number(&m.dt)},
      {"eps_abs", Number(&m.eps_abs)},
      {"eps_rel", Number(&m.eps_rel)},
      {"max_iterations", Integer(&m.max_iterations)},
      {"warm_start", Boolean(&m.warm_start)},
      {"warm_start_shift", Boolean(&m.warm_start_shift)},
      {"state_weight", Vector<12>(&m.state_weight)},
      {"force_weight", Vector<3>(&m.force_weight)},
      {"mu", Number(&m.mu)},
      {"f_min", Number(&m.f_min)},
      {"f_max", Number(&m.f_max)},
      {"max_plan_age_periods", Number(&m.max_plan_age_periods)},
      {"inertia_scale", Number(&m.inertia_scale)},
      {"velocity_integral_gain", Number(&m.velocity_integral_gain)},
      {"velocity_integral_limit", Number(&m.velocity_integral_limit)},
      {"yaw_rate_integral_limit", Number(&m.yaw_rate_integral_limit)},
      {"reference_blend_accel", Number(&m.reference_blend_accel)},
      {"height_integral_gain", Number(&m.height_integral_gain)},
      {"height_integral_limit", Number(&m.height_integral_limit)},
  };
  GaitSettings& g = s->gait;
  Section gait = {
      {"step_height", Number(&g.step_height)},
      {"liftoff_window", Number(&g.scheduler.liftoff_window)},
      {"early_contact_min_progress", Number(&g.scheduler.early_contact_min_progress)},
      {"late_timeout", Number(&g.scheduler.late_timeout)},
      {"late_count_after", Number(&g.scheduler.late_count_after)},
      {"min_stance_fraction", Number(&g.scheduler.min_stance_fraction)},
      {"use_contact_sensing", Boolean(&g.scheduler.use_contact_sensing)},
      {"prediction_substep", Number(&g.scheduler.prediction_substep)},
      {"raibert_gain", Number(&g.foothold.raibert_gain)},
      {"capture_point_gain", Number(&g.foothold.capture_point_gain)},
      {"centripetal_gain", Number(&g.foothold.centripetal_gain)},
      {"max_offset", Number(&g.foothold.max_offset)},
      {"touchdown_velocity", Number(&g.swing.touchdown_velocity)},
      {"max_reach_down", Number(&g.swing.max_reach_down)},
  };
  for (int i = 0; i < gait::kNumGaitTypes; ++i) {
    const std::string name(gait::ToString(static_cast<gait::GaitType>(i)));
    gait["period." + name] = Number(&g.period[i]);
    if (i != 0) gait["duty." + name] = Number(&g.duty[i]);  // the stand gait: always 1
  }
  schema["gait"] = gait;
  GainSettings& k = s->gains;
  schema["gains"] = {
      {"swing_kp", Vector<3>(&k.swing_kp)},
      {"swing_kd", Vector<3>(&k.swing_kd)},
      {"stance_kd", Vector<3>(&k.stance_kd)},
      {"stand_kp", Vector<3>(&k.stand_kp)},
      {"stand_kd", Vector<3>(&k.stand_kd)},
      {"damp_kd", Number(&k.damp_kd)},
      {"torque_limit", Number(&k.torque_limit)},
      {"touchdown_force_ramp", Number(&k.touchdown_force_ramp)},
      {"leg_gravity_compensation", Boolean(&k.leg_gravity_compensation)},
  };
  PostureSettings& p = s->posture;
  schema["posture"] = {
      {"stand_up_duration", Number(&p.stand_up_duration)},
      {"sit_down_duration", Number(&p.sit_down_duration)},
      {"stand_height", Number(&p.stand_height)},
      {"sit_joint", Vector<3>(&p.sit_joint)},
  };
  LimitSettings& l = s->limits;
  schema["limits"] = {
      {"vx_max", Number(&l.vx_max)},
      {"vy_max", Number(&l.vy_max)},
      {"yaw_rate_max", Number(&l.yaw_rate_max)},
      {"height_min", Number(&l.height_min)},
      {"height_max", Number(&l.height_max)},
      {"step_height_min", Number(&l.step_height_min)},
      {"step_height_max", Number(&l.step_height_max)},
      {"period_min", Number(&l.period_min)},
      {"period_max", Number(&l.period_max)},
      {"accel_max", Number(&l.accel_max)},
      {"yaw_accel_max", Number(&l.yaw_accel_max)},
      {"height_rate_max", Number(&l.height_rate_max)},
  };
  StateCheckSettings& c = s->state_check;
  schema["state_check"] = {
      {"max_speed", Number(&c.max_speed)},
      {"max_angular_rate", Number(&c.max_angular_rate)},
      {"max_joint_speed", Number(&c.max_joint_speed)},
      {"joint_limit_margin", Number(&c.joint_limit_margin)},
      {"quaternion_norm_tolerance", Number(&c.quaternion_norm_tolerance)},
      {"max_tilt", Number(&c.max_tilt)},
  };
  schema["estimation"] = EstimationSection(&s->estimation);
  return schema;
}

// Line (1-based) of each dotted key the file sets ("gains.stand_kp"), and of each
// section ("gains"), for the messages of validation.
using Lines = std::map<std::string, int>;

// "FILE:LINE: duplicate key ..." when `key` was seen in this map already (yaml-cpp
// keeps both; the last would win).
bool Duplicate(const YAML::Node& key_node, const std::string& shown,
               std::map<std::string, int>* seen, const std::string& source,
               std::vector<std::string>* errors) {
  const std::string key = key_node.as<std::string>();
  const int line = key_node.Mark().line + 1;
  const auto it = seen->find(key);
  if (it == seen->end()) {
    (*seen)[key] = line;
    return false;
  }
  errors->push_back(Where(source, key_node) + ": duplicate key '" + shown + "' (first at line " +
                    std::to_string(it->second) + ")");
  return true;
}

// Applies the map `node` to `section`; nested maps extend the key with a dot
// ("period.trot").
void ApplyMap(const YAML::Node& node, const std::string& prefix, const std::string& section_name,
              const Section& section, const std::string& source, std::vector<std::string>* errors,
              Lines* lines) {
  std::map<std::string, int> seen;
  for (const auto& kv : node) {
    const std::string key = kv.first.as<std::string>();
    const std::string full = prefix.empty() ? key : prefix + "." + key;
    if (Duplicate(kv.first, section_name + "." + full, &seen, source, errors)) continue;
    (*lines)[section_name + "." + full] = kv.first.Mark().line + 1;
    const auto it = section.find(full);
    if (it == section.end()) {
      if (kv.second.IsMap()) {
        bool any = false;
        for (const auto& entry : section) any = any || entry.first.rfind(full + ".", 0) == 0;
        if (any) {
          ApplyMap(kv.second, full, section_name, section, source, errors, lines);
          continue;
        }
      }
      errors->push_back(Where(source, kv.first) + ": unknown key '" + section_name + "." + full +
                        "'");
      continue;
    }
    std::string why;
    if (!it->second(kv.second, &why)) {
      errors->push_back(Where(source, kv.second) + ": " + section_name + "." + full + ": " + why);
    }
  }
}

// `message` from Validate() with the line of the field it is about: the field it starts
// with if the file set it, else another field it names that the file set (a range whose
// bounds come from other keys), else the field's section; "SOURCE: message (default
// value)" only when the file sets nothing it concerns.
std::string WithLine(const std::string& source, const std::string& message, const Lines& lines) {
  const std::string field = message.substr(0, message.find_first_of(" ["));
  auto at = [&](int line) { return source + ":" + std::to_string(line) + ": " + message; };
  if (const auto it = lines.find(field); it != lines.end()) return at(it->second);
  int best = 0;
  std::size_t best_position = std::string::npos;
  for (const auto& [key, line] : lines) {
    if (key.find('.') == std::string::npos) continue;
    for (std::size_t p = message.find(key); p != std::string::npos; p = message.find(key, p + 1)) {
      const std::size_t end = p + key.size();
      const bool whole =
          (p == 0 || message[p - 1] == ' ' || message[p - 1] == '(') &&
          (end == message.size() || !(std::isalnum(static_cast<unsigned char>(message[end])) ||
                                      message[end] == '_' || message[end] == '.'));
      if (whole && p < best_position) {
        best_position = p;
        best = line;
      }
    }
  }
  if (best > 0) return at(best);
  if (const auto it = lines.find(field.substr(0, field.find('.'))); it != lines.end()) {
    return at(it->second);
  }
  return source + ": " + message + " (default value)";
}

}  // namespace

std::vector<std::string> ParseControllerSettings(const std::string& yaml_text,
                                                 ControllerSettings* settings,
                                                 const std::string& source,
                                                 const model::RobotDescription* robot) {
  std::vector<std::string> errors;
  YAML::Node root;
  try {
    root = YAML::Load(yaml_text);
  } catch (const YAML::Exception& e) {
    errors.push_back(source + ":" + std::to_string(e.mark.line + 1) +
                     ": YAML syntax error: " + e.msg);
    return errors;
  }
  ControllerSettings candidate = *settings;
  Lines lines;
  if (root.IsNull()) {
    // An empty file: all defaults.
  } else if (!root.IsMap()) {
    errors.push_back(source + ": expected a map of sections at the top level");
    return errors;
  } else {
    const std::map<std::string, Section> schema = Schema(&candidate);
    std::map<std::string, int> seen;
    for (const auto& kv : root) {
      const std::string name = kv.first.as<std::string>();
      if (Duplicate(kv.first, name, &seen, source, &errors)) continue;
      lines[name] = kv.first.Mark().line + 1;
      const auto it = schema.find(name);
      if (it == schema.end()) {
        errors.push_back(Where(source, kv.first) + ": unknown section '" + name + "'");
        continue;
      }
      if (kv.second.IsNull()) continue;
      if (!kv.second.IsMap()) {
        errors.push_back(Where(source, kv.second) + ": " + name + ": expected a map, got " +
                         Text(kv.second));
        continue;
      }
      ApplyMap(kv.second, "", name, it->second, source, &errors, &lines);
    }
  }
  const std::vector<std::string> invalid =
      robot != nullptr ? candidate.ValidateForRobot(*robot) : candidate.Validate();
  for (const std::string& m : invalid) errors.push_back(WithLine(source, m, lines));
  if (errors.empty()) *settings = candidate;
  return errors;
}

std::vector<std::string> LoadControllerSettings(const std::string& path,
                                                ControllerSettings* settings,
                                                const model::RobotDescription* robot) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    return {"settings file '" + path + "' is a directory, not a YAML file"};
  }
  std::ifstream in(path);
  if (!in) return {"cannot read settings file '" + path + "'"};
  std::stringstream text;
  text << in.rdbuf();
  return ParseControllerSettings(text.str(), settings, path, robot);
}

ControllerSettings LoadControllerSettingsOrThrow(const std::string& path) {
  ControllerSettings settings;
  const std::vector<std::string> errors = LoadControllerSettings(path, &settings);
  if (!errors.empty()) {
    std::string all = "invalid controller settings:";
    for (const std::string& e : errors) all += "\n  " + e;
    throw std::runtime_error(all);
  }
  return settings;
}

}  // namespace quadmpc::control
