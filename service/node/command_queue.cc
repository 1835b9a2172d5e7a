#include "service/node/command_queue.h"

#include <cmath>
#include <limits>

namespace quadmpc::node {

std::string_view ToString(CommandRejection rejection) {
  switch (rejection) {
    case CommandRejection::kNone:
      return "none";
    case CommandRejection::kUnknownMode:
      return "unknown mode";
    case CommandRejection::kUnknownGait:
      return "unknown gait";
    case CommandRejection::kNonFinite:
      return "non-finite value";
    case CommandRejection::kTooFarAhead:
      return "apply_at too far ahead";
    case CommandRejection::kUnknownSource:
      return "unknown source";
    case CommandRejection::kBadLease:
      return "negative lease";
  }
  return "unknown";
}

CommandRejection CheckCommand(const msg::GaitCommand& c, double stamp) {
  if (static_cast<unsigned>(c.mode()) > static_cast<unsigned>(msg::MODE_DAMP)) {
    return CommandRejection::kUnknownMode;
  }
  if (static_cast<unsigned>(c.gait()) > static_cast<unsigned>(msg::GAIT_GALLOP)) {
    return CommandRejection::kUnknownGait;
  }
  if (static_cast<unsigned>(c.source()) > static_cast<unsigned>(msg::SOURCE_TELEOP)) {
    return CommandRejection::kUnknownSource;
  }
  for (double v : {c.vx(), c.vy(), c.yaw_rate(), c.body_height(), c.step_height(), c.gait_period(),
                   c.apply_at(), c.lease()}) {
    if (!std::isfinite(v)) return CommandRejection::kNonFinite;
  }
  if (c.lease() < 0.0) return CommandRejection::kBadLease;
  if (c.apply_at() > stamp + kMaxApplyAhead) return CommandRejection::kTooFarAhead;
  return CommandRejection::kNone;
}

double CommandQueue::DueTime(const msg::GaitCommand& command) {
  const double at = command.apply_at();
  return std::isfinite(at) && at > 0.0 ? at : -std::numeric_limits<double>::infinity();
}

void CommandQueue::Push(const msg::GaitCommand& command) {
  const double due = DueTime(command);
  int slot = size_;  // after every command due no later than this one
  while (slot > 0 && DueTime(commands_[slot - 1]) > due) --slot;
  if (size_ == kCapacity) {
    ++dropped_;
    if (slot == kCapacity) return;  // due after everything queued: this one goes
    --size_;                        // the command due last goes
  }
  for (int i = size_; i > slot; --i) commands_[i] = commands_[i - 1];
  commands_[slot] = command;
  ++size_;
}

bool CommandQueue::PopDue(double stamp, msg::GaitCommand* out) {
  int due = 0;
  while (due < size_ && DueTime(commands_[due]) <= stamp + 1e-9) ++due;
  if (due == 0) return false;
  *out = commands_[due - 1];
  for (int i = due; i < size_; ++i) commands_[i - due] = commands_[i];
  size_ -= due;
  return true;
}

}  // namespace quadmpc::node
