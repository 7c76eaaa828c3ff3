#include "reloc/simulator/world.h"

#include <gtest/gtest.h>

#include <cmath>

#include "reloc/testing/test_support.h"

namespace reloc::sim {
namespace {

config::Scenario WithChange(double ratio, config::Change::Kind kind) {
  config::Scenario s = testing::PaperScenario();
  s.mutable_change()->set_ratio(ratio);
  s.mutable_change()->set_kind(kind);
  return s;
}

int CountChanged(const World& world) {
  int changed = 0;
  for (const auto& l : world.landmarks) changed += l.changed ? 1 : 0;
  return changed;
}

TEST(World, MovedChangesExactlyRoundRatioTimesCountLandmarks) {
  for (const double ratio : {0.0, 0.25, 0.5, 0.58, 0.99}) {
    const World world = MakeWorld(WithChange(ratio, config::Change::MOVED));
    const auto expected = std::lround(ratio * 20000);
    EXPECT_EQ(world.landmarks.size(), 20000u);
    EXPECT_EQ(world.changed_count, expected);
    EXPECT_EQ(CountChanged(world), expected) << "ratio " << ratio;
  }
}

TEST(World, RemovedTakesLandmarksOutOfTheWorldButNotOutOfTheMap) {
  const World moved = MakeWorld(WithChange(0.3, config::Change::MOVED));
  const World removed = MakeWorld(WithChange(0.3, config::Change::REMOVED));
  EXPECT_EQ(removed.landmarks.size(), 20000u - 6000u);
  EXPECT_EQ(CountChanged(removed), 0);
  EXPECT_EQ(removed.global_map.landmarks.size(), moved.global_map.landmarks.size());
}

TEST(World, AddedPutsNewLandmarksInTheWorldOnly) {
  const World world = MakeWorld(WithChange(0.2, config::Change::ADDED));
  EXPECT_EQ(world.landmarks.size(), 24000u);
  EXPECT_EQ(CountChanged(world), 4000);
  for (const auto& l : world.landmarks) {
    if (l.changed) {
      EXPECT_GE(l.id, 20000);
      EXPECT_EQ(l.map_index, -1);
    }
  }
}

TEST(World, TheGlobalMapIsThePreChangeLandmarksInsideTheMappedArea) {
  const World unchanged = MakeWorld(WithChange(0.0, config::Change::MOVED));
  const World world = MakeWorld(WithChange(0.5, config::Change::MOVED));
  // The map is made before the change, so it does not depend on the change ratio.
  ASSERT_EQ(world.global_map.landmarks.size(), unchanged.global_map.landmarks.size());
  std::size_t inside = 0;
  for (const auto& l : unchanged.landmarks)
    inside += world.global_map.mapped_area.Contains(l.position_m);
  EXPECT_EQ(world.global_map.landmarks.size(), inside);
  for (std::size_t i = 0; i < world.global_map.landmarks.size(); ++i) {
    EXPECT_TRUE(world.global_map.mapped_area.Contains(world.global_map.landmarks[i]));
    EXPECT_EQ(world.global_map.landmarks[i], unchanged.global_map.landmarks[i]);
  }
  // The mapped area is 1/5 of the world: about 4000 of 20000 landmarks (4 sigma: 4000 +- 230).
  EXPECT_NEAR(static_cast<double>(inside), 4000.0, 230.0);
}

TEST(World, MapIndexPointsAtTheLandmarksOwnUnchangedPosition) {
  const World world = MakeWorld(WithChange(0.5, config::Change::MOVED));
  int mapped = 0;
  for (const auto& l : world.landmarks) {
    if (l.map_index < 0) continue;
    ++mapped;
    EXPECT_FALSE(l.changed);
    EXPECT_EQ(world.global_map.landmarks[l.map_index], l.position_m);
  }
  // About half of the mapped landmarks are unchanged at ratio 0.5.
  EXPECT_NEAR(mapped, world.global_map.landmarks.size() / 2.0, 200.0);
}

TEST(World, LandmarksAreUniformInTheWorld) {
  const World world = MakeWorld(WithChange(0.5, config::Change::MOVED));
  double sum_x = 0, sum_y = 0;
  int left_half = 0;
  for (const auto& l : world.landmarks) {
    ASSERT_TRUE(world.bounds.Contains(l.position_m));
    sum_x += l.position_m.x();
    sum_y += l.position_m.y();
    left_half += l.position_m.x() < 0 ? 1 : 0;
  }
  const double n = static_cast<double>(world.landmarks.size());
  // Means of U(-400, 400) and U(-100, 100) over 20000 draws: sigma 1.6 m and 0.4 m.
  EXPECT_NEAR(sum_x / n, 0.0, 8.0);
  EXPECT_NEAR(sum_y / n, 0.0, 2.0);
  EXPECT_NEAR(left_half, 10000, 400);
}

TEST(World, IsDeterministicPerSeed) {
  config::Scenario a = testing::PaperScenario();
  config::Scenario b = a;
  b.set_seed(a.seed() + 1);
  const World first = MakeWorld(a);
  const World again = MakeWorld(a);
  const World other = MakeWorld(b);
  ASSERT_EQ(first.landmarks.size(), again.landmarks.size());
  for (std::size_t i = 0; i < first.landmarks.size(); ++i) {
    EXPECT_EQ(first.landmarks[i].position_m, again.landmarks[i].position_m);
    EXPECT_EQ(first.landmarks[i].changed, again.landmarks[i].changed);
  }
  EXPECT_NE(first.landmarks[0].position_m, other.landmarks[0].position_m);
}

}  // namespace
}  // namespace reloc::sim
