#include "reloc/node/map_parts.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "reloc/node/sample_limits.h"

namespace reloc::dds {
namespace {

GlobalMap MapOf(std::size_t n, std::uint64_t run_id = 7) {
  GlobalMap map;
  map.stamp = StampedSeq{run_id, 0, 123, 0};
  map.mapped_area = Box2{-10.0, -5.0, 10.0, 5.0};
  for (std::size_t i = 0; i < n; ++i) {
    map.landmarks.emplace_back(0.5 * static_cast<double>(i), -0.25 * static_cast<double>(i));
  }
  return map;
}

void ExpectSameMap(const GlobalMap& a, const GlobalMap& b) {
  EXPECT_EQ(a.stamp.run_id, b.stamp.run_id);
  EXPECT_EQ(a.stamp.stamp_ns, b.stamp.stamp_ns);
  EXPECT_EQ(a.mapped_area.min_x_m, b.mapped_area.min_x_m);
  EXPECT_EQ(a.mapped_area.min_y_m, b.mapped_area.min_y_m);
  EXPECT_EQ(a.mapped_area.max_x_m, b.mapped_area.max_x_m);
  EXPECT_EQ(a.mapped_area.max_y_m, b.mapped_area.max_y_m);
  EXPECT_EQ(a.landmarks, b.landmarks);
}

TEST(MapParts, SplitCutsInOrderAndEveryPartSaysTheWhole) {
  const auto parts = SplitMap(MapOf(10), 4);
  ASSERT_EQ(parts.size(), 3u);
  const std::uint32_t sizes[] = {4, 4, 2};
  for (std::uint32_t k = 0; k < 3; ++k) {
    EXPECT_EQ(parts[k].part(), k);
    EXPECT_EQ(parts[k].part_count(), 3u);
    EXPECT_EQ(parts[k].landmark_count(), 10u);
    EXPECT_EQ(parts[k].first_landmark(), 4 * k);
    EXPECT_EQ(parts[k].landmarks().size(), sizes[k]);
    EXPECT_EQ(parts[k].header().run_id(), 7u);
    EXPECT_EQ(parts[k].mapped_area().max_x_m(), 10.0);
  }
  EXPECT_EQ(parts[2].landmarks()[1].x_m(), 4.5);
  EXPECT_EQ(SplitMap(MapOf(0)).size(), 1u);  // an empty map is one empty part
}

TEST(MapParts, PartsInAnyOrderGiveTheMapBackOnceWhole) {
  const GlobalMap map = MapOf(1000);
  auto parts = SplitMap(map, 64);
  std::shuffle(parts.begin(), parts.end(), std::mt19937(3));
  MapAssembler assembler;
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    EXPECT_EQ(assembler.Add(parts[i]), "");
    EXPECT_FALSE(assembler.TakeWhole(7).has_value());
  }
  EXPECT_EQ(assembler.parts_held(7), parts.size() - 1);
  EXPECT_EQ(assembler.part_count(7), parts.size());
  EXPECT_EQ(assembler.Add(parts.back()), "");
  const auto whole = assembler.TakeWhole(7);
  ASSERT_TRUE(whole.has_value());
  ExpectSameMap(*whole, map);
  EXPECT_FALSE(assembler.TakeWhole(7).has_value());  // taken: forgotten
  EXPECT_EQ(assembler.refused(), 0u);
}

TEST(MapParts, RunsAreKeptApartAndAnIdenticalRepeatIsIgnored) {
  const auto a = SplitMap(MapOf(10, 1), 4);
  const auto b = SplitMap(MapOf(6, 2), 4);
  MapAssembler assembler;
  EXPECT_EQ(assembler.Add(a[0]), "");
  EXPECT_EQ(assembler.Add(b[1]), "");
  EXPECT_EQ(assembler.Add(a[0]), "");
  EXPECT_EQ(assembler.repeats(), 1u);
  EXPECT_EQ(assembler.Add(b[0]), "");
  EXPECT_FALSE(assembler.TakeWhole(1).has_value());
  ASSERT_TRUE(assembler.TakeWhole(2).has_value());
  EXPECT_EQ(assembler.Add(a[1]), "");
  EXPECT_EQ(assembler.Add(a[2]), "");
  ASSERT_TRUE(assembler.TakeWhole(1).has_value());
}

TEST(MapParts, APartThatContradictsItselfIsRefusedWithTheReason) {
  MapAssembler assembler;
  auto part = SplitMap(MapOf(10), 4)[1];
  auto bad = part;
  bad.part(3);  // of 3
  EXPECT_NE(assembler.Add(bad).find("part 3 of 3"), std::string::npos);
  bad = part;
  bad.part_count(0);
  EXPECT_FALSE(assembler.Add(bad).empty());
  bad = part;
  bad.first_landmark(8);  // 8 + 4 > 10
  EXPECT_NE(assembler.Add(bad).find("landmarks 8 to 12 of a map of 10"), std::string::npos);
  bad = part;
  bad.landmarks().resize(kMaxPartLandmarks + 1);
  EXPECT_NE(assembler.Add(bad).find("landmarks holds 65537"), std::string::npos);
  bad = part;
  bad.part_count(kMaxMapParts + 1);
  EXPECT_NE(assembler.Add(bad).find("part_count"), std::string::npos);
  EXPECT_EQ(assembler.refused(), 5u);
  EXPECT_EQ(assembler.parts_held(7), 0u);
}

TEST(MapParts, APartOfANewerVersionStartsTheMapAgain) {
  const auto old_parts = SplitMap(MapOf(10), 4);
  GlobalMap newer = MapOf(10);
  newer.landmarks[5] = Eigen::Vector2d(99.0, 99.0);  // in part 1
  const auto new_parts = SplitMap(newer, 4);
  MapAssembler assembler;
  EXPECT_EQ(assembler.Add(old_parts[0]), "");
  EXPECT_EQ(assembler.Add(old_parts[1]), "");
  EXPECT_EQ(assembler.Add(new_parts[1]), "");  // part 1 again, other landmarks
  EXPECT_EQ(assembler.restarts(), 1u);
  EXPECT_NE(assembler.last_restart().find("part 1 again"), std::string::npos);
  EXPECT_EQ(assembler.parts_held(7), 1u);
  EXPECT_EQ(assembler.Add(new_parts[0]), "");
  EXPECT_EQ(assembler.Add(new_parts[2]), "");
  const auto whole = assembler.TakeWhole(7);
  ASSERT_TRUE(whole.has_value());
  ExpectSameMap(*whole, newer);

  // Another cut of the map (parts of 5) contradicts the count; an overlapping part restarts too.
  EXPECT_EQ(assembler.Add(old_parts[0]), "");
  EXPECT_EQ(assembler.Add(SplitMap(MapOf(10), 5)[1]), "");
  EXPECT_EQ(assembler.restarts(), 2u);
  auto overlapping = old_parts[2];
  overlapping.part(0);
  overlapping.first_landmark(6);  // 6..7 overlaps part 1 of the parts of 5 (5..9)
  overlapping.part_count(2);
  overlapping.landmarks().resize(2);
  EXPECT_EQ(assembler.Add(overlapping), "");
  EXPECT_EQ(assembler.restarts(), 3u);
  EXPECT_NE(assembler.last_restart().find("overlaps part 1"), std::string::npos);
}

TEST(MapParts, PartsThatLeaveLandmarksUncoveredDropTheirMap) {
  auto parts = SplitMap(MapOf(10), 4);
  parts[1].landmarks().resize(3);  // landmarks 4..6: 7 is in no part
  MapAssembler assembler;
  EXPECT_EQ(assembler.Add(parts[0]), "");
  EXPECT_EQ(assembler.Add(parts[1]), "");
  EXPECT_NE(assembler.Add(parts[2]).find("hold 9 of its 10 landmarks"), std::string::npos);
  EXPECT_FALSE(assembler.TakeWhole(7).has_value());
  EXPECT_EQ(assembler.parts_held(7), 0u);
}

TEST(MapParts, AtMostAFewRunsAreHeld) {
  MapAssembler assembler;
  for (std::uint64_t run = 1; run <= MapAssembler::kRuns + 1; ++run) {
    EXPECT_EQ(assembler.Add(SplitMap(MapOf(10, run), 4)[0]), "");
  }
  EXPECT_EQ(assembler.parts_held(1), 0u);  // the least recently added to went
  EXPECT_EQ(assembler.parts_held(MapAssembler::kRuns + 1), 1u);
}

}  // namespace
}  // namespace reloc::dds
