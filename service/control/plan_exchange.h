// Hand-off between the leg loop and an MPC worker thread (real-time mode).
//
//   leg loop (LocomotionController::Step)          worker thread (the node's)
//   ─────────────────────────────────────          ──────────────────────────
//   TryPostRequest(snapshot)  ── request slot ──▶  WaitForRequest(&req, timeout)
//                                                  SolvePlan(solver, req, &res)
//   TryTakeResult(&plan)      ◀── result slot ──   PostResult(res)
//
// The leg-loop side never blocks: it uses try_lock, and if the worker happens to hold
// the lock (only while copying a slot) the call returns false and is retried on the next
// tick. A newer request overwrites an unsolved one (latest state wins; counted).
// Slots are sized at construction; no call allocates. WaitForResult() lets a lock-step
// node make runs reproducible: wait for the answer to request `seq` before stepping on.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <mutex>

#include "service/control/force_plan.h"

namespace quadmpc::control {

class PlanExchange {
 public:
  /// Sizes both slots for `max_horizon_steps` (allocates).
  explicit PlanExchange(int max_horizon_steps);

  // --- leg loop side (never blocks) ---
  /// Copies the request into the slot; false if the lock was busy (nothing posted).
  bool TryPostRequest(const PlanRequest& request);
  /// If a result with seq > `newer_than` is waiting, copies it into *out, true.
  bool TryTakeResult(std::uint64_t newer_than, PlanResult* out);

  // --- worker side ---
  /// Blocks until a request is waiting (copied into *out, true), Shutdown() or the
  /// timeout (false).
  bool WaitForRequest(PlanRequest* out, double timeout_s);
  /// Publishes a result (copied).
  void PostResult(const PlanResult& result);
  /// Blocks until a result with seq >= `seq` was posted, or the timeout; true if posted.
  bool WaitForResult(std::uint64_t seq, double timeout_s);
  /// Wakes and releases every waiter; later waits return false at once.
  void Shutdown();

  std::int64_t requests_overwritten() const { return requests_overwritten_; }

 private:
  std::mutex mutex_;
  std::condition_variable request_cv_;
  std::condition_variable result_cv_;
  PlanRequest request_;
  bool request_waiting_ = false;
  PlanResult result_;
  bool shutdown_ = false;
  std::int64_t requests_overwritten_ = 0;
};

}  // namespace quadmpc::control
