// The teleop's screen as lines of text: what is commanded, what the controller applies
// and measures (from ControllerStatus), MPC solve time, faults, link health, help.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "clients/teleop/teleop_keys.h"
#include "idl/controller_status.h"

namespace quadmpc::clients {

struct StatusViewInput {
  TeleopCommand command;                        ///< What the teleop commands now.
  std::size_t commands_sent = 0;                ///< GaitCommands published.
  std::size_t write_failures = 0;               ///< Writes the middleware refused.
  bool adopted = false;                         ///< Still mirroring the controller (no key yet).
  std::optional<msg::ControllerStatus> status;  ///< Latest ControllerStatus, if any.
  double status_age_s = 0.0;                    ///< s since it arrived (wall clock).
  int service_readers = 0;                      ///< Matched GaitCommand readers.
  int domain = 0;
  std::string profile;
  std::string last_key;  ///< Shown for feedback.
  bool help = false;     ///< Show the key help.
};

/// Age after which the status is shown as stale.
inline constexpr double kStatusStaleAfter = 1.0;

std::vector<std::string> RenderStatus(const StatusViewInput& in);

/// The help text (also printed by --help).
std::vector<std::string> KeyHelp();

}  // namespace quadmpc::clients
