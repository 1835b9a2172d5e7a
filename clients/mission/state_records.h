// Joins each RobotState with what the service published in answer to it: the
// ControllerStatus and FootForces with that state_seq and stamp, and the JointCommand
// (whose write time gives the control latency). The four arrive on separate readers in any order;
// records come out in state order, each either complete or, once `max_wait` newer states
// have arrived without its answer (real time answers only the newest state; a lost
// answer), without the missing parts. Nothing is dropped silently: states whose seq
// skips ahead are counted as lost. A restarted sim starts a new session (NewSession).
// An answer written (wall clock) more than kHistoryMargin before the session's first state
// is history, not an answer to it, and is dropped and counted: a service that outlives a
// sim sends its last answers (transient local) to a new reader, and a deterministic sim's
// next session repeats the same (seq, stamp) pairs.
//
// Plain C++ on the generated message types (no DDS entities), single-threaded.
#pragma once

#include <cstddef>
#include <cstdint>
#include <deque>
#include <map>

#include "idl/controller_status.h"
#include "idl/foot_forces.h"
#include "idl/robot_state.h"

namespace quadmpc::clients {

/// One RobotState and its answer.
struct StateRecord {
  msg::RobotState state;
  double written = 0.0;  ///< s, wall clock: when the sim wrote the state
  bool has_status = false;
  msg::ControllerStatus status;  ///< valid when has_status
  bool has_forces = false;
  msg::FootForces forces;  ///< valid when has_forces
  bool has_command = false;
  /// ms, the sim writing the state -> the service writing the JointCommand answering it
  /// (both on this machine's wall clock); valid when has_command.
  double latency_ms = 0.0;
  bool complete() const { return has_status && has_forces && has_command; }
};

class StateRecords {
 public:
  /// s of wall clock: how much older than the session's first state an answer may be
  /// written and still be one (the machines' clock skew); well below the silence that
  /// tells a sim restart (a second, the service's stale timeout).
  static constexpr double kHistoryMargin = 0.5;

  /// `max_wait`: newer states after which a record goes out without its answer.
  explicit StateRecords(std::size_t max_wait = 2500) : max_wait_(max_wait) {}

  /// A state of the current session, in seq order (a repeat of the last seq is ignored).
  /// `written`: s, wall clock, when it was written (the middleware's source timestamp).
  void AddState(const msg::RobotState& state, double written);
  void AddStatus(const msg::ControllerStatus& status, double written);
  void AddForces(const msg::FootForces& forces, double written);
  /// A JointCommand answering (state_seq, stamp).
  void AddCommand(std::uint64_t state_seq, double stamp, double written);

  /// The next record in state order that is ready (complete, or waited long enough, or
  /// `flush`); false when none is.
  bool Next(StateRecord* out, bool flush = false);
  /// Records not yet taken.
  std::size_t pending() const { return pending_.size(); }
  /// A restarted sim: its seqs start again. Call after every record of the old session
  /// was taken (Next with flush); answers still waiting for the old session's states are
  /// dropped. The counters go on over every session.
  void NewSession();

  std::uint64_t states_added() const { return states_added_; }
  /// States missing between consecutive seqs (never received).
  std::uint64_t states_lost() const { return states_lost_; }
  /// Gaps (runs of missing states) and the longest.
  std::uint64_t gaps() const { return gaps_; }
  std::uint64_t longest_gap() const { return longest_gap_; }
  /// Records that went out without their status, forces or command.
  std::uint64_t incomplete() const { return incomplete_; }
  /// Answers dropped as history (written before the session's first state).
  std::uint64_t answers_from_before() const { return answers_from_before_; }

 private:
  /// An answer that arrived before its state.
  struct Early {
    bool has_status = false, has_forces = false;
    msg::ControllerStatus status;
    msg::FootForces forces;
    bool has_command = false;
    double status_written = 0.0, forces_written = 0.0, command_written = 0.0;
    double stamp = 0.0;
  };
  /// True (and counted) when an answer written at `written` is history for this session.
  bool FromBefore(double written);
  /// The session's first state arrived at `written`: drop the history kept as early.
  void DropEarlyHistory(double written);
  /// The pending record for (seq, stamp), or nullptr (then the answer is kept as early
  /// when its state may still come).
  StateRecord* Find(std::uint64_t seq, double stamp);
  Early* EarlyFor(std::uint64_t seq, double stamp);
  /// True when `r` can wait no longer for its missing parts.
  bool GivenUp(const StateRecord& r) const;

  std::size_t max_wait_;
  std::deque<StateRecord> pending_;
  std::map<std::uint64_t, Early> early_;
  bool have_state_ = false;       ///< a state of this session arrived
  double session_written_ = 0.0;  ///< s, wall: when the session's first state was written
  std::uint64_t last_seq_ = 0;    ///< newest state added
  /// Per stream, the newest state whose answer on it was joined.
  std::uint64_t newest_status_ = 0, newest_forces_ = 0, newest_command_ = 0;
  std::uint64_t states_added_ = 0, states_lost_ = 0, gaps_ = 0, longest_gap_ = 0;
  std::uint64_t incomplete_ = 0, answers_from_before_ = 0;
};

}  // namespace quadmpc::clients
