#include "reloc/common/point_index.h"

#include <gtest/gtest.h>

#include <algorithm>

#include "reloc/common/rng.h"

namespace reloc {
namespace {

std::vector<Eigen::Vector2d> RandomPoints(std::size_t n) {
  auto rng = MakeRandomStream(7, "point-index-test");
  std::uniform_real_distribution<double> u(-50.0, 50.0);
  std::vector<Eigen::Vector2d> points(n);
  for (auto& p : points) {
    p.x() = u(rng);
    p.y() = u(rng);
  }
  return points;
}

TEST(PointIndex2d, RadiusSearchFindsExactlyThePointsABruteForceFinds) {
  const auto points = RandomPoints(5000);
  const PointIndex2d index(points);
  std::vector<std::size_t> found;
  for (const Eigen::Vector2d& center :
       {Eigen::Vector2d(0, 0), Eigen::Vector2d(49, -49), Eigen::Vector2d(12.5, 3.0)}) {
    index.RadiusSearch(center, 7.5, &found);
    std::sort(found.begin(), found.end());
    std::vector<std::size_t> expected;
    for (std::size_t i = 0; i < points.size(); ++i) {
      if ((points[i] - center).norm() <= 7.5) expected.push_back(i);
    }
    EXPECT_EQ(found, expected);
  }
}

TEST(PointIndex2d, NearestIsTheClosestPoint) {
  const auto points = RandomPoints(2000);
  const PointIndex2d index(points);
  const Eigen::Vector2d query(3.3, -8.1);
  std::size_t nearest = 0;
  double d2 = 0.0;
  ASSERT_TRUE(index.Nearest(query, &nearest, &d2));
  for (const auto& p : points) EXPECT_GE((p - query).squaredNorm(), d2 - 1e-12);
  EXPECT_NEAR((points[nearest] - query).squaredNorm(), d2, 1e-12);
}

TEST(PointIndex2d, AnEmptyIndexFindsNothing) {
  const PointIndex2d index({});
  std::vector<std::size_t> found{1, 2};
  index.RadiusSearch(Eigen::Vector2d::Zero(), 10.0, &found);
  EXPECT_TRUE(found.empty());
  std::size_t nearest = 0;
  double d2 = 0.0;
  EXPECT_FALSE(index.Nearest(Eigen::Vector2d::Zero(), &nearest, &d2));
}

}  // namespace
}  // namespace reloc
