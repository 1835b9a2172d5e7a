// Where the time goes between a state being written (by the sim or a bridge) and our
// JointCommand answering it being written, per state, in three stages:
//   delivery  written → received by our middleware thread (the transport, the sender's
//             and our receive thread's scheduling);
//   pickup    received → taken by the control loop (its wake-up, or it was busy);
//   handling  taken → the answer written (estimator, controller, the write itself).
// Times are the system's real-time clock (dds::SampleTimes), one clock for every
// process of a host. A state with a stage over kSlowS is "slow": counted, and the caller
// logs it (a diagnosis of stalls under load). No allocation; not thread-safe.
#pragma once

#include <cstdint>
#include <string>

#include "idl/dds/latency_histogram.h"
#include "idl/dds/participant.h"

namespace quadmpc::node {

class AnswerTiming {
 public:
  /// A stage longer than this makes a state slow [s] (ten control periods at 500 Hz).
  static constexpr double kSlowS = 0.02;

  /// The state just taken, at `taken`, with its write and reception times.
  void Taken(const dds::SampleTimes& times, double taken);
  /// Its answer written at `answered`; true if that state was slow (log it with Describe*).
  /// Later calls for the same state do nothing (false).
  bool Answered(double answered);

  /// "delivery 0.31 ms, pickup 0.05 ms, handling 0.20 ms" of the last answered state.
  std::string DescribeLast() const;
  /// "delivery p50/p99/max 0.10/0.40/3.1 ms, pickup ..., handling ...; 2 slow states".
  std::string DescribeAll() const;
  std::uint64_t slow_states() const { return slow_states_; }
  const dds::LatencyHistogram& delivery() const { return delivery_; }
  const dds::LatencyHistogram& pickup() const { return pickup_; }
  const dds::LatencyHistogram& handling() const { return handling_; }

 private:
  dds::SampleTimes times_;
  double taken_ = 0.0;
  double last_delivery_ = 0.0, last_pickup_ = 0.0, last_handling_ = 0.0;
  bool pending_ = false;
  std::uint64_t slow_states_ = 0;
  dds::LatencyHistogram delivery_, pickup_, handling_;
};

}  // namespace quadmpc::node
