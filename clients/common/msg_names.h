// Names of the DDS contract's enums (idl/common.idl) for people and files: the short
// lower-case word used on command lines and in mission files ("locomotion", "trot"),
// and parsing it back. Shared by the teleop, the mission runner and their tests.
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include "idl/common.h"

namespace quadmpc::clients {

/// "passive", "stand", "locomotion", "sit", "damp".
const char* ToString(msg::Mode mode);
/// "stand", "trot", "walk", "pace", "bound", "pronk", "gallop".
const char* ToString(msg::Gait gait);
/// "passive", "standing_up", "standing", "locomotion", "sitting_down", "damp", "fault".
const char* ToString(msg::ControllerState state);
/// "not_run", "solved", "inaccurate", "failed", "late".
const char* ToString(msg::MpcStatus status);
const char* ToString(msg::QpStatus status);
/// "none", "stale_state", "invalid_state", "fallen", "mpc".
const char* ToString(msg::Fault fault);
const char* ToString(msg::StateRejection rejection);
const char* ToString(msg::CommandSource source);

/// The mode named by `text` (case-insensitive, as ToString prints it); nullopt otherwise.
std::optional<msg::Mode> ParseMode(std::string_view text);
/// The gait named by `text` (case-insensitive, as ToString prints it); nullopt otherwise.
std::optional<msg::Gait> ParseGait(std::string_view text);

/// "passive|stand|locomotion|sit|damp" — for error messages and help texts.
std::string ModeChoices();
/// "stand|trot|walk|pace|bound|pronk|gallop".
std::string GaitChoices();

}  // namespace quadmpc::clients
