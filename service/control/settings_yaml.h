// ControllerSettings from YAML (deploy/config/a1.yaml shows every key with its default).
//
// Layout: top-level sections mpc, gait, gains, posture, limits, state_check; every key
// optional (missing = default); unknown keys and sections are errors; vectors are YAML
// sequences of the exact length. Errors are collected, one message per bad field, each
// naming the line and the dotted key ("a1.yaml:7: mpc.mu: expected a number, got 'x'",
// "a1.yaml:3: unknown key 'mpc.horizon'", "a1.yaml:9: duplicate key 'gains.kp' (first at
// line 4)"), followed by ControllerSettings::Validate()'s, each with the line of the key
// it concerns ("a1.yaml:12: gains.stand_kp[0] must be in [0, 1000], got 5000"). A
// directory or an unreadable file is one message.
// Setup-time only: allocates, throws only from the *OrThrow functions.
#pragma once

#include <string>
#include <vector>

#include "service/control/controller_settings.h"

namespace quadmpc::control {

/// Parses YAML text into *settings (starting from its current values). Returns the
/// messages (empty = success; *settings then valid). `source` names the text in messages.
/// With a `robot`, validation is ValidateForRobot (the torque limit, the joint limits).
std::vector<std::string> ParseControllerSettings(const std::string& yaml_text,
                                                 ControllerSettings* settings,
                                                 const std::string& source = "<yaml>",
                                                 const model::RobotDescription* robot = nullptr);

/// Reads and parses a file; a missing file or a directory is one message.
std::vector<std::string> LoadControllerSettings(const std::string& path,
                                                ControllerSettings* settings,
                                                const model::RobotDescription* robot = nullptr);

/// As LoadControllerSettings from defaults; throws std::runtime_error listing every message.
ControllerSettings LoadControllerSettingsOrThrow(const std::string& path);

}  // namespace quadmpc::control
