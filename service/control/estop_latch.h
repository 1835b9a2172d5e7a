// The e-stop latch (DESIGN.md §6): an engaged EStop from any operator latches damping at
// once; it holds until an EStop with engaged = false (from any operator) clears it. A
// clear does not resume the command that was in force: the caller leaves the robot damped
// until an operator commands again. No allocation; not thread-safe.
#pragma once

#include <cstdint>

namespace quadmpc::control {

class EStopLatch {
 public:
  enum class Change : std::uint8_t {
    kNone,     ///< The latch stays as it was (an engage while latched, a clear while clear).
    kEngaged,  ///< It latched now: damp at once, drop every queued command.
    kCleared,  ///< It was cleared now: stay damped until the next command.
  };

  /// One EStop sample; counts it and says whether the latch changed.
  Change Offer(bool engaged);

  bool latched() const { return latched_; }
  std::uint64_t engaged_count() const { return engaged_; }
  std::uint64_t cleared_count() const { return cleared_; }

 private:
  bool latched_ = false;
  std::uint64_t engaged_ = 0;
  std::uint64_t cleared_ = 0;
};

}  // namespace quadmpc::control
