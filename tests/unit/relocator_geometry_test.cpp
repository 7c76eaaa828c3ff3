// The relocator's geometry against brute force: the rigid fit and the landmark grid (the
// triangle indexes: relocator_index_test.cpp). Pure core code: no DDS, no network.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <memory>
#include <numeric>
#include <random>
#include <set>
#include <string>
#include <unordered_map>
#include <unordered_set>
#include <utility>
#include <vector>

#include "reloc/relocator/landmark_grid.h"
#include "reloc/relocator/rigid_fit.h"
#include "relocator_test_support.h"

namespace reloc::relocator {
namespace {

// ---------------------------------------------------------------------------------------------
// FitRigid2d

std::vector<Eigen::Vector2d> RandomPoints(std::mt19937_64* rng, int count, double half_width) {
  std::uniform_real_distribution<double> u(-half_width, half_width);
  std::vector<Eigen::Vector2d> points;
  for (int k = 0; k < count; ++k) points.emplace_back(u(*rng), u(*rng));
  return points;
}

std::vector<Eigen::Vector2d> Transformed(const Pose2& pose, const std::vector<Eigen::Vector2d>& p) {
  std::vector<Eigen::Vector2d> out;
  for (const auto& q : p) out.push_back(pose * q);
  return out;
}

double SquaredResidual(const Pose2& pose,
                       const std::vector<Eigen::Vector2d>& from,
                       const std::vector<Eigen::Vector2d>& to) {
  double sum = 0.0;
  for (std::size_t k = 0; k < from.size(); ++k) sum += (pose * from[k] - to[k]).squaredNorm();
  return sum;
}

TEST(FitRigid2d, RecoversAKnownTransformExactlyFromNoiselessPoints) {
  std::mt19937_64 rng(11);
  // Angles on both sides of the +-pi wrap, and the two-point minimum.
  for (const Pose2& truth : {Pose2(3.7, -2.2, 0.9),
                             Pose2(-150.0, 42.0, 3.1),
                             Pose2(0.5, 0.25, -3.1),
                             Pose2(10.0, 0.0, 0.0)}) {
    for (const int count : {2, 3, 10, 200}) {
      const std::vector<Eigen::Vector2d> from = RandomPoints(&rng, count, 20.0);
      Pose2 fitted;
      ASSERT_TRUE(FitRigid2d(from, Transformed(truth, from), &fitted));
      EXPECT_NEAR(fitted.x(), truth.x(), 1e-9);
      EXPECT_NEAR(fitted.y(), truth.y(), 1e-9);
      EXPECT_NEAR(NormalizeAngle(fitted.theta() - truth.theta()), 0.0, 1e-12);
    }
  }
}

TEST(FitRigid2d, IsTheLeastSquaresFitWithNoise) {
  std::mt19937_64 rng(12);
  std::normal_distribution<double> noise(0.0, 0.05);
  const Pose2 truth(12.0, -7.0, -2.4);
  for (int trial = 0; trial < 20; ++trial) {
    const std::vector<Eigen::Vector2d> from = RandomPoints(&rng, 30, 15.0);
    std::vector<Eigen::Vector2d> to = Transformed(truth, from);
    for (auto& q : to) q += Eigen::Vector2d(noise(rng), noise(rng));
    Pose2 fitted;
    ASSERT_TRUE(FitRigid2d(from, to, &fitted));
    EXPECT_LT((fitted.translation() - truth.translation()).norm(), 0.1);
    EXPECT_LT(std::abs(NormalizeAngle(fitted.theta() - truth.theta())), 0.01);
    // A minimum: no small step in x, y or theta lowers the squared residual, and the truth
    // itself fits worse.
    const double best = SquaredResidual(fitted, from, to);
    EXPECT_LE(best, SquaredResidual(truth, from, to));
    for (const double step : {-1e-4, 1e-4}) {
      const Pose2 dx(fitted.x() + step, fitted.y(), fitted.theta());
      const Pose2 dy(fitted.x(), fitted.y() + step, fitted.theta());
      const Pose2 dt(fitted.x(), fitted.y(), fitted.theta() + step);
      EXPECT_GE(SquaredResidual(dx, from, to), best);
      EXPECT_GE(SquaredResidual(dy, from, to), best);
      EXPECT_GE(SquaredResidual(dt, from, to), best);
    }
  }
}

TEST(FitRigid2d, FailsWithFewerThanTwoPointsOrCoincidentPoints) {
  const std::vector<Eigen::Vector2d> one = {Eigen::Vector2d(1.0, 2.0)};
  const std::vector<Eigen::Vector2d> two = {Eigen::Vector2d(1.0, 2.0), Eigen::Vector2d(3.0, 4.0)};
  Pose2 fitted;
  EXPECT_FALSE(FitRigid2d(one.data(), one.data(), 0, &fitted));
  EXPECT_FALSE(FitRigid2d(one, one, &fitted));
  EXPECT_FALSE(FitRigid2d(one, two, &fitted));  // sizes differ
  const std::vector<Eigen::Vector2d> same(5, Eigen::Vector2d(4.0, -1.0));
  EXPECT_FALSE(FitRigid2d(same, same, &fitted));  // no rotation is defined
  EXPECT_TRUE(FitRigid2d(two, two, &fitted));
}

// ---------------------------------------------------------------------------------------------
// LandmarkGrid

void ExpectGridAgreesWithBruteForce(const Box2& bounds, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  const double r = 0.3;
  std::uniform_real_distribution<double> ux(bounds.min_x_m - 1.0, bounds.max_x_m + 1.0);
  std::uniform_real_distribution<double> uy(bounds.min_y_m - 1.0, bounds.max_y_m + 1.0);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::vector<Eigen::Vector2d> landmarks;
  for (int k = 0; k < 400; ++k) landmarks.emplace_back(ux(rng), uy(rng));  // some outside
  for (int k = 0; k < 100; ++k) {  // strips along the four edges, inside
    const double t = unit(rng), d = 0.1 * unit(rng);
    const double x = bounds.min_x_m + t * bounds.Width(), y = bounds.min_y_m + t * bounds.Height();
    landmarks.emplace_back(x, bounds.min_y_m + d);
    landmarks.emplace_back(x, bounds.max_y_m - d);
    landmarks.emplace_back(bounds.min_x_m + d, y);
    landmarks.emplace_back(bounds.max_x_m - d, y);
  }
  // Exactly on the (closed) bounds, and not finite.
  landmarks.emplace_back(bounds.max_x_m, bounds.max_y_m);
  landmarks.emplace_back(bounds.min_x_m, bounds.min_y_m);
  landmarks.emplace_back(bounds.max_x_m, 0.5 * (bounds.min_y_m + bounds.max_y_m));
  landmarks.emplace_back(0.5 * (bounds.min_x_m + bounds.max_x_m), bounds.max_y_m);
  landmarks.emplace_back(NAN, 5.0);
  const LandmarkGrid grid(landmarks, bounds, r);
  std::vector<int> kept;
  for (std::size_t k = 0; k < landmarks.size(); ++k) {
    if (std::isfinite(landmarks[k].x()) && bounds.Contains(landmarks[k])) {
      kept.push_back(static_cast<int>(k));
    }
  }
  EXPECT_EQ(grid.size(), kept.size());

  std::vector<Eigen::Vector2d> queries;
  std::uniform_real_distribution<double> qx(bounds.min_x_m - 2.0, bounds.max_x_m + 2.0);
  std::uniform_real_distribution<double> qy(bounds.min_y_m - 2.0, bounds.max_y_m + 2.0);
  for (int k = 0; k < 20000; ++k) queries.emplace_back(qx(rng), qy(rng));
  for (const int k : kept) {  // around every landmark, inside and outside the disk
    for (int j = 0; j < 4; ++j) {
      const double a = 2.0 * M_PI * unit(rng), d = 2.0 * r * unit(rng);
      queries.push_back(landmarks[k] + d * Eigen::Vector2d(std::cos(a), std::sin(a)));
    }
  }
  for (int i = -3; i * r < bounds.Width() + 3 * r; ++i) {  // on and next to cell borders
    for (const double eps : {-1e-9, 0.0, 1e-9}) {
      const double x = bounds.min_x_m + i * r + eps;
      for (int j = 0; j < 20; ++j) queries.emplace_back(x, qy(rng));
    }
  }
  for (int j = -3; j * r < bounds.Height() + 3 * r; ++j) {
    for (const double eps : {-1e-9, 0.0, 1e-9}) {
      const double y = bounds.min_y_m + j * r + eps;
      for (int i = 0; i < 20; ++i) queries.emplace_back(qx(rng), y);
    }
  }
  queries.emplace_back(1e9, 5.0);
  queries.emplace_back(-1e300, -1e300);

  int positives = 0, checked = 0;
  for (const Eigen::Vector2d& q : queries) {
    int nearest = -1;
    double nearest_d2 = std::numeric_limits<double>::infinity();
    for (const int k : kept) {
      const double d2 = (landmarks[k] - q).squaredNorm();
      if (d2 < nearest_d2) {
        nearest_d2 = d2;
        nearest = k;
      }
    }
    const double d = std::sqrt(nearest_d2);
    if (std::abs(d - r) > 1e-4) {  // the grid compares in float: no verdict at the border
      ++checked;
      positives += d <= r ? 1 : 0;
      EXPECT_EQ(grid.AnyWithin(q.x(), q.y()), d <= r) << q.transpose() << " nearest at " << d;
    }
    for (const double max_distance : {0.15, 0.3, 1.0}) {
      const double limit = std::min(max_distance, r);  // "at most radius()"
      if (std::abs(d - limit) < 1e-9) continue;
      EXPECT_EQ(grid.Nearest(q.x(), q.y(), max_distance), d <= limit ? nearest : -1)
          << q.transpose() << " max " << max_distance;
    }
  }
  EXPECT_GT(checked, static_cast<int>(queries.size()) - 50);
  EXPECT_GT(positives, static_cast<int>(queries.size()) / 20);  // both answers well represented
  EXPECT_FALSE(grid.AnyWithin(NAN, 5.0));
  EXPECT_EQ(grid.Nearest(5.0, NAN, 0.3), -1);
}

TEST(LandmarkGrid, AnyWithinAndNearestAgreeWithBruteForce) {
  {
    SCOPED_TRACE("bounds not a whole number of 0.3 m cells");
    ExpectGridAgreesWithBruteForce(Box2{-7.3, 2.1, 12.05, 9.7}, 21);
  }
  {
    // 6 m / 0.3 m rounds up past 20: landmarks on the max edges are clamped into the last cell.
    SCOPED_TRACE("bounds a whole number of cells");
    ExpectGridAgreesWithBruteForce(Box2{0.0, -3.0, 6.0, 3.0}, 22);
  }
}

}  // namespace
}  // namespace reloc::relocator
