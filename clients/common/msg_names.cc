#include "clients/common/msg_names.h"

#include <array>
#include <cctype>

namespace quadmpc::clients {
namespace {

constexpr std::array<const char*, 5> kModes = {"passive", "stand", "locomotion", "sit", "damp"};
constexpr std::array<const char*, 7> kGaits = {"stand", "trot",  "walk",  "pace",
                                               "bound", "pronk", "gallop"};
constexpr std::array<const char*, 7> kStates = {
    "passive", "standing_up", "standing", "locomotion", "sitting_down", "damp", "fault"};
constexpr std::array<const char*, 8> kMpcStatuses = {
    "not_run", "solved",          "inaccurate",       "failed",
    "late",    "invalid_problem", "non_finite_input", "non_finite_output"};
constexpr std::array<const char*, 11> kQpStatuses = {
    "not_run",           "solved",          "solved_inaccurate",   "max_iterations",
    "primal_infeasible", "dual_infeasible", "non_finite_input",    "non_finite_solution",
    "invalid_input",     "unsupported",     "constraints_violated"};
constexpr std::array<const char*, 7> kFaults = {
    "none", "stale_state", "invalid_state", "fallen", "mpc", "commands_refused", "estimator"};
constexpr std::array<const char*, 3> kSources = {"other", "mission", "teleop"};
constexpr std::array<const char*, 14> kRejections = {
    "none",           "non_finite", "bad_quaternion", "joint_range", "joint_speed",
    "base_speed",     "position",   "torque",         "foot_force",  "imu",
    "time_backwards", "time_jump",  "seq_jump",       "stuck_sensor"};

template <std::size_t N>
const char* NameOf(const std::array<const char*, N>& names, unsigned value) {
  return value < N ? names[value] : "unknown";
}

bool EqualsIgnoreCase(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (std::tolower(static_cast<unsigned char>(a[i])) !=
        std::tolower(static_cast<unsigned char>(b[i]))) {
      return false;
    }
  }
  return true;
}

template <std::size_t N>
std::optional<unsigned> IndexOf(const std::array<const char*, N>& names, std::string_view text) {
  for (unsigned i = 0; i < N; ++i) {
    if (EqualsIgnoreCase(names[i], text)) return i;
  }
  return std::nullopt;
}

template <std::size_t N>
std::string Join(const std::array<const char*, N>& names) {
  std::string out;
  for (const char* name : names) {
    if (!out.empty()) out += '|';
    out += name;
  }
  return out;
}

}  // namespace

const char* ToString(msg::Mode mode) { return NameOf(kModes, mode); }
const char* ToString(msg::Gait gait) { return NameOf(kGaits, gait); }
const char* ToString(msg::ControllerState state) { return NameOf(kStates, state); }
const char* ToString(msg::MpcStatus status) { return NameOf(kMpcStatuses, status); }
const char* ToString(msg::QpStatus status) { return NameOf(kQpStatuses, status); }
const char* ToString(msg::Fault fault) { return NameOf(kFaults, fault); }
const char* ToString(msg::StateRejection rejection) { return NameOf(kRejections, rejection); }
const char* ToString(msg::CommandSource source) { return NameOf(kSources, source); }

std::optional<msg::Mode> ParseMode(std::string_view text) {
  if (auto i = IndexOf(kModes, text)) return static_cast<msg::Mode>(*i);
  return std::nullopt;
}
std::optional<msg::Gait> ParseGait(std::string_view text) {
  if (auto i = IndexOf(kGaits, text)) return static_cast<msg::Gait>(*i);
  return std::nullopt;
}

std::string ModeChoices() { return Join(kModes); }
std::string GaitChoices() { return Join(kGaits); }

}  // namespace quadmpc::clients
