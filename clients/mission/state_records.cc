#include "clients/mission/state_records.h"

#include <algorithm>

namespace quadmpc::clients {
namespace {
/// How far ahead of the newest state an answer may be kept (a recorder lags at most the
/// keep-all history it reads from).
constexpr std::uint64_t kEarlyWindow = 5000;

/// The first answer wins (a stale-damp status repeats a state_seq later).
template <class T>
void KeepFirst(const T& answer, bool* has, T* value) {
  if (!*has) *value = answer;
  *has = true;
}
}  // namespace

void StateRecords::AddState(const msg::RobotState& state, double written) {
  if (have_state_ && state.seq() <= last_seq_) return;
  if (have_state_ && state.seq() > last_seq_ + 1) {
    const std::uint64_t missing = state.seq() - last_seq_ - 1;
    states_lost_ += missing;
    ++gaps_;
    longest_gap_ = std::max(longest_gap_, missing);
  }
  if (!have_state_) DropEarlyHistory(written);
  have_state_ = true;
  last_seq_ = state.seq();
  ++states_added_;
  StateRecord record;
  record.state = state;
  record.written = written;
  auto early = early_.find(state.seq());
  if (early != early_.end()) {
    const Early& e = early->second;
    if (e.stamp == state.stamp()) {
      record.has_status = e.has_status;
      record.status = e.status;
      record.has_forces = e.has_forces;
      record.forces = e.forces;
      record.has_command = e.has_command;
      record.latency_ms = (e.command_written - written) * 1e3;
      if (e.has_status) newest_status_ = state.seq();
      if (e.has_forces) newest_forces_ = state.seq();
      if (e.has_command) newest_command_ = state.seq();
    }
  }
  early_.erase(early_.begin(), early_.upper_bound(state.seq()));
  pending_.push_back(record);
}

bool StateRecords::FromBefore(double written) {
  if (!have_state_ || written >= session_written_ - kHistoryMargin) return false;
  ++answers_from_before_;
  return true;
}

void StateRecords::DropEarlyHistory(double written) {
  session_written_ = written;
  const double oldest = written - kHistoryMargin;
  for (auto it = early_.begin(); it != early_.end();) {
    Early& e = it->second;
    for (auto [has, at] :
         {std::pair{&e.has_status, e.status_written}, std::pair{&e.has_forces, e.forces_written},
          std::pair{&e.has_command, e.command_written}}) {
      if (*has && at < oldest) {
        *has = false;
        ++answers_from_before_;
      }
    }
    it = e.has_status || e.has_forces || e.has_command ? std::next(it) : early_.erase(it);
  }
}

StateRecord* StateRecords::Find(std::uint64_t seq, double stamp) {
  if (pending_.empty() || seq < pending_.front().state.seq() || seq > last_seq_) return nullptr;
  // Seqs in pending_ increase; a lost state leaves a hole, so search from the estimate down.
  std::size_t i = std::min<std::size_t>(seq - pending_.front().state.seq(), pending_.size() - 1);
  while (pending_[i].state.seq() > seq && i > 0) --i;
  StateRecord& r = pending_[i];
  return r.state.seq() == seq && r.state.stamp() == stamp ? &r : nullptr;
}

StateRecords::Early* StateRecords::EarlyFor(std::uint64_t seq, double stamp) {
  const bool ahead = !have_state_ || seq > last_seq_;
  if (!ahead || seq > last_seq_ + kEarlyWindow) return nullptr;
  Early& e = early_[seq];
  if (!e.has_status && !e.has_forces && !e.has_command) e.stamp = stamp;
  return e.stamp == stamp ? &e : nullptr;
}

void StateRecords::AddStatus(const msg::ControllerStatus& status, double written) {
  if (FromBefore(written)) return;
  if (StateRecord* r = Find(status.state_seq(), status.stamp())) {
    KeepFirst(status, &r->has_status, &r->status);
    newest_status_ = std::max(newest_status_, status.state_seq());
  } else if (Early* e = EarlyFor(status.state_seq(), status.stamp())) {
    if (!e->has_status) e->status_written = written;
    KeepFirst(status, &e->has_status, &e->status);
  }
}

void StateRecords::AddForces(const msg::FootForces& forces, double written) {
  if (FromBefore(written)) return;
  if (StateRecord* r = Find(forces.state_seq(), forces.stamp())) {
    KeepFirst(forces, &r->has_forces, &r->forces);
    newest_forces_ = std::max(newest_forces_, forces.state_seq());
  } else if (Early* e = EarlyFor(forces.state_seq(), forces.stamp())) {
    if (!e->has_forces) e->forces_written = written;
    KeepFirst(forces, &e->has_forces, &e->forces);
  }
}

void StateRecords::AddCommand(std::uint64_t state_seq, double stamp, double written) {
  if (FromBefore(written)) return;
  if (StateRecord* r = Find(state_seq, stamp)) {
    if (!r->has_command) r->latency_ms = (written - r->written) * 1e3;
    r->has_command = true;
    newest_command_ = std::max(newest_command_, state_seq);
  } else if (Early* e = EarlyFor(state_seq, stamp)) {
    KeepFirst(written, &e->has_command, &e->command_written);
  }
}

void StateRecords::NewSession() {
  pending_.clear();
  early_.clear();
  have_state_ = false;
  last_seq_ = 0;
  newest_status_ = newest_forces_ = newest_command_ = 0;
}

bool StateRecords::GivenUp(const StateRecord& r) const {
  const std::uint64_t seq = r.state.seq();
  if (last_seq_ - seq >= max_wait_) return true;
  return (r.has_status || newest_status_ > seq) && (r.has_forces || newest_forces_ > seq) &&
         (r.has_command || newest_command_ > seq);
}

bool StateRecords::Next(StateRecord* out, bool flush) {
  if (pending_.empty()) return false;
  const StateRecord& front = pending_.front();
  if (!front.complete() && !flush && !GivenUp(front)) return false;
  if (!front.complete()) ++incomplete_;
  *out = front;
  pending_.pop_front();
  return true;
}

}  // namespace quadmpc::clients
