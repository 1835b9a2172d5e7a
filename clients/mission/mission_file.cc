#include "clients/mission/mission_file.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "clients/common/msg_names.h"

namespace quadmpc::clients {
namespace {

int LineOf(const YAML::Node& node) { return node.Mark().line + 1; }

std::string Number(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

[[noreturn]] void Fail(const std::string& source, int line, const std::string& field,
                       const std::string& message) {
  std::ostringstream out;
  out << source << ':' << line << ": ";
  if (!field.empty()) out << "field '" << field << "': ";
  out << message;
  throw MissionError(out.str());
}

double ReadNumber(const std::string& source, const std::string& field, const YAML::Node& node) {
  if (!node.IsScalar()) Fail(source, LineOf(node), field, "expected a number");
  double value = 0.0;
  try {
    value = node.as<double>();
  } catch (const YAML::Exception&) {
    Fail(source, LineOf(node), field, "expected a number, got '" + node.Scalar() + "'");
  }
  if (!std::isfinite(value)) {
    Fail(source, LineOf(node), field, "must be finite, got '" + node.Scalar() + "'");
  }
  return value;
}

std::string ReadString(const std::string& source, const std::string& field,
                       const YAML::Node& node) {
  if (!node.IsScalar()) Fail(source, LineOf(node), field, "expected a word");
  return node.Scalar();
}

void RequireNonNegative(const std::string& source, const std::string& field, const YAML::Node& node,
                        double value) {
  if (value < 0.0) { Fail(source, LineOf(node), field, "must be >= 0, got " + node.Scalar()); }
}

/// Reads the key/value pairs of one map, rejecting keys outside `allowed` and keys given
/// twice (yaml-cpp keeps both; the last would win). `handler(key, value, key_line)`.
template <class Handler>
void ForEachField(const std::string& source, const YAML::Node& map, const std::string& what,
                  const std::set<std::string>& allowed, Handler handler) {
  if (!map.IsMap()) Fail(source, LineOf(map), "", what + " must be a map of key: value");
  std::map<std::string, int> seen;
  for (const auto& pair : map) {
    const std::string key = pair.first.Scalar();
    const int line = LineOf(pair.first);
    if (allowed.count(key) == 0) {
      std::string choices;
      for (const auto& a : allowed) choices += (choices.empty() ? "" : ", ") + a;
      Fail(source, line, key, "unknown key in " + what + " (known: " + choices + ")");
    }
    if (const auto first = seen.find(key); first != seen.end()) {
      Fail(source, line, key,
           "duplicate key in " + what + " (first at line " + std::to_string(first->second) + ")");
    }
    seen[key] = line;
    handler(key, pair.second, line);
  }
}

MissionCommand ParseCommand(const std::string& source, const YAML::Node& node,
                            const MissionCommand& previous) {
  static const std::set<std::string> kKeys = {
      "t", "mode", "gait", "vx", "vy", "yaw_rate", "height", "step_height", "gait_period"};
  MissionCommand command = previous;
  command.line = LineOf(node);
  bool has_t = false;
  ForEachField(source, node, "a command", kKeys,
               [&](const std::string& key, const YAML::Node& v, int) {
                 if (key == "t") {
                   command.t = ReadNumber(source, key, v);
                   has_t = true;
                 } else if (key == "mode") {
                   const std::string word = ReadString(source, key, v);
                   const auto mode = ParseMode(word);
                   if (!mode)
                     Fail(source, LineOf(v), key, "'" + word + "' is not one of " + ModeChoices());
                   command.mode = *mode;
                 } else if (key == "gait") {
                   const std::string word = ReadString(source, key, v);
                   const auto gait = ParseGait(word);
                   if (!gait)
                     Fail(source, LineOf(v), key, "'" + word + "' is not one of " + GaitChoices());
                   command.gait = *gait;
                 } else if (key == "vx") {
                   command.vx = ReadNumber(source, key, v);
                 } else if (key == "vy") {
                   command.vy = ReadNumber(source, key, v);
                 } else if (key == "yaw_rate") {
                   command.yaw_rate = ReadNumber(source, key, v);
                 } else if (key == "height") {
                   command.height = ReadNumber(source, key, v);
                   RequireNonNegative(source, key, v, command.height);
                 } else if (key == "step_height") {
                   command.step_height = ReadNumber(source, key, v);
                   RequireNonNegative(source, key, v, command.step_height);
                 } else if (key == "gait_period") {
                   command.gait_period = ReadNumber(source, key, v);
                   RequireNonNegative(source, key, v, command.gait_period);
                 }
               });
  if (!has_t) Fail(source, command.line, "t", "every command needs a time t (s)");
  return command;
}

MissionPush ParsePush(const std::string& source, const YAML::Node& node) {
  static const std::set<std::string> kKeys = {"t", "fx", "fy", "fz", "duration"};
  MissionPush push;
  push.line = LineOf(node);
  bool has_t = false;
  ForEachField(source, node, "a push", kKeys,
               [&](const std::string& key, const YAML::Node& v, int) {
                 const double value = ReadNumber(source, key, v);
                 if (key == "t") {
                   push.t = value;
                   has_t = true;
                 } else if (key == "fx") {
                   push.fx = value;
                 } else if (key == "fy") {
                   push.fy = value;
                 } else if (key == "fz") {
                   push.fz = value;
                 } else if (key == "duration") {
                   if (value <= 0.0)
                     Fail(source, LineOf(v), key, "must be > 0 s, got " + v.Scalar());
                   if (value > kMaxPushDuration) {
                     Fail(source, LineOf(v), key,
                          "must be <= " + Number(kMaxPushDuration) + " s, got " + v.Scalar());
                   }
                   push.duration = value;
                 }
               });
  if (!has_t) Fail(source, push.line, "t", "every push needs a time t (s)");
  const double force = std::sqrt(push.fx * push.fx + push.fy * push.fy + push.fz * push.fz);
  if (force > kMaxPushForce) {
    Fail(source, push.line, "fx, fy, fz",
         "|force| = " + Number(force) + " N must be <= " + Number(kMaxPushForce) +
             " N (the simulator's bound)");
  }
  return push;
}

}  // namespace

const MissionCommand* Mission::CommandAt(double t) const {
  const MissionCommand* found = nullptr;
  for (const MissionCommand& command : commands) {
    if (command.t > t) break;
    found = &command;
  }
  return found;
}

Mission ParseMission(const std::string& text, const std::string& source) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    Fail(source, e.mark.line + 1, "", "not valid YAML: " + e.msg);
  }
  if (!root.IsMap()) Fail(source, 1, "", "a mission file is a map with duration and commands");

  static const std::set<std::string> kKeys = {"name", "start_pose", "duration", "commands",
                                              "pushes"};
  Mission mission;
  mission.name = std::filesystem::path(source).stem().string();
  YAML::Node commands;
  YAML::Node pushes;
  bool has_duration = false;
  int commands_line = 1;  // of the key; line 1 (the mission's map) when it is missing
  ForEachField(source, root, "the mission", kKeys,
               [&](const std::string& key, const YAML::Node& v, int key_line) {
                 if (key == "name") {
                   mission.name = ReadString(source, key, v);
                 } else if (key == "start_pose") {
                   mission.start_pose = ReadString(source, key, v);
                   if (mission.start_pose != "lying" && mission.start_pose != "standing") {
                     Fail(source, LineOf(v), key,
                          "'" + mission.start_pose + "' is not one of lying|standing");
                   }
                 } else if (key == "duration") {
                   mission.duration = ReadNumber(source, key, v);
                   if (mission.duration <= 0.0)
                     Fail(source, LineOf(v), key, "must be > 0 s, got " + v.Scalar());
                   has_duration = true;
                 } else if (key == "commands") {
                   commands = v;
                   commands_line = key_line;
                 } else if (key == "pushes") {
                   pushes = v;
                 }
               });
  if (!has_duration) Fail(source, 1, "duration", "missing: the mission's length in s of sim time");
  if (!commands || commands.IsNull() || (commands.IsSequence() && commands.size() == 0)) {
    Fail(source, commands_line, "commands", "missing: at least one command");
  }
  if (!commands.IsSequence()) {
    Fail(source, commands_line, "commands", "must be a list of {t: ..., ...} maps");
  }
  MissionCommand previous;
  for (const auto& node : commands) {
    MissionCommand command = ParseCommand(source, node, previous);
    if (command.t < 0.0) {
      Fail(source, command.line, "t", "must be >= 0 s, got " + std::to_string(command.t));
    }
    if (!mission.commands.empty() && command.t <= previous.t) {
      Fail(source, command.line, "t",
           "times must increase: " + std::to_string(command.t) + " s after " +
               std::to_string(previous.t) + " s (line " + std::to_string(previous.line) + ")");
    }
    if (command.t >= mission.duration) {
      Fail(source, command.line, "t",
           "must be before the end of the mission (duration " + std::to_string(mission.duration) +
               " s), got " + std::to_string(command.t));
    }
    mission.commands.push_back(command);
    previous = command;
  }
  if (pushes && !pushes.IsNull()) {
    if (!pushes.IsSequence()) {
      Fail(source, LineOf(pushes), "pushes", "must be a list of {t: ..., fy: ...} maps");
    }
    for (const auto& node : pushes) {
      MissionPush push = ParsePush(source, node);
      if (push.t < 0.0 || push.t >= mission.duration) {
        Fail(source, push.line, "t", "must be in [0, duration) s, got " + std::to_string(push.t));
      }
      if (!mission.pushes.empty() && push.t < mission.pushes.back().t) {
        Fail(source, push.line, "t", "pushes must be in time order");
      }
      mission.pushes.push_back(push);
    }
  }
  return mission;
}

Mission LoadMission(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw MissionError(path + ": is a directory, not a mission file");
  }
  std::ifstream in(path);
  if (!in) throw MissionError(path + ": cannot read the mission file");
  std::stringstream text;
  text << in.rdbuf();
  return ParseMission(text.str(), path);
}

}  // namespace quadmpc::clients
