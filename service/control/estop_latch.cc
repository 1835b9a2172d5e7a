#include "service/control/estop_latch.h"

namespace quadmpc::control {

EStopLatch::Change EStopLatch::Offer(bool engaged) {
  if (engaged) {
    ++engaged_;
    if (latched_) return Change::kNone;
    latched_ = true;
    return Change::kEngaged;
  }
  ++cleared_;
  if (!latched_) return Change::kNone;
  latched_ = false;
  return Change::kCleared;
}

}  // namespace quadmpc::control
