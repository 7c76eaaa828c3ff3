#include "reloc/node/latency_log.h"

#include <gtest/gtest.h>

namespace reloc::dds {
namespace {

TEST(LatencyLog, QuantilesAreNearestRankInMicroseconds) {
  LatencyLog log;
  EXPECT_EQ(log.QuantileUs(0.5), 0.0);
  for (int i = 100; i >= 1; --i) log.Add(i * 1000);  // 1 .. 100 us, in any order
  EXPECT_EQ(log.count(), 100u);
  EXPECT_DOUBLE_EQ(log.QuantileUs(0.0), 1.0);
  EXPECT_DOUBLE_EQ(log.QuantileUs(0.5), 51.0);  // rank round(0.5 * 99) = 50: the 51st
  EXPECT_DOUBLE_EQ(log.QuantileUs(0.99), 99.0);
  EXPECT_DOUBLE_EQ(log.QuantileUs(1.0), 100.0);
}

}  // namespace
}  // namespace reloc::dds
