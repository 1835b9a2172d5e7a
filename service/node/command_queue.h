// The service's intake of GaitCommands: the check at the border and the queue of
// commands waiting for their apply_at (sim time, s).
//
// A command takes effect on the first state sample whose stamp reaches its apply_at, so a
// scripted run is the same tick for tick however the middleware delivers it; a command
// with apply_at <= 0 or non-finite applies on the next sample. The queue is ordered by
// apply_at (commands with equal apply_at keep their arrival order), so a sender may
// publish a whole schedule ahead and a command due soon is never stuck behind one due
// later. Fixed capacity, no allocation: when full, the command due last is dropped (the
// new one, if it is due after all queued) and counted.
#pragma once

#include <array>
#include <cstdint>
#include <string_view>

#include "idl/dds/topics.h"
#include "idl/gait_command.h"

namespace quadmpc::node {

/// Why a GaitCommand is refused at the border (it is then not queued, only counted).
enum class CommandRejection : std::uint8_t {
  kNone,           ///< Valid.
  kUnknownMode,    ///< mode outside the contract's enum.
  kUnknownGait,    ///< gait outside the contract's enum.
  kNonFinite,      ///< NaN or Inf in a value or in apply_at.
  kTooFarAhead,    ///< apply_at more than kMaxApplyAhead after the latest state's stamp.
  kUnknownSource,  ///< source outside the contract's enum.
  kBadLease,       ///< lease negative (non-finite is kNonFinite).
};
std::string_view ToString(CommandRejection rejection);

/// How far ahead of the latest state (s of sim time) a command may be scheduled.
inline constexpr double kMaxApplyAhead = 600.0;

/// Checks a GaitCommand against the contract; `stamp` is the latest state's (sim time).
/// Out-of-range velocities and heights are not refused here: the controller clamps them
/// and reports the clamp.
CommandRejection CheckCommand(const msg::GaitCommand& command, double stamp);

class CommandQueue {
 public:
  static constexpr int kCapacity = dds::kCommandQueueDepth;

  /// Queues `command` in apply_at order.
  void Push(const msg::GaitCommand& command);
  /// Takes every command due at `stamp` (sim time) in order; *out = the last of them.
  /// False when none is due.
  bool PopDue(double stamp, msg::GaitCommand* out);

  int size() const { return size_; }
  /// Drops every queued command (a new owner, an e-stop, a lapsed lease, damp or passive).
  void Clear() { size_ = 0; }
  /// Commands dropped because the queue was full.
  std::uint64_t dropped() const { return dropped_; }

 private:
  /// The time a command is due: apply_at, or -inf when it applies at once.
  static double DueTime(const msg::GaitCommand& command);

  std::array<msg::GaitCommand, kCapacity> commands_{};  // [0, size_) sorted by DueTime
  int size_ = 0;
  std::uint64_t dropped_ = 0;
};

}  // namespace quadmpc::node
