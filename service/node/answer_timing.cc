#include "service/node/answer_timing.h"

#include <cstdio>

namespace quadmpc::node {
namespace {

std::string Stage(const char* name, const dds::LatencyHistogram& h) {
  char text[96];
  std::snprintf(text, sizeof text, "%s p50/p99/max %.2f/%.2f/%.1f ms", name, h.Quantile(0.5) * 1e3,
                h.Quantile(0.99) * 1e3, h.max() * 1e3);
  return text;
}

}  // namespace

void AnswerTiming::Taken(const dds::SampleTimes& times, double taken) {
  times_ = times;
  taken_ = taken;
  pending_ = true;
}

bool AnswerTiming::Answered(double answered) {
  if (!pending_) return false;
  pending_ = false;
  last_delivery_ = times_.received - times_.written;
  last_pickup_ = taken_ - times_.received;
  last_handling_ = answered - taken_;
  delivery_.Add(last_delivery_);
  pickup_.Add(last_pickup_);
  handling_.Add(last_handling_);
  const bool slow = last_delivery_ > kSlowS || last_pickup_ > kSlowS || last_handling_ > kSlowS;
  slow_states_ += slow;
  return slow;
}

std::string AnswerTiming::DescribeLast() const {
  char text[96];
  std::snprintf(text, sizeof text, "delivery %.2f ms, pickup %.2f ms, handling %.2f ms",
                last_delivery_ * 1e3, last_pickup_ * 1e3, last_handling_ * 1e3);
  return text;
}

std::string AnswerTiming::DescribeAll() const {
  return Stage("delivery", delivery_) + ", " + Stage("pickup", pickup_) + ", " +
         Stage("handling", handling_) + "; " + std::to_string(slow_states_) +
         " slow states (a stage > " + std::to_string(static_cast<int>(kSlowS * 1e3)) + " ms)";
}

}  // namespace quadmpc::node
