#include "service/control/mode_machine.h"

#include <cmath>

namespace quadmpc::control {

std::string_view ToString(ControllerMode mode) {
  switch (mode) {
    case ControllerMode::kPassive:
      return "passive";
    case ControllerMode::kStandUp:
      return "stand_up";
    case ControllerMode::kLocomotion:
      return "locomotion";
    case ControllerMode::kSitDown:
      return "sit_down";
    case ControllerMode::kDamp:
      return "damp";
  }
  return "unknown";
}

void ModeMachine::Enter(ControllerMode mode, double t) {
  mode_ = mode;
  mode_start_time_ = t;
  sit_posture_ = false;
}

PostureStart ModeMachine::Request(RequestedMode requested, double t) {
  const bool wants_up =
      requested == RequestedMode::kStand || requested == RequestedMode::kLocomotion;
  if (requested == RequestedMode::kPassive) {
    mode_ = ControllerMode::kPassive;
    sit_posture_ = false;
    return PostureStart::kNone;
  }
  if (requested == RequestedMode::kDamp) {
    if (mode_ != ControllerMode::kDamp) valid_since_ = t;
    mode_ = ControllerMode::kDamp;
    sit_posture_ = false;
    return PostureStart::kNone;
  }
  switch (mode_) {
    case ControllerMode::kPassive:
      if (!wants_up) break;
      Enter(ControllerMode::kStandUp, t);
      return PostureStart::kStanding;
    case ControllerMode::kDamp:
      if (!wants_up || t - valid_since_ < kFaultHoldTime) break;
      Enter(ControllerMode::kStandUp, t);
      return PostureStart::kStanding;
    case ControllerMode::kStandUp:
      if (requested != RequestedMode::kSit) break;
      Enter(ControllerMode::kSitDown, t);
      sit_posture_ = true;
      return PostureStart::kSitting;
    case ControllerMode::kLocomotion:
      if (requested == RequestedMode::kSit) {
        mode_ = ControllerMode::kSitDown;
        sit_posture_ = false;
      }
      break;
    case ControllerMode::kSitDown:
      if (!wants_up) break;
      if (sit_posture_) {
        Enter(ControllerMode::kStandUp, t);
        return PostureStart::kStanding;
      }
      mode_ = ControllerMode::kLocomotion;  // still walking: carry on, no new start time
      break;
  }
  return PostureStart::kNone;
}

void ModeMachine::Fault(double t) {
  mode_ = ControllerMode::kDamp;
  if (std::isfinite(t)) valid_since_ = t;
}

void ModeMachine::StandUpFinished(double t) { Enter(ControllerMode::kLocomotion, t); }

void ModeMachine::SitStopped(double t) {
  mode_start_time_ = t;
  sit_posture_ = true;
}

void ModeMachine::SitFinished() {
  mode_ = ControllerMode::kPassive;
  sit_posture_ = false;
}

}  // namespace quadmpc::control
