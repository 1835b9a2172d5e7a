#include "service/control/plan_exchange.h"

#include <chrono>

namespace quadmpc::control {

PlanExchange::PlanExchange(int max_horizon_steps) {
  request_.problem.Resize(max_horizon_steps);
  result_.Resize(max_horizon_steps);
}

bool PlanExchange::TryPostRequest(const PlanRequest& request) {
  std::unique_lock<std::mutex> lock(mutex_, std::try_to_lock);
  if (!lock.owns_lock()) return false;
  if (request_waiting_) ++requests_overwritten_;
  request_.seq = request.seq;
  request_.time = request.time;
  request_.problem = request.problem;  // same sizes: Eigen reuses the storage
  request_waiting_ = true;
  lock.unlock();
  request_cv_.notify_one();
  return true;
}

bool PlanExchange::TryTakeResult(std::uint64_t newer_than, PlanResult* out) {
  std::unique_lock<std::mutex> lock(mutex_, std::try_to_lock);
  if (!lock.owns_lock() || result_.seq <= newer_than) return false;
  *out = result_;
  return true;
}

bool PlanExchange::WaitForRequest(PlanRequest* out, double timeout_s) {
  std::unique_lock<std::mutex> lock(mutex_);
  const bool ready = request_cv_.wait_for(lock, std::chrono::duration<double>(timeout_s),
                                          [this] { return request_waiting_ || shutdown_; });
  if (!ready || shutdown_) return false;
  out->seq = request_.seq;
  out->time = request_.time;
  out->problem = request_.problem;
  request_waiting_ = false;
  return true;
}

void PlanExchange::PostResult(const PlanResult& result) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    result_ = result;
  }
  result_cv_.notify_all();
}

bool PlanExchange::WaitForResult(std::uint64_t seq, double timeout_s) {
  std::unique_lock<std::mutex> lock(mutex_);
  return result_cv_.wait_for(lock, std::chrono::duration<double>(timeout_s), [this, seq] {
    return result_.seq >= seq || shutdown_;
  }) && result_.seq >= seq;
}

void PlanExchange::Shutdown() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    shutdown_ = true;
  }
  request_cv_.notify_all();
  result_cv_.notify_all();
}

}  // namespace quadmpc::control
