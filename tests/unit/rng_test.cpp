#include "reloc/common/rng.h"

#include <gtest/gtest.h>

namespace reloc {
namespace {

TEST(RandomStream, SameSeedAndNameGiveTheSameNumbers) {
  auto a = MakeRandomStream(42, "sensor-simulator/laser");
  auto b = MakeRandomStream(42, "sensor-simulator/laser");
  for (int i = 0; i < 100; ++i) EXPECT_EQ(a(), b());
}

TEST(RandomStream, OtherNameOrSeedGivesOtherNumbers) {
  auto base = MakeRandomStream(42, "a");
  auto other_name = MakeRandomStream(42, "b");
  auto other_seed = MakeRandomStream(43, "a");
  const auto first = base();
  EXPECT_NE(first, other_name());
  EXPECT_NE(first, other_seed());
}

TEST(StableHash, IsFnv1a64) {
  // Reference values of 64-bit FNV-1a.
  EXPECT_EQ(StableHash(""), 14695981039346656037ull);
  EXPECT_EQ(StableHash("a"), 0xaf63dc4c8601ec8cull);
}

}  // namespace
}  // namespace reloc
