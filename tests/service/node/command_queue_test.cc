#include "service/node/command_queue.h"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

namespace quadmpc::node {
namespace {

msg::GaitCommand At(double apply_at, unsigned long long seq) {
  msg::GaitCommand c;
  c.seq(seq);
  c.apply_at(apply_at);
  return c;
}

TEST(CommandQueue, ASchedulePublishedAheadAppliesEachOnItsTick) {
  CommandQueue queue;
  for (int i = 1; i <= 5; ++i) queue.Push(At(1.0 * i, i));
  msg::GaitCommand out;
  EXPECT_FALSE(queue.PopDue(0.99, &out));
  for (int i = 1; i <= 5; ++i) {
    ASSERT_TRUE(queue.PopDue(1.0 * i, &out)) << i;
    EXPECT_EQ(out.seq(), static_cast<unsigned long long>(i));
    EXPECT_FALSE(queue.PopDue(1.0 * i + 0.5, &out)) << "only one command is due at " << i;
  }
  EXPECT_EQ(queue.size(), 0);
}

TEST(CommandQueue, ACommandDueSoonerIsNotStuckBehindOneDueLater) {
  CommandQueue queue;
  queue.Push(At(1e300, 1));
  queue.Push(At(0.0, 2));                                       // at once
  queue.Push(At(std::numeric_limits<double>::quiet_NaN(), 3));  // non-finite: at once
  queue.Push(At(2.0, 4));
  msg::GaitCommand out;
  ASSERT_TRUE(queue.PopDue(0.5, &out));
  EXPECT_EQ(out.seq(), 3u) << "of the two due at once the later-arrived wins";
  ASSERT_TRUE(queue.PopDue(2.0, &out));
  EXPECT_EQ(out.seq(), 4u);
  EXPECT_EQ(queue.size(), 1);
}

TEST(CommandQueue, EqualApplyAtKeepsArrivalOrder) {
  CommandQueue queue;
  queue.Push(At(1.0, 1));
  queue.Push(At(1.0, 2));
  msg::GaitCommand out;
  ASSERT_TRUE(queue.PopDue(1.0, &out));
  EXPECT_EQ(out.seq(), 2u);
}

TEST(CommandQueue, WhenFullTheCommandDueLastIsDroppedAndCounted) {
  CommandQueue queue;
  for (int i = 0; i < CommandQueue::kCapacity; ++i) queue.Push(At(10.0 + i, 100 + i));
  queue.Push(At(1000.0, 1));  // due after all: refused
  EXPECT_EQ(queue.dropped(), 1u);
  queue.Push(At(5.0, 2));  // due first: the one due last (seq 100 + capacity - 1) goes
  EXPECT_EQ(queue.dropped(), 2u);
  EXPECT_EQ(queue.size(), CommandQueue::kCapacity);
  msg::GaitCommand out;
  ASSERT_TRUE(queue.PopDue(5.0, &out));
  EXPECT_EQ(out.seq(), 2u);
  ASSERT_TRUE(queue.PopDue(1e9, &out));
  EXPECT_EQ(out.seq(), static_cast<unsigned long long>(100 + CommandQueue::kCapacity - 2));
}

}  // namespace
}  // namespace quadmpc::node

namespace quadmpc::node {
namespace {

TEST(CheckCommand, UnknownEnumsNonFiniteValuesAndFarFutureAreRefused) {
  msg::GaitCommand c;
  c.mode(msg::MODE_LOCOMOTION);
  c.gait(msg::GAIT_TROT);
  c.apply_at(12.0);
  EXPECT_EQ(CheckCommand(c, 10.0), CommandRejection::kNone);
  msg::GaitCommand bad = c;
  bad.mode(static_cast<msg::Mode>(99));
  EXPECT_EQ(CheckCommand(bad, 10.0), CommandRejection::kUnknownMode);
  bad = c;
  bad.gait(static_cast<msg::Gait>(99));
  EXPECT_EQ(CheckCommand(bad, 10.0), CommandRejection::kUnknownGait);
  for (double* field : {&bad.vx(), &bad.yaw_rate(), &bad.body_height(), &bad.apply_at()}) {
    bad = c;
    *field = std::nan("");
    EXPECT_EQ(CheckCommand(bad, 10.0), CommandRejection::kNonFinite);
  }
  bad = c;
  bad.apply_at(1e300);
  EXPECT_EQ(CheckCommand(bad, 10.0), CommandRejection::kTooFarAhead);
  bad.apply_at(10.0 + kMaxApplyAhead);
  EXPECT_EQ(CheckCommand(bad, 10.0), CommandRejection::kNone) << "the bound itself is allowed";
  bad = c;
  bad.vx(1e300);  // out of range but finite: the controller clamps and reports it
  EXPECT_EQ(CheckCommand(bad, 10.0), CommandRejection::kNone);
}

TEST(CheckCommand, UnknownSourceAndBadLeaseAreRefused) {
  msg::GaitCommand c;
  c.source(msg::SOURCE_TELEOP);
  c.lease(2.0);
  EXPECT_EQ(CheckCommand(c, 0.0), CommandRejection::kNone);
  msg::GaitCommand bad = c;
  bad.source(static_cast<msg::CommandSource>(7));
  EXPECT_EQ(CheckCommand(bad, 0.0), CommandRejection::kUnknownSource);
  bad = c;
  bad.lease(-1.0);
  EXPECT_EQ(CheckCommand(bad, 0.0), CommandRejection::kBadLease);
  bad.lease(std::numeric_limits<double>::infinity());
  EXPECT_EQ(CheckCommand(bad, 0.0), CommandRejection::kNonFinite);
  bad.lease(1e9);
  EXPECT_EQ(CheckCommand(bad, 0.0), CommandRejection::kNone)
      << "long leases are clamped, not refused";
}

TEST(CommandQueue, ClearDropsEverythingQueued) {
  CommandQueue q;
  q.Push(At(5.0, 1));
  q.Push(At(0.0, 2));
  q.Clear();
  msg::GaitCommand out;
  EXPECT_EQ(q.size(), 0);
  EXPECT_FALSE(q.PopDue(100.0, &out));
}

}  // namespace
}  // namespace quadmpc::node
