// Command authority (DESIGN.md §6): exactly one operator commands at a time, by a rule a
// user can predict.
//
// - An operator is one command writer (`writer`, an opaque id the DDS node derives from
//   the writer's GUID) plus the kind it declares (SourceKind, GaitCommand.source).
// - Exclusive ownership: the first writer to command holds authority. A command from a
//   *stronger* kind takes it over at once (teleop > mission > other; the e-stop is its own
//   topic and stronger than all). A command from an equal or weaker writer is ignored and
//   counted while the owner holds authority.
// - The owner holds authority while its lease runs: each of its commands (a refresh is
//   one) promises another within `lease` seconds. Silent longer (its process died, its
//   network went), the lease lapses: the caller slows the robot to a stand, and the next
//   command from anyone takes authority.
// - When the owner's writer leaves cleanly (the middleware reports it unmatched), any
//   writer may take authority at once; until then the owner's last command stays in force
//   for the rest of its lease (so a script may send one command with a long lease and exit).
// Times are the service's time base: the simulator time (RobotState.stamp) of the latest
// accepted state, the same in lock-step and real time; time going back (a restarted sim)
// restarts the lease from the new time. No allocation; not thread-safe.
#pragma once

#include <cstdint>
#include <string_view>

namespace quadmpc::control {

/// Who sends commands, weakest first (GaitCommand.source).
enum class SourceKind : std::uint8_t { kOther, kMission, kTeleop };
std::string_view ToString(SourceKind kind);

struct AuthoritySettings {
  double default_lease_s = 0.5;  ///< Lease of a command with lease 0, s of sim time, > 0.
  double max_lease_s = 600.0;    ///< Longest lease a command may ask for, s; longer is clamped.
};

class CommandAuthority {
 public:
  enum class Verdict : std::uint8_t {
    kAccepted,  ///< From the owner: apply it (its lease is refreshed).
    kTookOver,  ///< The sender takes authority now (first, stronger, or the owner lapsed/left).
    kIgnored,   ///< Another writer holds authority: not applied, counted.
  };

  explicit CommandAuthority(const AuthoritySettings& settings = {}) : settings_(settings) {}

  /// A command from `writer` of `kind` asking for `lease_s` (<= 0 = the default), at
  /// service time `now` (s). Precondition: lease_s finite.
  Verdict Offer(std::uint64_t writer, SourceKind kind, double lease_s, double now);
  /// The owner's writer has left (unmatched): anyone may take authority; its lease still runs.
  void WriterLeft(std::uint64_t writer);
  /// True once, on the first call at which the owner's lease has lapsed at `now`; the
  /// owner is then released. Call on every tick.
  [[nodiscard]] bool CheckLapsed(double now);
  /// Releases authority without counting a lapse (e.g. after an e-stop clear).
  void Release() { held_ = false; }

  bool held() const { return held_; }
  std::uint64_t owner() const { return held_ ? owner_ : 0; }
  SourceKind owner_kind() const { return held_ ? kind_ : SourceKind::kOther; }
  double lease_s() const { return lease_; }
  std::uint64_t ignored() const { return ignored_; }
  /// Times authority passed to another writer (taken over, or after a lapse or a clean exit).
  std::uint64_t changes() const { return changes_; }
  std::uint64_t lapses() const { return lapses_; }

 private:
  double LeaseOf(double requested) const;

  AuthoritySettings settings_;
  bool held_ = false;
  bool had_owner_ = false;  ///< someone held authority before (owner_ is the latest)
  bool owner_left_ = false;
  std::uint64_t owner_ = 0;
  SourceKind kind_ = SourceKind::kOther;
  double heard_ = 0.0;  ///< time of the owner's latest command, s
  double lease_ = 0.0;  ///< its lease, s
  std::uint64_t ignored_ = 0;
  std::uint64_t changes_ = 0;
  std::uint64_t lapses_ = 0;
};

}  // namespace quadmpc::control
