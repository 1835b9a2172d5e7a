#include "clients/teleop/teleop_keys.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "clients/common/msg_names.h"

namespace quadmpc::clients {
namespace {

void RequirePositive(std::vector<std::string>* out, const char* name, double value) {
  if (!(value > 0.0) || !std::isfinite(value)) {
    out->push_back(std::string(name) + " must be > 0, got " + std::to_string(value));
  }
}

void RequireRange(std::vector<std::string>* out, const char* min_name, double min,
                  const char* max_name, double max) {
  if (!(min <= max)) {
    out->push_back(std::string(min_name) + " must be <= " + max_name + ", got " +
                   std::to_string(min) + " > " + std::to_string(max));
  }
}

double Step(double value, double step, double limit) {
  // Rounded to 1e-9 so repeated presses print 0.3, not 0.30000000000000004.
  const double next = std::round((value + step) * 1e9) / 1e9;
  return std::clamp(next, -limit, limit);
}

double StepRange(double value, double step, double lo, double hi) {
  const double next = std::round((value + step) * 1e9) / 1e9;
  return std::clamp(next, lo, hi);
}

void OnVelocityKey(TeleopCommand* c) {
  if (c->mode == msg::MODE_STAND) c->mode = msg::MODE_LOCOMOTION;
}

bool ParseNumber(const std::string& text, double* value) {
  if (text.empty()) return false;
  char* end = nullptr;
  errno = 0;
  *value = std::strtod(text.c_str(), &end);
  return errno == 0 && end != nullptr && *end == '\0' && std::isfinite(*value);
}

}  // namespace

std::vector<std::string> TeleopSettings::Validate() const {
  std::vector<std::string> out;
  RequirePositive(&out, "vx_step", vx_step);
  RequirePositive(&out, "vy_step", vy_step);
  RequirePositive(&out, "yaw_rate_step", yaw_rate_step);
  RequirePositive(&out, "vx_max", vx_max);
  RequirePositive(&out, "vy_max", vy_max);
  RequirePositive(&out, "yaw_rate_max", yaw_rate_max);
  RequirePositive(&out, "height_step", height_step);
  RequirePositive(&out, "height_min", height_min);
  RequireRange(&out, "height_min", height_min, "height_max", height_max);
  if (default_height < height_min || default_height > height_max) {
    out.push_back("default_height must be in [height_min, height_max], got " +
                  std::to_string(default_height));
  }
  RequirePositive(&out, "step_height_step", step_height_step);
  RequirePositive(&out, "step_height_min", step_height_min);
  RequireRange(&out, "step_height_min", step_height_min, "step_height_max", step_height_max);
  if (default_step_height < step_height_min || default_step_height > step_height_max) {
    out.push_back("default_step_height must be in [step_height_min, step_height_max], got " +
                  std::to_string(default_step_height));
  }
  return out;
}

bool TeleopCommand::operator==(const TeleopCommand& o) const {
  return mode == o.mode && gait == o.gait && vx == o.vx && vy == o.vy && yaw_rate == o.yaw_rate &&
         body_height == o.body_height && step_height == o.step_height &&
         gait_period == o.gait_period;
}

KeyEffect ApplyKey(int key, const TeleopSettings& s, const ReportedHeights& reported,
                   TeleopCommand* c) {
  const TeleopCommand before = *c;
  switch (key) {
    case 'w':
    case 'W':
    case kKeyUp:
      c->vx = Step(c->vx, s.vx_step, s.vx_max);
      OnVelocityKey(c);
      break;
    case 's':
    case 'S':
    case kKeyDown:
      c->vx = Step(c->vx, -s.vx_step, s.vx_max);
      OnVelocityKey(c);
      break;
    case 'a':
    case 'A':
      c->vy = Step(c->vy, s.vy_step, s.vy_max);
      OnVelocityKey(c);
      break;
    case 'd':
    case 'D':
      c->vy = Step(c->vy, -s.vy_step, s.vy_max);
      OnVelocityKey(c);
      break;
    case 'q':
    case 'Q':
    case kKeyLeft:
      c->yaw_rate = Step(c->yaw_rate, s.yaw_rate_step, s.yaw_rate_max);
      OnVelocityKey(c);
      break;
    case 'e':
    case 'E':
    case kKeyRight:
      c->yaw_rate = Step(c->yaw_rate, -s.yaw_rate_step, s.yaw_rate_max);
      OnVelocityKey(c);
      break;
    case ' ':
      c->vx = c->vy = c->yaw_rate = 0.0;
      break;
    case '0':
    case '1':
    case '2':
    case '3':
    case '4':
    case '5':
    case '6': {
      static constexpr msg::Gait kGaits[] = {msg::GAIT_STAND, msg::GAIT_TROT,  msg::GAIT_WALK,
                                             msg::GAIT_PACE,  msg::GAIT_BOUND, msg::GAIT_PRONK,
                                             msg::GAIT_GALLOP};
      c->gait = kGaits[key - '0'];
      if (c->mode == msg::MODE_STAND) c->mode = msg::MODE_LOCOMOTION;
      break;
    }
    case 'u':
    case 'U':
      c->mode = msg::MODE_STAND;
      break;
    case 'j':
    case 'J':
      c->mode = msg::MODE_SIT;
      break;
    case 'p':
    case 'P':
      c->mode = msg::MODE_PASSIVE;
      break;
    case 'x':
    case 'X':
      c->mode = msg::MODE_DAMP;
      break;
    case '+':
    case '=':
    case '-':
    case '_': {
      const double sign = (key == '+' || key == '=') ? 1.0 : -1.0;
      double base = c->body_height;
      if (base <= 0.0) base = reported.body_height > 0.0 ? reported.body_height : s.default_height;
      c->body_height = StepRange(base, sign * s.height_step, s.height_min, s.height_max);
      break;
    }
    case '[':
    case ']': {
      const double sign = key == ']' ? 1.0 : -1.0;
      double base = c->step_height;
      if (base <= 0.0) {
        base = reported.step_height > 0.0 ? reported.step_height : s.default_step_height;
      }
      c->step_height =
          StepRange(base, sign * s.step_height_step, s.step_height_min, s.step_height_max);
      break;
    }
    case 'h':
    case 'H':
    case '?':
      return KeyEffect::kHelp;
    case 'b':
    case 'B':
      return KeyEffect::kEStop;
    case 'r':
    case 'R':
      return KeyEffect::kEStopRelease;
    case kKeyEscape:
    case kKeyCtrlC:
      return KeyEffect::kQuit;
    default:
      return KeyEffect::kNone;
  }
  return *c == before ? KeyEffect::kNone : KeyEffect::kChanged;
}

std::vector<std::string> ApplyAssignments(const std::vector<std::string>& words, TeleopCommand* c) {
  std::vector<std::string> errors;
  for (const std::string& word : words) {
    const auto eq = word.find('=');
    if (eq == std::string::npos || eq == 0) {
      errors.push_back("'" + word + "' is not key=value");
      continue;
    }
    const std::string key = word.substr(0, eq);
    const std::string value = word.substr(eq + 1);
    double number = 0.0;
    if (key == "mode") {
      if (auto mode = ParseMode(value)) {
        c->mode = *mode;
      } else {
        errors.push_back("mode: '" + value + "' is not one of " + ModeChoices());
      }
      continue;
    }
    if (key == "gait") {
      if (auto gait = ParseGait(value)) {
        c->gait = *gait;
      } else {
        errors.push_back("gait: '" + value + "' is not one of " + GaitChoices());
      }
      continue;
    }
    double* target = key == "vx"            ? &c->vx
                     : key == "vy"          ? &c->vy
                     : key == "yaw_rate"    ? &c->yaw_rate
                     : key == "height"      ? &c->body_height
                     : key == "step_height" ? &c->step_height
                     : key == "gait_period" ? &c->gait_period
                                            : nullptr;
    if (target == nullptr) {
      errors.push_back("unknown key '" + key +
                       "' (known: mode, gait, vx, vy, yaw_rate, height, step_height, gait_period)");
      continue;
    }
    if (!ParseNumber(value, &number)) {
      errors.push_back(key + ": '" + value + "' is not a finite number");
      continue;
    }
    if ((target == &c->body_height || target == &c->step_height || target == &c->gait_period) &&
        number < 0.0) {
      errors.push_back(key + " must be >= 0, got " + value);
      continue;
    }
    *target = number;
  }
  return errors;
}

std::string Describe(const TeleopCommand& c) {
  char buffer[256];
  std::snprintf(buffer, sizeof(buffer),
                "mode %s gait %s vx %.2f vy %.2f yaw_rate %.2f height %.3f step_height %.3f "
                "gait_period %.3f",
                ToString(c.mode), ToString(c.gait), c.vx, c.vy, c.yaw_rate, c.body_height,
                c.step_height, c.gait_period);
  return buffer;
}

}  // namespace quadmpc::clients
