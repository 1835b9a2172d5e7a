// ServiceNode's command intake: the e-stop, command authority, the lease (dead-man) and
// the queue of scheduled GaitCommands (service_node.h says the rules; the decisions are in
// service/control: CommandAuthority, EStopLatch, StepTowardStand).
#include <cstdio>
#include <string>
#include <vector>

#include "service/node/service_node.h"

namespace quadmpc::node {
namespace {

namespace fdds = eprosima::fastdds::dds;

/// A stable 64-bit id of a writer: FNV-1a of its GUID (the publication handle).
std::uint64_t WriterId(const fdds::InstanceHandle_t& handle) {
  std::uint64_t h = 1469598103934665603ull;
  for (int i = 0; i < 16; ++i) {
    h ^= handle.value[i];
    h *= 1099511628211ull;
  }
  return h;
}

/// The short id ControllerStatus shows (and the log): 32 bits of WriterId, never 0.
std::uint32_t ShortId(std::uint64_t id) {
  const auto s = static_cast<std::uint32_t>(id ^ (id >> 32));
  return s == 0 ? 1u : s;
}

/// One line for the first few and then every 1000th of a kind of event.
bool LogThis(std::uint64_t n) { return n <= 5 || n % 1000 == 0; }

}  // namespace

void ServiceNode::TakeEStops() {
  while (estop_reader_.Take(&estop_msg_)) {
    switch (estop_.Offer(estop_msg_.engaged())) {
      case control::EStopLatch::Change::kEngaged:
        // Damping at once: the current command becomes damp, nothing scheduled survives.
        pending_.Clear();
        command_.mode = control::RequestedMode::kDamp;
        command_.vx = command_.vy = command_.yaw_rate = 0.0;
        applied_ = command_;
        commanded_mode_ = msg::MODE_DAMP;
        lease_expired_ = false;
        std::fprintf(stderr,
                     "[service] E-STOP engaged by '%s' (seq %llu) at t=%.3f: damping, "
                     "latched until a clear\n",
                     estop_msg_.source().c_str(), static_cast<unsigned long long>(estop_msg_.seq()),
                     last_stamp_);
        break;
      case control::EStopLatch::Change::kCleared:
        std::fprintf(stderr,
                     "[service] e-stop cleared by '%s' at t=%.3f: damped until an "
                     "operator commands again\n",
                     estop_msg_.source().c_str(), last_stamp_);
        break;
      case control::EStopLatch::Change::kNone:
        break;
    }
  }
}

void ServiceNode::TakeCommands() {
  bool queued = false;
  fdds::InstanceHandle_t writer;
  while (command_reader_.Take(&incoming_command_, &writer)) {
    if (!Admit(incoming_command_, writer)) continue;
    const msg::Mode mode = incoming_command_.mode();
    if (mode == msg::MODE_DAMP || mode == msg::MODE_PASSIVE) {
      // The owner's stop applies now, whatever apply_at says, and cancels what was scheduled.
      pending_.Clear();
      ApplyCommand(incoming_command_);
      continue;
    }
    pending_.Push(incoming_command_);
    queued = true;
  }
  if (queued) ApplyDueCommand(last_stamp_);  // immediate ones take effect at once
}

bool ServiceNode::Admit(const msg::GaitCommand& c, const fdds::InstanceHandle_t& writer) {
  const CommandRejection why = CheckCommand(c, last_stamp_);
  if (why != CommandRejection::kNone) {
    ++counters_.commands_rejected;
    if (LogThis(counters_.commands_rejected)) {
      std::fprintf(stderr, "[service] GaitCommand seq %llu rejected: %s (%u rejected so far)\n",
                   static_cast<unsigned long long>(c.seq()), std::string(ToString(why)).c_str(),
                   counters_.commands_rejected);
    }
    return false;
  }
  const std::uint64_t id = WriterId(writer);
  const control::SourceKind kind = ToCore(c.source());
  const std::uint64_t previous = authority_.owner();
  const control::SourceKind previous_kind = authority_.owner_kind();
  switch (authority_.Offer(id, kind, c.lease(), last_stamp_)) {
    case control::CommandAuthority::Verdict::kIgnored:
      if (LogThis(authority_.ignored())) {
        std::fprintf(stderr,
                     "[service] GaitCommand from %s writer %08x ignored: %s writer %08x "
                     "holds authority (%llu ignored)\n",
                     std::string(ToString(kind)).c_str(), ShortId(id),
                     std::string(ToString(authority_.owner_kind())).c_str(),
                     ShortId(authority_.owner()),
                     static_cast<unsigned long long>(authority_.ignored()));
      }
      return false;
    case control::CommandAuthority::Verdict::kTookOver:
      if (id != previous) pending_.Clear();  // the previous owner's schedule goes
      owner_handle_ = writer;
      lease_expired_ = false;
      std::fprintf(
          stderr, "[service] command authority: %s writer %08x (lease %.2f s) at t=%.3f%s%s%s\n",
          std::string(ToString(kind)).c_str(), ShortId(id), authority_.lease_s(), last_stamp_,
          previous != 0 && previous != id ? ", taken from " : "",
          previous != 0 && previous != id ? std::string(ToString(previous_kind)).c_str() : "",
          previous != 0 && previous != id ? " writer" : "");
      break;
    case control::CommandAuthority::Verdict::kAccepted:
      // The same command again (same seq, same content): a lease refresh only. A client that
      // never counts seq up still has each new command applied.
      if (c.seq() == owner_latest_.seq() && c == owner_latest_) return false;
      break;
  }
  owner_latest_ = c;
  if (estop_.latched()) {
    ++ignored_while_latched_;
    if (LogThis(ignored_while_latched_)) {
      std::fprintf(stderr, "[service] GaitCommand seq %llu ignored: the e-stop is latched\n",
                   static_cast<unsigned long long>(c.seq()));
    }
    return false;
  }
  return true;
}

void ServiceNode::ApplyDueCommand(double stamp) {
  // apply_at is simulator time: a command scheduled ahead waits for the state sample that
  // reaches it, so in lock-step it takes effect on a defined tick whatever the DDS timing.
  if (!pending_.PopDue(stamp, &command_msg_)) return;
  ApplyCommand(command_msg_);
}

void ServiceNode::ApplyCommand(const msg::GaitCommand& command) {
  commanded_mode_ = command.mode();
  ToCore(command, settings_.posture.stand_height, &command_);
  new_command_ = true;  // the controller clamps it; NoteClamping counts it once
}

void ServiceNode::CheckOwnerLeft() {
  if (!authority_.held()) return;
  fdds::SubscriptionMatchedStatus status;
  command_reader_.get()->get_subscription_matched_status(status);
  if (status.current_count_change == 0 && status.total_count_change == 0) return;
  std::vector<fdds::InstanceHandle_t> writers;  // only when the matched writers changed
  bool left = status.current_count_change < 0 && status.last_publication_handle == owner_handle_;
  if (command_reader_.get()->get_matched_publications(writers) ==
      eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
    left = true;
    for (const fdds::InstanceHandle_t& w : writers) left = left && !(w == owner_handle_);
  }
  if (!left) return;
  authority_.WriterLeft(authority_.owner());
  std::fprintf(stderr,
               "[service] the owner's writer %08x left: its command stays in force for "
               "its lease (%.2f s), any operator may take authority\n",
               ShortId(authority_.owner()), authority_.lease_s());
}

void ServiceNode::CheckLease(double dt) {
  if (authority_.CheckLapsed(last_stamp_)) {
    lease_expired_ = true;
    pending_.Clear();
    std::fprintf(stderr,
                 "[service] lease of the %s writer lapsed at t=%.3f (silent > %.2f s): "
                 "slowing to a stand (%llu lapses)\n",
                 std::string(ToString(counters_.authority.source)).c_str(), last_stamp_,
                 authority_.lease_s(), static_cast<unsigned long long>(authority_.lapses()));
  }
  if (!lease_expired_) return;
  if (control::StepTowardStand(stop_ramp_, dt, &command_)) {
    if (commanded_mode_ == msg::MODE_LOCOMOTION) commanded_mode_ = msg::MODE_STAND;
  }
}

void ServiceNode::NoteClamping(std::uint32_t clamp_flags) {
  if (!controller_->took_command()) return;  // not yet: the next Step that takes it counts
  applied_ = controller_->clamped_command();
  counters_.command_clamped = clamp_flags != 0;
  if (new_command_ && counters_.command_clamped) ++counters_.clamped_commands;
  new_command_ = false;
}

void ServiceNode::NoteAuthority() {
  AuthorityReport& a = counters_.authority;
  a.held = authority_.held();
  a.source = authority_.owner_kind();
  a.id = a.held ? ShortId(authority_.owner()) : 0;
  a.changes = authority_.changes();
  a.ignored = authority_.ignored() + ignored_while_latched_;
  a.lease_expired = lease_expired_;
  a.lease_expirations = authority_.lapses();
  a.estop_latched = estop_.latched();
  a.estops_engaged = estop_.engaged_count();
  a.estops_cleared = estop_.cleared_count();
}

}  // namespace quadmpc::node
