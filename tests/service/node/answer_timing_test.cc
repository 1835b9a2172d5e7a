// service/node/answer_timing.h: the three stages of one state's answer, a slow stage
// flagged, an answer counted once per state.
#include "service/node/answer_timing.h"

#include <gtest/gtest.h>

namespace quadmpc::node {
namespace {

TEST(AnswerTiming, SplitsTheStages) {
  AnswerTiming timing;
  timing.Taken({100.0000, 100.0004}, 100.0005);  // delivered 0.4 ms, picked up 0.1 ms
  EXPECT_FALSE(timing.Answered(100.0007));       // handled 0.2 ms: not slow
  EXPECT_EQ(timing.delivery().count(), 1u);
  EXPECT_NEAR(timing.delivery().max(), 0.4e-3, 1e-9);
  EXPECT_NEAR(timing.pickup().max(), 0.1e-3, 1e-9);
  EXPECT_NEAR(timing.handling().max(), 0.2e-3, 1e-9);
  EXPECT_EQ(timing.DescribeLast(), "delivery 0.40 ms, pickup 0.10 ms, handling 0.20 ms");
}

TEST(AnswerTiming, FlagsASlowStageAndCountsEachStateOnce) {
  AnswerTiming timing;
  timing.Taken({10.0, 10.0003}, 10.0303);  // waited 30 ms to be taken
  EXPECT_TRUE(timing.Answered(10.0305));
  EXPECT_FALSE(timing.Answered(10.0400));  // the same state again: nothing
  EXPECT_EQ(timing.slow_states(), 1u);
  EXPECT_EQ(timing.pickup().count(), 1u);
  timing.Taken({11.0, 11.0250}, 11.0251);  // 25 ms in transport
  EXPECT_TRUE(timing.Answered(11.0252));
  EXPECT_EQ(timing.slow_states(), 2u);
  EXPECT_NE(timing.DescribeAll().find("2 slow states (a stage > 20 ms)"), std::string::npos)
      << timing.DescribeAll();
}

}  // namespace
}  // namespace quadmpc::node
