// The relocator's two indexes of generation against brute force and against each other: the pair
// bands (TriangleIndex) and the triangle hash (TriangleHash). Pure core code: no DDS, no network.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <random>
#include <set>
#include <vector>

#include "reloc/relocator/incremental_ransac.h"
#include "reloc/relocator/landmark_grid.h"
#include "reloc/relocator/triangle_hash.h"
#include "reloc/relocator/triangle_index.h"
#include "relocator_test_support.h"

namespace reloc::relocator {
namespace {

// ---------------------------------------------------------------------------------------------
// TriangleIndex

double Cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return a.x() * b.y() - a.y() * b.x();
}

struct TriangleWorld {
  std::vector<Eigen::Vector2d> landmarks;
  LandmarkGrid grid;
  TriangleIndex index;
  TriangleHash hash;
};

std::unique_ptr<TriangleWorld> MakeTriangleWorld(std::uint64_t seed) {
  auto w = std::make_unique<TriangleWorld>();
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> ux(kMappedArea.min_x_m, kMappedArea.max_x_m);
  std::uniform_real_distribution<double> uy(kMappedArea.min_y_m, kMappedArea.max_y_m);
  const auto count = static_cast<int>(kDensity * kMappedArea.Area());
  for (int k = 0; k < count; ++k) w->landmarks.emplace_back(ux(rng), uy(rng));
  w->grid = LandmarkGrid(w->landmarks, kMappedArea, 0.3);
  w->index = TriangleIndex(w->grid, 2.0, 12.0, 0.08);  // the defaults' sides and tolerance
  w->hash = TriangleHash(w->grid, 2.0, 12.0, 0.08);
  return w;
}

// Every match must be congruent to the query within the tolerance, with the same orientation.
void ExpectCongruent(const std::vector<Eigen::Vector2d>& landmarks,
                     const std::array<Eigen::Vector2d, 3>& t,
                     const std::vector<TriangleMatch>& matches,
                     double tolerance) {
  for (const TriangleMatch& m : matches) {
    for (int a = 0; a < 3; ++a) {
      const int b = (a + 1) % 3;
      const double map_side = (landmarks[m.landmarks[b]] - landmarks[m.landmarks[a]]).norm();
      EXPECT_LE(std::abs(map_side - (t[b] - t[a]).norm()), tolerance + 1e-9);
    }
    const double map_area = Cross(landmarks[m.landmarks[1]] - landmarks[m.landmarks[0]],
                                  landmarks[m.landmarks[2]] - landmarks[m.landmarks[0]]);
    EXPECT_GT(map_area * Cross(t[1] - t[0], t[2] - t[0]), 0.0) << "a mirror image matched";
  }
}

TEST(TriangleIndex, MatchFindsTheTrueTripleAndRejectsTheMirrorImage) {
  const auto world = MakeTriangleWorld(31);
  const std::vector<Eigen::Vector2d>& lm = world->landmarks;
  std::mt19937_64 rng(32);
  std::uniform_int_distribution<int> pick(0, static_cast<int>(lm.size()) - 1);
  std::normal_distribution<double> noise(0.0, 0.005);
  const Pose2 local_from_global = Pose2(-20.0, 5.0, 1.2).Inverse();
  int trials = 0;
  while (trials < 300) {
    const std::array<int, 3> ids = {pick(rng), pick(rng), pick(rng)};
    const std::array<Eigen::Vector2d, 3> g = {lm[ids[0]], lm[ids[1]], lm[ids[2]]};
    const double sides[3] = {(g[1] - g[0]).norm(), (g[2] - g[1]).norm(), (g[0] - g[2]).norm()};
    const double longest = *std::max_element(sides, sides + 3);
    // Like generation: sides in [2, 12] m, least height >= 0.5 m; and clearly scalene, so that
    // no relabelling of the mirror image is congruent.
    if (*std::min_element(sides, sides + 3) < 2.0 || longest > 12.0) continue;
    if (std::abs(Cross(g[1] - g[0], g[2] - g[0])) / longest < 0.5) continue;
    if (std::abs(sides[0] - sides[1]) < 0.5 || std::abs(sides[1] - sides[2]) < 0.5 ||
        std::abs(sides[2] - sides[0]) < 0.5) {
      continue;
    }
    ++trials;
    std::array<Eigen::Vector2d, 3> t, mirror;
    for (int a = 0; a < 3; ++a) {
      t[a] = local_from_global * g[a] + Eigen::Vector2d(noise(rng), noise(rng));
      mirror[a] = Eigen::Vector2d(-t[a].x(), t[a].y());
    }
    std::vector<TriangleMatch> matches;
    const std::size_t added = world->index.Match(t, &matches);
    EXPECT_EQ(added, matches.size());
    const bool found = std::any_of(matches.begin(), matches.end(), [&](const TriangleMatch& m) {
      return m.landmarks[0] == ids[0] && m.landmarks[1] == ids[1] && m.landmarks[2] == ids[2];
    });
    EXPECT_TRUE(found) << "triangle " << ids[0] << " " << ids[1] << " " << ids[2];
    ExpectCongruent(lm, t, matches, 0.08);

    std::vector<TriangleMatch> mirrored;
    world->index.Match(mirror, &mirrored);
    const std::set<int> truth(ids.begin(), ids.end());
    for (const TriangleMatch& m : mirrored) {
      EXPECT_NE(std::set<int>(m.landmarks.begin(), m.landmarks.end()), truth)
          << "the mirror image matched the true triple";
    }
    ExpectCongruent(lm, mirror, mirrored, 0.08);
  }
}

// Regression: Match once looked for the third vertex only within 2 x tolerance of where the
// shortest side's frame puts it. With a short shortest side and a far third vertex, a rotation of
// that side by noise moves the prediction further than that, and a triangle whose three sides all
// agree within a fraction of the tolerance was missed. Here: map sides 9.64707 / 11.54728 /
// 2.06191 m, query sides off by +0.0135 / -0.0082 / -0.0009 m (tolerance 0.08 m); the third
// vertex is predicted 0.267 m from the landmark. With 2 cm noise per axis on random
// generation-like triangles, about 6 % of the true triples were lost this way (1 cm: 0.4 %).
TEST(TriangleIndex, MatchFindsATriangleWhoseSidesAllAgreeWithinTheTolerance) {
  const std::vector<Eigen::Vector2d> landmarks = {
      {29.5501, 12.8780}, {28.1843, 3.3281}, {30.6807, 14.6023}};
  const LandmarkGrid grid(landmarks, kMappedArea, 0.3);
  const TriangleIndex index(grid, 2.0, 12.0, 0.08);
  const std::array<Eigen::Vector2d, 3> query = {Eigen::Vector2d(29.5434, 12.9020),
                                                Eigen::Vector2d(28.2012, 3.3351),
                                                Eigen::Vector2d(30.7161, 14.5968)};
  for (int a = 0; a < 3; ++a) {  // the premise: congruent within a fifth of the tolerance
    const int b = (a + 1) % 3;
    ASSERT_LT(std::abs((query[b] - query[a]).norm() - (landmarks[b] - landmarks[a]).norm()), 0.016);
  }
  std::vector<TriangleMatch> matches;
  index.Match(query, &matches);
  ASSERT_EQ(matches.size(), 1u);
  EXPECT_EQ(matches[0].landmarks, (std::array<int, 3>{0, 1, 2}));
}

// The hash finds every match of the pair index, for true triples with noise, for isosceles ones
// (several labellings match) and for triangles of nothing; and more: the pair index looks for the
// third vertex within a radius that a thin triangle's errors can exceed (two sides within the
// tolerance, the third vertex further than predicted), the hash tests the three sides alone.
TEST(TriangleHash, FindsEveryMatchOfThePairIndex) {
  const auto world = MakeTriangleWorld(41);
  const std::vector<Eigen::Vector2d>& lm = world->landmarks;
  std::mt19937_64 rng(42);
  std::uniform_int_distribution<int> pick(0, static_cast<int>(lm.size()) - 1);
  std::normal_distribution<double> noise(0.0, 0.02);
  std::uniform_real_distribution<double> side(-6.0, 6.0);
  const Pose2 local_from_global = Pose2(13.0, -2.0, -0.7).Inverse();
  const auto sorted = [](std::vector<TriangleMatch> m) {
    std::vector<std::array<int, 3>> out;
    for (const auto& x : m) out.push_back(x.landmarks);
    std::sort(out.begin(), out.end());
    return out;
  };
  int trials = 0, matched = 0;
  std::size_t total_pairs = 0, total_hash = 0;
  while (trials < 400) {
    std::array<Eigen::Vector2d, 3> t;
    if (trials % 4 == 3) {  // a random triangle, most likely of nothing
      for (auto& v : t) v = Eigen::Vector2d(side(rng), side(rng));
    } else {
      const int a = pick(rng);
      if (!world->grid.bounds().Contains(lm[a])) continue;
      std::vector<std::size_t> near;
      for (std::size_t k = 0; k < lm.size(); ++k) {
        if ((lm[k] - lm[a]).norm() <= 12.0 && static_cast<int>(k) != a) near.push_back(k);
      }
      if (near.size() < 2) continue;
      std::uniform_int_distribution<std::size_t> pn(0, near.size() - 1);
      const std::array<Eigen::Vector2d, 3> g = {lm[a], lm[near[pn(rng)]], lm[near[pn(rng)]]};
      for (int k = 0; k < 3; ++k) {
        t[k] = local_from_global * g[k] + Eigen::Vector2d(noise(rng), noise(rng));
      }
      if (trials % 4 == 2) t[2] = t[0] + Eigen::Vector2d(-(t[1] - t[0]).y(), (t[1] - t[0]).x());
    }
    // Like generation: sides in [2, 12] m, least height >= 0.5 m (flatter, the pair index takes
    // a mirror image too).
    const double sides[3] = {(t[1] - t[0]).norm(), (t[2] - t[1]).norm(), (t[0] - t[2]).norm()};
    const double longest = *std::max_element(sides, sides + 3);
    if (*std::min_element(sides, sides + 3) < 2.0 || longest > 12.0) continue;
    if (std::abs(Cross(t[1] - t[0], t[2] - t[0])) / longest < 0.5) continue;
    ++trials;
    std::vector<TriangleMatch> by_pairs, by_hash;
    world->index.Match(t, &by_pairs);
    const std::size_t added = world->hash.Match(t, &by_hash);
    EXPECT_EQ(added, by_hash.size());
    const auto hashed = sorted(by_hash), paired = sorted(by_pairs);
    EXPECT_TRUE(std::includes(hashed.begin(), hashed.end(), paired.begin(), paired.end()))
        << "trial " << trials;
    ExpectCongruent(lm, t, by_hash, 0.08);
    ExpectCongruent(lm, t, by_pairs, 0.08);
    matched += paired.empty() ? 0 : 1;
    total_pairs += paired.size();
    total_hash += hashed.size();
  }
  EXPECT_GT(matched, 200);  // the premise: most queries match something
  // More, but not many more: what the pair index misses lies at the tolerance's edge (here, with
  // 2 cm of noise on 8 cm of tolerance, about a fifth more).
  EXPECT_GT(total_hash, total_pairs);
  EXPECT_LE(total_hash, total_pairs + total_pairs / 2);
}

TEST(TriangleHash, FindsATriangleWhoseSidesAllAgreeWithinTheTolerance) {
  // TriangleIndex's regression case above: a short side and a far third vertex.
  const std::vector<Eigen::Vector2d> landmarks = {
      {29.5501, 12.8780}, {28.1843, 3.3281}, {30.6807, 14.6023}};
  const LandmarkGrid grid(landmarks, kMappedArea, 0.3);
  const TriangleHash hash(grid, 2.0, 12.0, 0.08);
  EXPECT_EQ(hash.triangle_count(), 1u);
  const std::array<Eigen::Vector2d, 3> query = {Eigen::Vector2d(29.5434, 12.9020),
                                                Eigen::Vector2d(28.2012, 3.3351),
                                                Eigen::Vector2d(30.7161, 14.5968)};
  std::vector<TriangleMatch> matches;
  hash.Match(query, &matches);
  ASSERT_EQ(matches.size(), 1u);
  EXPECT_EQ(matches[0].landmarks, (std::array<int, 3>{0, 1, 2}));
  const std::array<Eigen::Vector2d, 3> mirror = {Eigen::Vector2d(-29.5434, 12.9020),
                                                 Eigen::Vector2d(-28.2012, 3.3351),
                                                 Eigen::Vector2d(-30.7161, 14.5968)};
  matches.clear();
  EXPECT_EQ(hash.Match(mirror, &matches), 0u);
}

// ---------------------------------------------------------------------------------------------
// Generation on either index

TEST(IncrementalRansac, TheTriangleHashRecoversPsiLikeThePairBandsWithAtLeastTheirHypotheses) {
  ProblemSpec spec;
  spec.outlier_ratio = 0.7;
  spec.seed = 2;
  const Problem problem = MakeProblem(spec);
  config::Relocator options = Options(config::Relocator::EXHAUSTIVE);
  IncrementalRansac pairs(options, 1);
  const RunResult by_pairs = RunProblem(&pairs, problem);
  options.set_index(config::Relocator::TRIANGLE_HASH);
  IncrementalRansac hash(options, 1);
  const RunResult by_hash = RunProblem(&hash, problem);
  ExpectRecovers(by_hash.estimates.back(), problem);
  EXPECT_EQ(by_hash.estimates.back().state, RelocationState::kRelocated);
  EXPECT_GE(hash.hypothesis_count(), pairs.hypothesis_count());
  EXPECT_EQ(hash.stats().triples, pairs.stats().triples);  // the same triples looked up
}

}  // namespace
}  // namespace reloc::relocator
