// idl/dds/latency_histogram.h: quantiles at the bin resolution (10 µs), the max exact,
// the tail count, and the overflow bin.
#include "idl/dds/latency_histogram.h"

#include <cmath>

#include <gtest/gtest.h>

namespace quadmpc::dds {
namespace {

TEST(LatencyHistogram, EmptyIsNan) {
  LatencyHistogram h;
  EXPECT_TRUE(std::isnan(h.Quantile(0.5)));
  EXPECT_TRUE(std::isnan(h.max()));
  EXPECT_EQ(h.count(), 0u);
  EXPECT_EQ(h.CountAbove(0.0), 0u);
}

TEST(LatencyHistogram, QuantilesOfAKnownSet) {
  LatencyHistogram h;
  // 1..100 * 0.1 ms: the p50 sample is 5.0 ms, the p99 one 9.9 ms.
  for (int i = 1; i <= 100; ++i) h.Add(i * 1e-4);
  EXPECT_EQ(h.count(), 100u);
  EXPECT_NEAR(h.Quantile(0.50), 5.0e-3, 10e-6);
  EXPECT_NEAR(h.Quantile(0.99), 9.9e-3, 10e-6);
  EXPECT_DOUBLE_EQ(h.max(), 10e-3);
  EXPECT_DOUBLE_EQ(h.Quantile(1.0), 10e-3);  // never above the largest sample
  EXPECT_EQ(h.CountAbove(5.05e-3), 50u);     // 5.1 ... 10.0 ms
}

TEST(LatencyHistogram, BeyondTheLastBinKeepsTheMax) {
  LatencyHistogram h;
  h.Add(1e-3);
  h.Add(0.25);  // beyond 50 ms: the last bin, and the max stays exact
  EXPECT_DOUBLE_EQ(h.max(), 0.25);
  EXPECT_DOUBLE_EQ(h.Quantile(1.0), 0.25);
  EXPECT_EQ(h.CountAbove(0.02), 1u);
  h.Add(-1.0);  // a clock step backwards lands in the first bin
  EXPECT_EQ(h.count(), 3u);
  EXPECT_NEAR(h.Quantile(1.0 / 3.0), 10e-6, 1e-12);
}

}  // namespace
}  // namespace quadmpc::dds
