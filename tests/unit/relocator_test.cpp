// Incremental RANSAC (services/ransac-relocator): the building blocks against brute force, the
// order rules against what incremental_ransac.h promises (through set_trace), bad input, and
// synthetic matching problems whose psi is known. Pure core code: no DDS, no network.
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

#include "reloc/common/point_index.h"
#include "reloc/pipeline/pipeline.h"
#include "reloc/relocator/incremental_ransac.h"
#include "reloc/relocator/landmark_grid.h"
#include "reloc/relocator/rigid_fit.h"
#include "reloc/relocator/triangle_index.h"
#include "reloc/testing/test_support.h"

namespace reloc::relocator {
namespace {

using Scheme = config::Relocator::Scheme;

config::Relocator Options(Scheme scheme) {
  static const config::Scenario scenario = testing::PaperScenario();
  return pipeline::SchemeOptions(scenario, scheme);
}

// ---------------------------------------------------------------------------------------------
// Synthetic matching problems with a known psi (global_from_local).

constexpr double kDensity = 0.125;  // landmarks per m^2, the paper's
constexpr double kRangeM = 10.0;    // a feature is observed within this distance of the robot
constexpr double kNoiseM = 0.02;    // feature position noise per axis
const Box2 kWorld{-100.0, -60.0, 100.0, 60.0};
const Box2 kMappedArea{-100.0, -20.0, 100.0, 20.0};  // 200 m x 40 m

struct ProblemSpec {
  double outlier_ratio = 0.1;  // share of the features at random positions
  double moved_ratio = 0.05;   // share of the landmarks moved since the map was made
  // The robot's straight path in the global frame; it crosses the mapped area by default.
  Eigen::Vector2d start{10.0, -40.0};
  Eigen::Vector2d goal{10.0, 40.0};
  int viewpoints = 41;
  std::uint64_t seed = 1;
};

struct Problem {
  GlobalMap map;
  Pose2 global_from_local;
  std::vector<LocalMap> local_maps;
  std::vector<Pose2> robot_in_global;                              // per local map
  std::unordered_map<std::uint32_t, Eigen::Vector2d> position;     // local frame, by id
  std::unordered_map<std::uint32_t, std::size_t> first_viewpoint;  // index of its first map
  std::unordered_set<std::uint32_t> outliers;                      // random or moved
};

Problem MakeProblem(const ProblemSpec& spec) {
  std::mt19937_64 rng(spec.seed);
  std::uniform_real_distribution<double> ux(kWorld.min_x_m, kWorld.max_x_m);
  std::uniform_real_distribution<double> uy(kWorld.min_y_m, kWorld.max_y_m);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::normal_distribution<double> noise(0.0, kNoiseM);
  Problem p;
  p.global_from_local = Pose2(37.25, -12.5, 2.1);
  p.map.mapped_area = kMappedArea;
  struct Point {
    Eigen::Vector2d at;  // where it is now, global frame
    bool outlier;
  };
  std::vector<Point> points;
  const auto landmarks = static_cast<int>(std::lround(kDensity * kWorld.Area()));
  for (int k = 0; k < landmarks; ++k) {
    const Eigen::Vector2d at(ux(rng), uy(rng));
    if (kMappedArea.Contains(at)) p.map.landmarks.push_back(at);
    const bool moved = unit(rng) < spec.moved_ratio;
    points.push_back({moved ? Eigen::Vector2d(ux(rng), uy(rng)) : at, moved});
  }
  const auto outliers =
      static_cast<int>(std::lround(landmarks * spec.outlier_ratio / (1.0 - spec.outlier_ratio)));
  for (int k = 0; k < outliers; ++k) points.push_back({Eigen::Vector2d(ux(rng), uy(rng)), true});

  const Pose2 local_from_global = p.global_from_local.Inverse();
  std::vector<std::int64_t> id_of(points.size(), -1);
  std::vector<LocalMapFeature> features;
  const Eigen::Vector2d direction = (spec.goal - spec.start).normalized();
  const double heading = std::atan2(direction.y(), direction.x());
  for (int v = 0; v < spec.viewpoints; ++v) {
    const double s = spec.viewpoints > 1 ? static_cast<double>(v) / (spec.viewpoints - 1) : 0.0;
    const Pose2 robot(spec.start + s * (spec.goal - spec.start), heading);
    LocalMap local;
    local.stamp.seq = static_cast<std::uint64_t>(v) + 1;
    local.robot_in_local = local_from_global * robot;
    for (std::size_t k = 0; k < points.size(); ++k) {
      if ((points[k].at - robot.translation()).norm() > kRangeM) continue;
      if (id_of[k] < 0) {
        // Ids in order of first sight, not contiguous.
        const auto id = static_cast<std::uint32_t>(7 + 3 * features.size());
        id_of[k] = id;
        LocalMapFeature f;
        f.id = id;
        f.position_m = local_from_global * points[k].at + Eigen::Vector2d(noise(rng), noise(rng));
        f.first_seq = local.stamp.seq;
        features.push_back(f);
        p.position[id] = f.position_m;
        p.first_viewpoint[id] = static_cast<std::size_t>(v);
        if (points[k].outlier) p.outliers.insert(id);
      }
      local.observed_ids.push_back(static_cast<std::uint32_t>(id_of[k]));
    }
    local.features = features;
    p.local_maps.push_back(std::move(local));
    p.robot_in_global.push_back(robot);
  }
  return p;
}

const Problem& EasyProblem() {
  static const Problem problem = MakeProblem(ProblemSpec{});
  return problem;
}

// One run of a relocator over a problem: the estimate and the trace of every viewpoint.
struct RunResult {
  std::vector<RelocatorEstimate> estimates;
  std::vector<std::vector<ScoredPair>> traces;
  std::vector<RelocatorStats> stats;
};

RunResult RunProblem(IncrementalRansac* relocator, const Problem& problem) {
  RunResult run;
  std::string why;
  if (!relocator->has_map()) {
    EXPECT_TRUE(relocator->SetGlobalMap(problem.map, &why)) << why;
  }
  for (const LocalMap& local : problem.local_maps) {
    run.traces.emplace_back();
    relocator->set_trace(&run.traces.back());
    const std::optional<RelocatorEstimate> estimate = relocator->Process(local);
    relocator->set_trace(nullptr);
    EXPECT_TRUE(estimate.has_value()) << "viewpoint " << local.stamp.seq;
    run.estimates.push_back(estimate.value_or(RelocatorEstimate{}));
    run.stats.push_back(relocator->stats());
  }
  return run;
}

RunResult RunProblem(const config::Relocator& options,
                     const Problem& problem,
                     std::uint64_t seed = 1) {
  IncrementalRansac relocator(options, seed);
  return RunProblem(&relocator, problem);
}

std::uint64_t PairKey(std::uint32_t hypothesis, std::uint32_t feature_id) {
  return (static_cast<std::uint64_t>(hypothesis) << 32) | feature_id;
}

// The header's informative pair, seen from outside: the feature is not one of h's three
// generating features, and h maps it into the mapped area.
bool Informative(const IncrementalRansac& relocator,
                 std::uint32_t h,
                 std::uint32_t id,
                 const Problem& problem) {
  const IncrementalRansac::HypothesisView view = relocator.hypothesis(h);
  if (std::find(view.feature_ids.begin(), view.feature_ids.end(), id) != view.feature_ids.end()) {
    return false;
  }
  return problem.map.mapped_area.Contains(view.global_from_local * problem.position.at(id));
}

// What a run could have scored, from the hypotheses it made (their psi is fixed) and the
// features' known positions (fixed too: nothing moves, nothing vanishes in these problems).
struct Oracle {
  std::vector<std::size_t> created;                     // viewpoint that made each hypothesis
  std::vector<std::vector<std::uint32_t>> informative;  // per hypothesis: informative feature ids
  std::unordered_map<std::uint32_t, std::vector<std::uint32_t>> informative_for;  // by feature
  std::vector<std::uint64_t> existing;  // per viewpoint: informative pairs that exist by then
  std::vector<std::uint64_t> unscored;  // per viewpoint: existing minus those scored before
  // A hypothesis (feature) that has an informative feature (hypothesis) already when it is
  // made (arrives): it cannot be started without showing up in the trace.
  std::vector<bool> hypothesis_visible;
  std::unordered_set<std::uint32_t> feature_visible;
};

Oracle MakeOracle(const IncrementalRansac& relocator, const RunResult& run, const Problem& p) {
  Oracle o;
  const std::size_t n = run.estimates.size();
  for (std::size_t v = 0; v < n; ++v) {
    while (o.created.size() < run.estimates[v].hypotheses) o.created.push_back(v);
  }
  o.informative.resize(o.created.size());
  o.hypothesis_visible.assign(o.created.size(), false);
  std::vector<std::uint64_t> appear(n, 0);
  for (std::uint32_t h = 0; h < o.created.size(); ++h) {
    for (const auto& [id, first] : p.first_viewpoint) {
      if (!Informative(relocator, h, id, p)) continue;
      o.informative[h].push_back(id);
      o.informative_for[id].push_back(h);
      ++appear[std::max(o.created[h], first)];
      if (first <= o.created[h]) o.hypothesis_visible[h] = true;
      if (o.created[h] <= first) o.feature_visible.insert(id);
    }
    std::sort(o.informative[h].begin(), o.informative[h].end());
  }
  for (auto& [id, hs] : o.informative_for) std::sort(hs.begin(), hs.end());
  std::uint64_t existing = 0, scored = 0;
  for (std::size_t v = 0; v < n; ++v) {
    existing += appear[v];
    o.existing.push_back(existing);
    o.unscored.push_back(existing - scored);
    scored += run.traces[v].size();
  }
  return o;
}

// Scored pairs in order, with the viewpoint (index) that scored them.
struct TracedPair {
  ScoredPair pair;
  std::size_t viewpoint;
};

std::vector<TracedPair> Flatten(const RunResult& run) {
  std::vector<TracedPair> all;
  for (std::size_t v = 0; v < run.traces.size(); ++v) {
    for (const ScoredPair& pair : run.traces[v]) all.push_back({pair, v});
  }
  return all;
}

// The estimate's distance from the robot's true position at the problem's last viewpoint
// (infinite without an estimate).
double RobotError(const RelocatorEstimate& estimate, const Problem& problem) {
  if (!estimate.valid) return std::numeric_limits<double>::infinity();
  return (estimate.robot_in_global.translation() - problem.robot_in_global.back().translation())
      .norm();
}

void ExpectRecovers(const RelocatorEstimate& estimate, const Problem& problem) {
  ASSERT_TRUE(estimate.valid);
  const Pose2& truth = problem.robot_in_global.back();
  EXPECT_LT((estimate.robot_in_global.translation() - truth.translation()).norm(), 0.3);
  EXPECT_LT(std::abs(NormalizeAngle(estimate.robot_in_global.theta() - truth.theta())), 0.01);
  EXPECT_LT(std::abs(NormalizeAngle(estimate.global_from_local.theta() -
                                    problem.global_from_local.theta())),
            0.01);
}

constexpr Scheme kSchemes[] = {config::Relocator::HYBRID,
                               config::Relocator::DEPTH_FIRST,
                               config::Relocator::BREADTH_FIRST,
                               config::Relocator::EXHAUSTIVE};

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

// ---------------------------------------------------------------------------------------------
// TriangleIndex

double Cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return a.x() * b.y() - a.y() * b.x();
}

struct TriangleWorld {
  std::vector<Eigen::Vector2d> landmarks;
  LandmarkGrid grid;
  TriangleIndex index;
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

// ---------------------------------------------------------------------------------------------
// PlanGroupDraws

// n'(i) = ceil(alpha w(i)), w(i) = n(i) 2^(m i), for one alpha (with the remainder rule, the
// groups whose ceil steps up first): exactly when max_i (n'(i) - 1) / w(i) <= min_i n'(i) / w(i)
// over the non-empty groups.
void ExpectCeilOfOneAlpha(const std::vector<std::uint32_t>& sizes,
                          double exponent,
                          const std::vector<std::uint32_t>& draws) {
  ASSERT_EQ(draws.size(), sizes.size());
  double lower = 0.0, upper = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < sizes.size(); ++i) {
    if (sizes[i] == 0) {
      EXPECT_EQ(draws[i], 0u) << "group " << i << " is empty";
      continue;
    }
    EXPECT_GE(draws[i], 1u) << "group " << i;
    const double w = sizes[i] * std::pow(2.0, exponent * static_cast<double>(i));
    lower = std::max(lower, (draws[i] - 1.0) / w);
    upper = std::min(upper, draws[i] / w);
  }
  EXPECT_LE(lower, upper * (1.0 + 1e-9));
}

std::uint64_t Sum(const std::vector<std::uint32_t>& v) {
  std::uint64_t s = 0;
  for (const auto x : v) s += x;
  return s;
}

TEST(PlanGroupDraws, SumsExactlyToTheTotalAsTheCeilOfOneAlpha) {
  std::mt19937_64 rng(41);
  std::uniform_int_distribution<int> groups(1, 12);
  std::uniform_int_distribution<std::uint32_t> size(1, 20000);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int trial = 0; trial < 500; ++trial) {
    std::vector<std::uint32_t> sizes(groups(rng));
    std::uint32_t nonempty = 0;
    for (auto& n : sizes) {
      n = unit(rng) < 0.3 ? 0 : (unit(rng) < 0.5 ? size(rng) % 20 + 1 : size(rng));
      nonempty += n > 0 ? 1 : 0;
    }
    const double exponent = std::vector<double>{0.0, 0.5, 1.0, 2.0, 3.0}[trial % 5];
    const std::uint32_t total = nonempty + static_cast<std::uint32_t>(5000 * unit(rng));
    const std::vector<std::uint32_t> draws = PlanGroupDraws(sizes, exponent, total);
    SCOPED_TRACE(::testing::Message() << "trial " << trial);
    EXPECT_EQ(Sum(draws), nonempty > 0 ? total : 0u);
    if (nonempty > 0) ExpectCeilOfOneAlpha(sizes, exponent, draws);
  }
}

TEST(PlanGroupDraws, FollowsTheGroupWeights) {
  // Equal sizes: the draws grow with the group (2^i).
  const std::vector<std::uint32_t> equal(10, 50);
  const std::vector<std::uint32_t> rising = PlanGroupDraws(equal, 1.0, 1000);
  EXPECT_EQ(Sum(rising), 1000u);
  EXPECT_TRUE(std::is_sorted(rising.begin(), rising.end()));
  EXPECT_GT(rising.back(), 100 * rising.front());
  ExpectCeilOfOneAlpha(equal, 1.0, rising);
  // m = 0: proportional to the sizes, so equal groups differ by at most one.
  const std::vector<std::uint32_t> flat = PlanGroupDraws(equal, 0.0, 1000);
  EXPECT_EQ(Sum(flat), 1000u);
  EXPECT_LE(
      *std::max_element(flat.begin(), flat.end()) - *std::min_element(flat.begin(), flat.end()),
      1u);
  // The remainder goes to the group whose ceil steps up first; ties to the higher group.
  EXPECT_EQ(PlanGroupDraws({50, 50, 50}, 0.0, 100), (std::vector<std::uint32_t>{33, 33, 34}));
  EXPECT_EQ(PlanGroupDraws({50, 50, 50}, 0.0, 101), (std::vector<std::uint32_t>{33, 34, 34}));
  // Empty groups get nothing.
  const std::vector<std::uint32_t> gaps = {10, 0, 5, 0, 3};
  const std::vector<std::uint32_t> gap_draws = PlanGroupDraws(gaps, 1.0, 100);
  EXPECT_EQ(gap_draws[1], 0u);
  EXPECT_EQ(gap_draws[3], 0u);
  EXPECT_EQ(Sum(gap_draws), 100u);
  ExpectCeilOfOneAlpha(gaps, 1.0, gap_draws);
}

TEST(PlanGroupDraws, ExtremeWeightsStayInBoundsAndSumToTheTotal) {
  // 64 groups with exponent 16 (the validation's limits): 2^(16 i) spans 1e300. Only group 0
  // non-empty once wrote past the end of the result; mixed groups must still sum exactly.
  std::vector<std::uint32_t> only_low(64, 0);
  only_low[0] = 1;
  std::vector<std::uint32_t> draws = PlanGroupDraws(only_low, 16.0, 70000);
  ASSERT_EQ(draws.size(), 64u);
  EXPECT_EQ(draws[0], 70000u);
  std::vector<std::uint32_t> mixed(64, 0);
  mixed[0] = 100000;
  mixed[3] = 2;
  mixed[63] = 1;
  draws = PlanGroupDraws(mixed, 16.0, 1000);
  EXPECT_EQ(std::accumulate(draws.begin(), draws.end(), 0u), 1000u);
  EXPECT_GE(draws[0], 1u);  // underflowed to a zero weight, still one draw
  EXPECT_GE(draws[3], 1u);
  EXPECT_GT(draws[63], 900u);
}

TEST(PlanGroupDraws, MoreNonEmptyGroupsThanDrawsGivesOneEachToTheHighest) {
  const std::vector<std::uint32_t> sizes = {4, 0, 7, 1, 0, 2, 9};  // 5 non-empty groups
  EXPECT_EQ(PlanGroupDraws(sizes, 1.0, 3), (std::vector<std::uint32_t>{0, 0, 0, 1, 0, 1, 1}));
  EXPECT_EQ(PlanGroupDraws(sizes, 1.0, 5), (std::vector<std::uint32_t>{1, 0, 1, 1, 0, 1, 1}));
  EXPECT_EQ(PlanGroupDraws(sizes, 1.0, 0), std::vector<std::uint32_t>(7, 0));
  EXPECT_EQ(PlanGroupDraws(std::vector<std::uint32_t>(4, 0), 1.0, 1000),
            std::vector<std::uint32_t>(4, 0));
}

TEST(PlanGroupDraws, ThePapersExample) {
  // Shaped like the paper's Fig. 6: most hypotheses in the bottom group, a few in each above.
  const std::vector<std::uint32_t> sizes = {15000, 300, 100, 50, 30, 20, 10, 8, 6, 5};
  const std::vector<std::uint32_t> draws = PlanGroupDraws(sizes, 1.0, 1000);
  EXPECT_EQ(Sum(draws), 1000u);
  ExpectCeilOfOneAlpha(sizes, 1.0, draws);
  // Per hypothesis, a higher group is drawn more often: by 2^i up to the rounding.
  for (std::size_t i = 1; i < sizes.size(); ++i) {
    EXPECT_GE(static_cast<double>(draws[i]) / sizes[i],
              static_cast<double>(draws[i - 1]) / sizes[i - 1])
        << "group " << i;
  }
  const double top = static_cast<double>(draws[9]) / sizes[9];
  const double bottom = static_cast<double>(draws[0]) / sizes[0];
  EXPECT_GT(top / bottom, 450.0);  // 2^9 = 512
  EXPECT_LT(top / bottom, 560.0);
  EXPECT_GT(draws[0], 500u);  // the bottom group still takes most draws: it is 97 % of S_h
}

// ---------------------------------------------------------------------------------------------
// WilsonLowerBound

TEST(WilsonLowerBound, IsZeroWithoutScoringsBelowTheRatioAndRisesWithEvidence) {
  EXPECT_EQ(WilsonLowerBound(0, 0, 1.96), 0.0);
  EXPECT_EQ(WilsonLowerBound(0, 25, 1.96), 0.0);
  EXPECT_NEAR(WilsonLowerBound(8, 10, 1.96), 0.4902, 1e-4);  // the textbook value
  for (const auto& [s, q] : std::vector<std::pair<std::uint32_t, std::uint32_t>>{
           {1, 1}, {1, 10}, {5, 10}, {10, 10}, {3, 200}, {999, 1000}}) {
    const double lb = WilsonLowerBound(s, q, 1.96);
    EXPECT_GT(lb, 0.0) << s << "/" << q;
    EXPECT_LT(lb, static_cast<double>(s) / q) << s << "/" << q;
    EXPECT_LT(WilsonLowerBound(s, q, 3.0), lb) << "a larger z is more cautious";
  }
  for (const double ratio : {0.05, 0.3, 0.5, 0.9, 1.0}) {
    double previous = -1.0;
    for (const std::uint32_t q : {20u, 40u, 100u, 1000u, 100000u}) {  // ratio x q is whole
      const auto s = static_cast<std::uint32_t>(std::lround(ratio * q));
      const double lb = WilsonLowerBound(s, q, 1.96);
      EXPECT_GT(lb, previous) << "ratio " << ratio << " q " << q;
      previous = lb;
    }
    EXPECT_NEAR(previous, ratio, 0.01);  // and approaches the ratio
  }
}

// ---------------------------------------------------------------------------------------------
// ChanceSurprise

TEST(ChanceSurprise, IsTheChernoffExponentAgainstChance) {
  const double p0 = 0.035;  // the paper's chance rate
  EXPECT_EQ(ChanceSurprise(0, 0, p0), 0.0);
  EXPECT_EQ(ChanceSurprise(1, 100, p0), 0.0);  // at or below chance: no evidence
  EXPECT_EQ(ChanceSurprise(5, 10, 0.0), 0.0);  // no chance rate to compare with
  // q KL(p || p0), with 0 log 0 = 0 at p = 1.
  const double p = 0.3;
  EXPECT_NEAR(ChanceSurprise(30, 100, p0),
              100.0 * (p * std::log(p / p0) + (1 - p) * std::log((1 - p) / (1 - p0))),
              1e-9);
  EXPECT_NEAR(ChanceSurprise(20, 20, p0), -20.0 * std::log(p0), 1e-9);
  // Linear in q at a fixed ratio, and rising with the ratio.
  EXPECT_NEAR(ChanceSurprise(300, 1000, p0), 10.0 * ChanceSurprise(30, 100, p0), 1e-6);
  EXPECT_GT(ChanceSurprise(40, 100, p0), ChanceSurprise(30, 100, p0));
}

// ---------------------------------------------------------------------------------------------
// IncrementalRansac on synthetic problems with a known psi

TEST(IncrementalRansac, EverySchemeRecoversPsiOnAnEasyProblem) {
  const Problem& problem = EasyProblem();  // 10 % outlier features, 5 % moved landmarks
  ASSERT_GT(problem.map.landmarks.size(), 900u);
  for (const Scheme scheme : kSchemes) {
    SCOPED_TRACE(SchemeName(scheme));
    IncrementalRansac relocator(Options(scheme), 1);
    const RunResult run = RunProblem(&relocator, problem);
    const RelocatorEstimate& last = run.estimates.back();
    ExpectRecovers(last, problem);
    EXPECT_GT(last.best_inliers, 10u);
    EXPECT_EQ(last.features, problem.position.size());
    EXPECT_EQ(last.hypotheses, relocator.hypothesis_count());
    // The best hypothesis is a true one: its own psi is close too.
    const Pose2 raw_robot = last.raw_global_from_local * problem.local_maps.back().robot_in_local;
    EXPECT_LT((raw_robot.translation() - problem.robot_in_global.back().translation()).norm(), 0.5);
  }
}

TEST(IncrementalRansac, ExhaustiveRecoversPsiAtSeventyPercentOutlierFeatures) {
  ProblemSpec spec;
  spec.outlier_ratio = 0.7;
  spec.seed = 2;
  const Problem problem = MakeProblem(spec);
  const double outliers = static_cast<double>(problem.outliers.size()) / problem.position.size();
  ASSERT_GT(outliers, 0.65);
  IncrementalRansac relocator(Options(config::Relocator::EXHAUSTIVE), 1);
  const RunResult run = RunProblem(&relocator, problem);
  ExpectRecovers(run.estimates.back(), problem);
  EXPECT_EQ(run.estimates.back().state, RelocationState::kRelocated);
}

TEST(IncrementalRansac, PureOutlierFeaturesNeverLookRelocated) {
  // Every landmark moved: no feature is where the map has it, so no psi is right and the
  // confidence rule must never hold (the best hypothesis is chance).
  ProblemSpec spec;
  spec.outlier_ratio = 0.0;
  spec.moved_ratio = 1.0;
  spec.seed = 3;
  const Problem problem = MakeProblem(spec);
  ASSERT_EQ(problem.outliers.size(), problem.position.size());
  for (const Scheme scheme : {config::Relocator::HYBRID, config::Relocator::EXHAUSTIVE}) {
    SCOPED_TRACE(SchemeName(scheme));
    const RunResult run = RunProblem(Options(scheme), problem);
    EXPECT_GT(run.estimates.back().hypotheses, 100u);
    for (const RelocatorEstimate& e : run.estimates) {
      EXPECT_NE(e.state, RelocationState::kRelocated) << "viewpoint " << e.stamp.seq;
    }
  }
}

// The local map revised rigidly from viewpoint `from` on (as SEIF revises a real robot's early
// estimates): every feature and the robot moved by `revision` in the local frame. The truth in
// the global frame is unchanged, so the right psi becomes global_from_local * revision^-1.
Problem Revised(const Problem& problem, std::size_t from, const Pose2& revision) {
  Problem revised = problem;
  for (std::size_t v = from; v < revised.local_maps.size(); ++v) {
    LocalMap& local = revised.local_maps[v];
    local.robot_in_local = revision * local.robot_in_local;
    for (LocalMapFeature& f : local.features) f.position_m = revision * f.position_m;
  }
  revised.global_from_local = problem.global_from_local * revision.Inverse();
  return revised;
}

TEST(IncrementalRansac, HypothesesFollowTheirFeaturesWhenTheLocalMapIsRevised) {
  // A revision well beyond the inlier radius (0.3 m) after 30 of 41 viewpoints: hypotheses made
  // before it keep their inliers, and only by following their three features do they still map
  // the local map onto the landmarks.
  const Problem problem = Revised(EasyProblem(), 30, Pose2(0.8, -0.5, 0.0));
  for (const double tolerance : {0.01, 0.0}) {
    SCOPED_TRACE(tolerance);
    config::Relocator options = Options(config::Relocator::HYBRID);
    options.set_follow_tolerance_m(tolerance);
    IncrementalRansac relocator(options, 1);
    const RunResult run = RunProblem(&relocator, problem);
    const RelocatorEstimate& last = run.estimates.back();
    ASSERT_TRUE(last.valid);
    const double error = RobotError(last, problem);
    if (tolerance > 0.0) {
      EXPECT_GT(relocator.stats().refits, 0u);
      EXPECT_LT(error, 0.3);
      EXPECT_LT(std::abs(NormalizeAngle(last.global_from_local.theta() -
                                        problem.global_from_local.theta())),
                0.01);
    } else {
      // The paper's fixed psi: the estimate stays where the map was (shows what this pins).
      EXPECT_EQ(relocator.stats().refits, 0u);
      EXPECT_GT(error, 0.5);
    }
  }
}

TEST(IncrementalRansac, AHypothesisWhoseFeaturesNoLongerAgreeKeepsItsPsi) {
  // One generating feature of every hypothesis moved alone (a wrong association): the three
  // pairs are no longer congruent, and psi must not follow it.
  const Problem& problem = EasyProblem();
  config::Relocator options = Options(config::Relocator::HYBRID);
  options.set_follow_tolerance_m(0.01);
  IncrementalRansac relocator(options, 1);
  RunResult run = RunProblem(&relocator, problem);
  ASSERT_GT(relocator.hypothesis_count(), 0u);
  const IncrementalRansac::HypothesisView before = relocator.hypothesis(0);
  LocalMap next = problem.local_maps.back();
  next.stamp.seq += 1;
  for (LocalMapFeature& f : next.features) {
    if (f.id == before.feature_ids[0]) f.position_m += Eigen::Vector2d(1.0, 0.0);
  }
  const std::uint64_t refused = relocator.stats().refits_refused;
  // Score until hypothesis 0 is looked at again (it is drawn at random).
  for (int k = 0; k < 50 && relocator.stats().refits_refused == refused; ++k) {
    ASSERT_TRUE(relocator.Process(next).has_value());
    next.stamp.seq += 1;
  }
  EXPECT_GT(relocator.stats().refits_refused, refused);
  const IncrementalRansac::HypothesisView after = relocator.hypothesis(0);
  EXPECT_NEAR(after.global_from_local.x(), before.global_from_local.x(), 1e-9);
  EXPECT_NEAR(after.global_from_local.y(), before.global_from_local.y(), 1e-9);
  EXPECT_NEAR(after.global_from_local.theta(), before.global_from_local.theta(), 1e-9);
}

// Every feature first placed `offset_m` off in a random direction, for its first `settle`
// local maps, then where it is (as a real robot's first sighting of a landmark can be).
Problem FirstSeenOff(const Problem& problem, double offset_m, std::size_t settle) {
  Problem off = problem;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> angle(-M_PI, M_PI);
  std::unordered_map<std::uint32_t, Eigen::Vector2d> shift;
  for (const auto& [id, first] : problem.first_viewpoint) {
    const double a = angle(rng);
    shift[id] = offset_m * Eigen::Vector2d(std::cos(a), std::sin(a));
  }
  for (std::size_t v = 0; v < off.local_maps.size(); ++v) {
    for (LocalMapFeature& f : off.local_maps[v].features) {
      if (v < problem.first_viewpoint.at(f.id) + settle) f.position_m += shift.at(f.id);
    }
  }
  return off;
}

TEST(IncrementalRansac, FeaturesFirstSeenOffGenerateAgainOnceTheySettle) {
  // 0.6 m off at first (four times triangle_tolerance_m): the triples a feature makes when it
  // arrives match no landmark triple; only generating again from where it settled finds psi.
  const Problem problem = FirstSeenOff(EasyProblem(), 0.6, 2);
  for (const double regenerate : {0.1, 0.0}) {
    SCOPED_TRACE(regenerate);
    config::Relocator options = Options(config::Relocator::HYBRID);
    options.set_regenerate_moved_m(regenerate);
    IncrementalRansac relocator(options, 1);
    const RunResult run = RunProblem(&relocator, problem);
    const RelocatorEstimate& last = run.estimates.back();
    const double error = RobotError(last, problem);
    if (regenerate > 0.0) {
      EXPECT_GT(relocator.stats().regenerations, problem.position.size() / 2);
      ExpectRecovers(last, problem);
      EXPECT_EQ(last.state, RelocationState::kRelocated);
    } else {
      // Generated once, from where each feature first was (shows what this pins).
      EXPECT_EQ(relocator.stats().regenerations, 0u);
      EXPECT_NE(last.state, RelocationState::kRelocated);
      EXPECT_GT(error, 0.3);
    }
  }
}

TEST(IncrementalRansac, PreVerificationKeepsTrueHypothesesAndDropsMostFalseOnes) {
  // The T(d,d) test: a congruent triple's hypothesis joins S_h only if 2 of 8 further covisible
  // features land on landmarks. On the easy problem (90 % of the features inliers under the true
  // psi, chance about 0.035 under a false one) most false hypotheses fail it and psi is found.
  const Problem& problem = EasyProblem();
  // A hypothesis is false when it maps the local origin more than a metre from where psi does.
  const auto false_ones = [&](const IncrementalRansac& r) {
    std::size_t count = 0;
    for (std::size_t h = 0; h < r.hypothesis_count(); ++h) {
      const Pose2 psi = r.hypothesis(h).global_from_local;
      count += (psi.translation() - problem.global_from_local.translation()).norm() > 1.0;
    }
    return count;
  };
  IncrementalRansac plain(Options(config::Relocator::HYBRID), 1);
  RunProblem(&plain, problem);
  config::Relocator options = Options(config::Relocator::HYBRID);
  options.set_verify_features(8);
  options.set_verify_min_inliers(2);
  IncrementalRansac relocator(options, 1);
  const RunResult run = RunProblem(&relocator, problem);
  ExpectRecovers(run.estimates.back(), problem);
  EXPECT_GT(relocator.stats().verify_rejected, 0u);
  // P(2 of 8 by chance) is about 0.03: at least ten times fewer false hypotheses; the true ones
  // (each of their features an inlier at 0.9) mostly pass.
  ASSERT_GT(false_ones(plain), 100u);
  EXPECT_LT(false_ones(relocator) * 10, false_ones(plain));
  EXPECT_GT(relocator.hypothesis_count() - false_ones(relocator),
            (plain.hypothesis_count() - false_ones(plain)) / 2);
  // No hypothesis scores a feature its verification used, and each used at most 8.
  std::vector<std::unordered_set<std::uint32_t>> verified(relocator.hypothesis_count());
  for (std::size_t h = 0; h < relocator.hypothesis_count(); ++h) {
    const auto view = relocator.hypothesis(h);
    EXPECT_LE(view.verified_ids.size(), 8u);
    verified[h].insert(view.verified_ids.begin(), view.verified_ids.end());
  }
  int spent = 0;
  for (const auto& trace : run.traces) {
    for (const ScoredPair& p : trace) spent += verified[p.hypothesis].count(p.feature_id);
  }
  EXPECT_EQ(spent, 0);
}

TEST(IncrementalRansac, FinalistsScoredOverEveryFeatureAtATightRadiusPartTrueFromLucky) {
  // 90 % of the landmarks moved: the true hypothesis' ratio is about 0.1 above chance, and with
  // each hypothesis scoring a feature at most once a lucky false one often outranks it. Over 16
  // such problems, the finalist that matches most features at 0.1 m after refinement is right
  // at least as often as the preference rule's best (4 -> 6 and 6 -> 7 of 16 with g++ and clang
  // builds; a choice that ignored the count would lose runs), and final_inliers says what it
  // matched.
  int plain_right = 0, finalists_right = 0;
  for (std::uint64_t seed = 1; seed <= 16; ++seed) {
    SCOPED_TRACE(seed);
    ProblemSpec spec;
    spec.outlier_ratio = 0.0;
    spec.moved_ratio = 0.9;
    spec.seed = seed;
    const Problem problem = MakeProblem(spec);
    const auto right = [&](const RelocatorEstimate& e) { return RobotError(e, problem) < 0.3; };
    const config::Relocator plain = Options(config::Relocator::HYBRID);
    const RelocatorEstimate before = RunProblem(plain, problem).estimates.back();
    EXPECT_EQ(before.final_inliers, 0u);
    config::Relocator options = plain;
    options.set_final_candidates(16);
    options.set_final_radius_m(0.1);
    IncrementalRansac relocator(options, 1);
    const RelocatorEstimate after = RunProblem(&relocator, problem).estimates.back();
    plain_right += right(before) ? 1 : 0;
    finalists_right += right(after) ? 1 : 0;
    // final_inliers: the chosen psi, refined, matches that many features of the last map at 0.1 m.
    const PointIndex2d landmarks(problem.map.landmarks);
    std::uint32_t within = 0;
    std::vector<std::size_t> near;
    for (const LocalMapFeature& f : problem.local_maps.back().features) {
      landmarks.RadiusSearch(after.global_from_local * f.position_m, 0.1, &near);
      within += near.empty() ? 0 : 1;
    }
    EXPECT_EQ(after.final_inliers, within);
  }
  std::printf("right of 16: preference rule %d, finalists %d\n", plain_right, finalists_right);
  EXPECT_GE(finalists_right, plain_right);
  EXPECT_GT(finalists_right, 0);
}

// ---------------------------------------------------------------------------------------------
// Order rules, through the trace

TEST(IncrementalRansacOrder, EveryTracedPairIsInformativeCorrectAndScoredOnce) {
  const Problem& problem = EasyProblem();
  const PointIndex2d landmarks(problem.map.landmarks);
  for (const Scheme scheme : kSchemes) {
    SCOPED_TRACE(SchemeName(scheme));
    IncrementalRansac relocator(Options(scheme), 1);
    const RunResult run = RunProblem(&relocator, problem);
    std::unordered_set<std::uint64_t> seen;
    std::vector<std::uint32_t> inliers(relocator.hypothesis_count(), 0);
    std::vector<std::uint32_t> scorings(relocator.hypothesis_count(), 0);
    int generators = 0, outside = 0, twice = 0, wrong_verdict = 0, not_yet = 0;
    std::uint64_t total = 0;
    for (std::size_t v = 0; v < run.traces.size(); ++v) {
      EXPECT_EQ(run.estimates[v].pairs_scored, run.traces[v].size()) << "viewpoint " << v;
      total += run.traces[v].size();
      for (const ScoredPair& pair : run.traces[v]) {
        ASSERT_LT(pair.hypothesis, run.estimates[v].hypotheses);
        if (problem.first_viewpoint.at(pair.feature_id) > v) ++not_yet;
        const IncrementalRansac::HypothesisView view = relocator.hypothesis(pair.hypothesis);
        const auto& g = view.feature_ids;
        if (std::find(g.begin(), g.end(), pair.feature_id) != g.end()) ++generators;
        const Eigen::Vector2d mapped =
            view.global_from_local * problem.position.at(pair.feature_id);
        if (!problem.map.mapped_area.Contains(mapped)) ++outside;
        if (!seen.insert(PairKey(pair.hypothesis, pair.feature_id)).second) ++twice;
        std::size_t nearest;
        double d2;
        ASSERT_TRUE(landmarks.Nearest(mapped, &nearest, &d2));
        if (std::abs(std::sqrt(d2) - 0.3) > 1e-4 && (std::sqrt(d2) <= 0.3) != pair.inlier) {
          ++wrong_verdict;
        }
        EXPECT_EQ(pair.group >= 0, scheme == config::Relocator::HYBRID);
        scorings[pair.hypothesis] += 1;
        inliers[pair.hypothesis] += pair.inlier ? 1 : 0;
      }
    }
    EXPECT_EQ(generators, 0) << "pairs with one of the hypothesis' own generating features";
    EXPECT_EQ(outside, 0) << "pairs whose feature the hypothesis maps outside the mapped area";
    EXPECT_EQ(twice, 0) << "pairs scored twice (CURSOR)";
    EXPECT_EQ(wrong_verdict, 0) << "inlier verdicts that disagree with a k-d tree";
    EXPECT_EQ(not_yet, 0) << "features scored before they arrived";
    EXPECT_EQ(relocator.stats().pairs_scored, total);
    for (std::uint32_t h = 0; h < relocator.hypothesis_count(); ++h) {
      EXPECT_EQ(relocator.hypothesis(h).scorings, scorings[h]) << "hypothesis " << h;
      EXPECT_EQ(relocator.hypothesis(h).inliers, inliers[h]) << "hypothesis " << h;
    }
  }
}

// The share of steps up in a sequence: about 1/2 for a random order, 1 for creation order, 0 for
// its reverse.
double AscentShare(const std::vector<std::uint32_t>& order) {
  if (order.size() < 2) return 0.0;
  std::size_t up = 0;
  for (std::size_t k = 1; k < order.size(); ++k) up += order[k] > order[k - 1] ? 1 : 0;
  return static_cast<double>(up) / static_cast<double>(order.size() - 1);
}

// Depth- and breadth-first score exactly min(N_p, the informative pairs not yet scored).
void ExpectExactBudget(const RunResult& run, const Oracle& oracle, std::uint64_t budget) {
  int short_viewpoints = 0;
  for (std::size_t v = 0; v < run.estimates.size(); ++v) {
    EXPECT_EQ(run.estimates[v].pairs_scored, std::min(budget, oracle.unscored[v]))
        << "viewpoint " << v;
    short_viewpoints += oracle.unscored[v] < budget ? 1 : 0;
  }
  EXPECT_LT(short_viewpoints, static_cast<int>(run.estimates.size()) / 4) << "N_p seldom binds";
}

TEST(IncrementalRansacOrder, DepthFirstScoresEachHypothesisWithEveryFeatureBeforeTheNext) {
  // What the header promises: a random unstarted hypothesis is scored with every feature, in
  // arrival order, before the next is started; started ones are revisited (with the features
  // that arrived since) only when no unstarted one is left. One triple per feature (a quarter of
  // the hypotheses), so that S_h runs empty at some viewpoints and revisits happen, while N_p
  // still binds at most viewpoints.
  config::Relocator options = Options(config::Relocator::DEPTH_FIRST);
  options.set_triples_per_feature(1);
  options.set_triangle_tolerance_m(0.08);  // the hypothesis count these numbers were set for
  options.set_pairs_per_viewpoint(1500);   // enough for S_h to run empty, N_p still binds
  const Problem& problem = EasyProblem();
  IncrementalRansac relocator(options, 1);
  const RunResult run = RunProblem(&relocator, problem);
  const Oracle oracle = MakeOracle(relocator, run, problem);
  ExpectExactBudget(run, oracle, options.pairs_per_viewpoint());

  const std::vector<TracedPair> all = Flatten(run);
  std::unordered_set<std::uint64_t> scored;
  std::unordered_set<std::uint32_t> appeared;
  std::vector<std::uint32_t> first_runs;
  int revisits = 0, unfinished = 0, early_revisits = 0, out_of_order = 0;
  for (std::size_t k = 0; k < all.size(); ++k) {
    const std::uint32_t h = all[k].pair.hypothesis;
    const bool starts_run = k == 0 || all[k - 1].pair.hypothesis != h;
    if (starts_run && k > 0) {
      // The hypothesis left behind has been scored with every informative feature that had
      // arrived by its last pair (it walked them all before the switch).
      const std::uint32_t left = all[k - 1].pair.hypothesis;
      for (const std::uint32_t id : oracle.informative[left]) {
        if (problem.first_viewpoint.at(id) <= all[k - 1].viewpoint &&
            scored.count(PairKey(left, id)) == 0) {
          ++unfinished;
        }
      }
    }
    if (starts_run && !appeared.insert(h).second) {
      ++revisits;
      // S_h was empty when h was taken up again (after the previous pair): every hypothesis
      // made by then that had an informative feature from the start has been started.
      for (std::uint32_t g = 0; g < run.estimates[all[k - 1].viewpoint].hypotheses; ++g) {
        if (oracle.hypothesis_visible[g] && appeared.count(g) == 0) {
          ++early_revisits;
          break;
        }
      }
    } else if (starts_run) {
      first_runs.push_back(h);
    } else if (problem.first_viewpoint.at(all[k - 1].pair.feature_id) >
               problem.first_viewpoint.at(all[k].pair.feature_id)) {
      ++out_of_order;
    }
    scored.insert(PairKey(h, all[k].pair.feature_id));
  }
  EXPECT_EQ(unfinished, 0) << "informative features a hypothesis skipped before the next began";
  EXPECT_EQ(early_revisits, 0) << "revisits while unstarted hypotheses were left";
  EXPECT_EQ(out_of_order, 0) << "features out of arrival order within a hypothesis' run";
  EXPECT_GT(revisits, 20) << "the revisit rule was not exercised";
  EXPECT_GT(first_runs.size(), 200u);
  EXPECT_GT(AscentShare(first_runs), 0.35) << "S_h is not in random order";
  EXPECT_LT(AscentShare(first_runs), 0.65) << "S_h is not in random order";
}

TEST(IncrementalRansacOrder, BreadthFirstScoresEachFeatureWithEveryHypothesisBeforeTheNext) {
  // The mirror image: a random unstarted feature is scored with every hypothesis, in creation
  // order, before the next; started features take the hypotheses made since only when no
  // unstarted feature is left.
  config::Relocator options = Options(config::Relocator::BREADTH_FIRST);
  options.set_triples_per_feature(1);  // as above: S_o runs empty at some viewpoints
  options.set_triangle_tolerance_m(0.08);
  options.set_pairs_per_viewpoint(1500);
  const Problem& problem = EasyProblem();
  IncrementalRansac relocator(options, 1);
  const RunResult run = RunProblem(&relocator, problem);
  const Oracle oracle = MakeOracle(relocator, run, problem);
  ExpectExactBudget(run, oracle, options.pairs_per_viewpoint());

  const std::vector<TracedPair> all = Flatten(run);
  std::unordered_set<std::uint64_t> scored;
  std::unordered_set<std::uint32_t> appeared;
  std::vector<std::uint32_t> first_runs;
  std::vector<std::pair<std::size_t, std::size_t>> first_run_batches;  // (when, arrived)
  int revisits = 0, unfinished = 0, early_revisits = 0, out_of_order = 0;
  for (std::size_t k = 0; k < all.size(); ++k) {
    const std::uint32_t id = all[k].pair.feature_id;
    const bool starts_run = k == 0 || all[k - 1].pair.feature_id != id;
    if (starts_run && k > 0) {
      const std::uint32_t left = all[k - 1].pair.feature_id;
      const std::size_t by = all[k - 1].viewpoint;
      for (const std::uint32_t h : oracle.informative_for.at(left)) {
        if (oracle.created[h] <= by && scored.count(PairKey(h, left)) == 0) ++unfinished;
      }
    }
    if (starts_run && !appeared.insert(id).second) {
      ++revisits;
      const std::size_t by = all[k - 1].viewpoint;
      for (const std::uint32_t f : oracle.feature_visible) {
        if (problem.first_viewpoint.at(f) <= by && appeared.count(f) == 0) {
          ++early_revisits;
          break;
        }
      }
    } else if (starts_run) {
      first_runs.push_back(id);
      first_run_batches.emplace_back(all[k].viewpoint, problem.first_viewpoint.at(id));
    } else if (all[k - 1].pair.hypothesis >= all[k].pair.hypothesis) {
      ++out_of_order;
    }
    scored.insert(PairKey(all[k].pair.hypothesis, id));
  }
  EXPECT_EQ(unfinished, 0) << "informative hypotheses a feature skipped before the next began";
  EXPECT_EQ(early_revisits, 0) << "revisits while unstarted features were left";
  EXPECT_EQ(out_of_order, 0) << "hypotheses out of creation order within a feature's run";
  EXPECT_GT(revisits, 20) << "the revisit rule was not exercised";
  EXPECT_GT(first_runs.size(), 100u);
  EXPECT_GT(AscentShare(first_runs), 0.35) << "S_o is not in random order";
  EXPECT_LT(AscentShare(first_runs), 0.65) << "S_o is not in random order";
  // Random over all of S_o, not oldest or newest batch first: at one viewpoint, a feature that
  // arrived later is started both after and before one that arrived earlier.
  int later_after = 0, later_before = 0;
  for (std::size_t k = 1; k < first_run_batches.size(); ++k) {
    if (first_run_batches[k].first != first_run_batches[k - 1].first) continue;
    later_after += first_run_batches[k].second > first_run_batches[k - 1].second ? 1 : 0;
    later_before += first_run_batches[k].second < first_run_batches[k - 1].second ? 1 : 0;
  }
  EXPECT_GT(later_after, 5) << "S_o taken newest batch first";
  EXPECT_GT(later_before, 5) << "S_o taken oldest batch first";
}

TEST(IncrementalRansacOrder, HybridDrawsFollowThePlanOfThePapersGroups) {
  const config::Relocator options = Options(config::Relocator::HYBRID);
  const std::uint32_t budget = options.pairs_per_viewpoint();
  const int k = static_cast<int>(options.preference_groups());
  const Problem& problem = EasyProblem();
  IncrementalRansac relocator(options, 1);
  const RunResult run = RunProblem(&relocator, problem);
  const Oracle oracle = MakeOracle(relocator, run, problem);
  std::vector<std::uint32_t> s(relocator.hypothesis_count(), 0), q(s.size(), 0);
  for (std::size_t v = 0; v < run.estimates.size(); ++v) {
    SCOPED_TRACE(::testing::Message() << "viewpoint " << v);
    const RelocatorEstimate& e = run.estimates[v];
    ASSERT_EQ(e.group_sizes.size(), static_cast<std::size_t>(k));
    EXPECT_EQ(Sum(e.group_sizes), e.hypotheses);
    // The groups of this viewpoint: floor(k r_h) of the scorings so far; unscored ones in 0.
    std::vector<std::uint32_t> expected(k, 0);
    for (std::uint32_t h = 0; h < e.hypotheses; ++h) {
      const int group =
          q[h] == 0
              ? 0
              : std::clamp(
                    static_cast<int>(std::floor(k * (static_cast<double>(s[h]) / q[h]))), 0, k - 1);
      ++expected[group];
    }
    EXPECT_EQ(e.group_sizes, expected);
    EXPECT_EQ(e.group_draws, PlanGroupDraws(e.group_sizes, options.preemption_exponent(), budget));
    // This problem always has far more unscored informative pairs than N_p: every draw finds
    // one, so the trace holds exactly n'(i) pairs of each group, N_p in all.
    EXPECT_GE(oracle.unscored[v], 2u * budget);
    EXPECT_EQ(e.pairs_scored, budget);
    std::vector<std::uint32_t> per_group(k, 0);
    for (const ScoredPair& pair : run.traces[v]) {
      ASSERT_GE(pair.group, 0);
      ASSERT_LT(pair.group, k);
      ++per_group[pair.group];
      ++q[pair.hypothesis];
      s[pair.hypothesis] += pair.inlier ? 1 : 0;
    }
    EXPECT_EQ(per_group, e.group_draws);
  }
  EXPECT_EQ(relocator.stats().unscorable_draws, 0u);
  // The groups did spread: some hypotheses reached the top group at some viewpoint.
  EXPECT_TRUE(std::any_of(run.estimates.begin(),
                          run.estimates.end(),
                          [](const RelocatorEstimate& e) { return e.group_sizes.back() > 0; }));
}

TEST(IncrementalRansacOrder, HybridCursorWalksEveryFeatureOnceGivenTheBudget) {
  // Each hypothesis walks the features once, from a random start to the newest, then from the
  // first up to the start. With N_p beyond all the pairs there are, the walks must end: by each
  // viewpoint, every informative pair has been scored, exactly once (no repeats: checked above).
  config::Relocator options = Options(config::Relocator::HYBRID);
  options.set_pairs_per_viewpoint(50000);
  const Problem& problem = EasyProblem();
  IncrementalRansac relocator(options, 1);
  const RunResult run = RunProblem(&relocator, problem);
  const Oracle oracle = MakeOracle(relocator, run, problem);
  std::uint64_t scored = 0;
  for (std::size_t v = 0; v < run.estimates.size(); ++v) {
    ASSERT_LT(oracle.unscored[v], options.pairs_per_viewpoint());
    scored += run.estimates[v].pairs_scored;
    EXPECT_EQ(scored, oracle.existing[v]) << "viewpoint " << v;
  }
}

TEST(IncrementalRansacOrder, LiteralScoringCountsEveryPairAsThePaperDoes) {
  // literal_scoring: pairs outside the mapped area (outliers, but near its edge) and on h's own
  // features (inliers) count too; the default counts neither. Depth-first walks every feature of a
  // hypothesis, so both kinds must show up in its trace with literal scoring, and never without.
  const Problem& problem = EasyProblem();
  for (const bool literal : {false, true}) {
    SCOPED_TRACE(literal ? "literal" : "informative only");
    config::Relocator options = Options(config::Relocator::DEPTH_FIRST);
    options.set_literal_scoring(literal);
    IncrementalRansac relocator(options, 1);
    const RunResult run = RunProblem(&relocator, problem);
    int outside = 0, own = 0;
    for (const auto& trace : run.traces) {
      for (const ScoredPair& pair : trace) {
        const IncrementalRansac::HypothesisView view = relocator.hypothesis(pair.hypothesis);
        const auto& g = view.feature_ids;
        if (std::find(g.begin(), g.end(), pair.feature_id) != g.end()) {
          ++own;
          EXPECT_TRUE(pair.inlier);
        }
        if (!problem.map.mapped_area.Contains(view.global_from_local *
                                              problem.position.at(pair.feature_id))) {
          ++outside;  // an inlier only within r of the area's edge
        }
      }
    }
    if (literal) {
      EXPECT_GT(outside, 0);
      EXPECT_GT(own, 0);
    } else {
      EXPECT_EQ(outside, 0);
      EXPECT_EQ(own, 0);
    }
  }
}

TEST(IncrementalRansacOrder, ExhaustiveScoresEveryInformativePairOnceByEachViewpoint) {
  const Problem& problem = EasyProblem();
  IncrementalRansac relocator(Options(config::Relocator::EXHAUSTIVE), 1);
  const RunResult run = RunProblem(&relocator, problem);
  const Oracle oracle = MakeOracle(relocator, run, problem);
  // Every traced pair is informative, existing and new (checked above for all schemes); with
  // the counts equal, the pairs scored by each viewpoint are exactly the informative ones.
  std::uint64_t scored = 0;
  for (std::size_t v = 0; v < run.estimates.size(); ++v) {
    scored += run.estimates[v].pairs_scored;
    EXPECT_EQ(scored, oracle.existing[v]) << "viewpoint " << v;
  }
  EXPECT_GT(scored, 100000u);
}

TEST(IncrementalRansacOrder, NearestToSampleScoresOnlyFeaturesMappedIntoTheMappedArea) {
  // The robot drives along the mapped area's edge: about half of what it sees lies outside, and
  // so do the features nearest to many of the samples under a wrong psi.
  ProblemSpec spec;
  spec.start = Eigen::Vector2d(-60.0, 20.0);
  spec.goal = Eigen::Vector2d(60.0, 20.0);
  spec.seed = 4;
  const Problem problem = MakeProblem(spec);
  config::Relocator options = Options(config::Relocator::HYBRID);
  options.set_feature_choice(config::Relocator::NEAREST_TO_SAMPLE);
  IncrementalRansac relocator(options, 1);
  const RunResult run = RunProblem(&relocator, problem);
  int outside = 0, generators = 0, twice_now = 0;
  std::unordered_set<std::uint64_t> ever;
  int repeated_later = 0;
  for (std::size_t v = 0; v < run.traces.size(); ++v) {
    std::unordered_set<std::uint64_t> now;
    for (const ScoredPair& pair : run.traces[v]) {
      const IncrementalRansac::HypothesisView view = relocator.hypothesis(pair.hypothesis);
      const auto& g = view.feature_ids;
      if (std::find(g.begin(), g.end(), pair.feature_id) != g.end()) ++generators;
      if (!problem.map.mapped_area.Contains(view.global_from_local *
                                            problem.position.at(pair.feature_id))) {
        ++outside;
      }
      const std::uint64_t key = PairKey(pair.hypothesis, pair.feature_id);
      if (!now.insert(key).second) ++twice_now;
      if (!ever.insert(key).second) ++repeated_later;
    }
    EXPECT_EQ(run.estimates[v].pairs_scored, options.pairs_per_viewpoint()) << "viewpoint " << v;
  }
  EXPECT_EQ(outside, 0) << "features mapped outside the mapped area were scored";
  EXPECT_EQ(generators, 0);
  EXPECT_EQ(twice_now, 0) << "a pair scored twice at one viewpoint";
  EXPECT_EQ(relocator.stats().unscorable_draws, 0u);
  ExpectRecovers(run.estimates.back(), problem);
  // Not the cursor walk: the paper's rule comes back to pairs at later viewpoints.
  EXPECT_GT(repeated_later, 0);
}

// ---------------------------------------------------------------------------------------------
// Determinism

void ExpectSameEstimate(const RelocatorEstimate& a, const RelocatorEstimate& b) {
  EXPECT_EQ(a.state, b.state);
  EXPECT_EQ(a.valid, b.valid);
  EXPECT_EQ(a.global_from_local.x(), b.global_from_local.x());
  EXPECT_EQ(a.global_from_local.y(), b.global_from_local.y());
  EXPECT_EQ(a.global_from_local.theta(), b.global_from_local.theta());
  EXPECT_EQ(a.raw_global_from_local.x(), b.raw_global_from_local.x());
  EXPECT_EQ(a.raw_global_from_local.theta(), b.raw_global_from_local.theta());
  EXPECT_EQ(a.robot_in_global.x(), b.robot_in_global.x());
  EXPECT_EQ(a.robot_in_global.y(), b.robot_in_global.y());
  EXPECT_EQ(a.best_ratio, b.best_ratio);
  EXPECT_EQ(a.best_preference, b.best_preference);
  EXPECT_EQ(a.false_alarms, b.false_alarms);
  EXPECT_EQ(a.best_inliers, b.best_inliers);
  EXPECT_EQ(a.best_scorings, b.best_scorings);
  EXPECT_EQ(a.refined_inliers, b.refined_inliers);
  EXPECT_EQ(a.best_id, b.best_id);
  EXPECT_EQ(a.hypotheses, b.hypotheses);
  EXPECT_EQ(a.features, b.features);
  EXPECT_EQ(a.new_features, b.new_features);
  EXPECT_EQ(a.generated_from, b.generated_from);
  EXPECT_EQ(a.queued_features, b.queued_features);
  EXPECT_EQ(a.new_hypotheses, b.new_hypotheses);
  EXPECT_EQ(a.pairs_scored, b.pairs_scored);
  EXPECT_EQ(a.group_sizes, b.group_sizes);
  EXPECT_EQ(a.group_draws, b.group_draws);
}

bool SameTraces(const RunResult& a, const RunResult& b) {
  if (a.traces.size() != b.traces.size()) return false;
  for (std::size_t v = 0; v < a.traces.size(); ++v) {
    if (a.traces[v].size() != b.traces[v].size()) return false;
    for (std::size_t k = 0; k < a.traces[v].size(); ++k) {
      const ScoredPair& x = a.traces[v][k];
      const ScoredPair& y = b.traces[v][k];
      if (x.hypothesis != y.hypothesis || x.feature_id != y.feature_id || x.inlier != y.inlier ||
          x.group != y.group) {
        return false;
      }
    }
  }
  return true;
}

TEST(IncrementalRansac, TheSameSeedGivesTheSameEstimatesAndAnotherSeedDiffers) {
  const Problem& problem = EasyProblem();
  for (const Scheme scheme : kSchemes) {
    SCOPED_TRACE(SchemeName(scheme));
    config::Relocator options = Options(scheme);
    const RunResult a = RunProblem(options, problem, 5);
    const RunResult b = RunProblem(options, problem, 5);
    ASSERT_EQ(a.estimates.size(), b.estimates.size());
    for (std::size_t v = 0; v < a.estimates.size(); ++v) {
      SCOPED_TRACE(::testing::Message() << "viewpoint " << v);
      ExpectSameEstimate(a.estimates[v], b.estimates[v]);
    }
    EXPECT_TRUE(SameTraces(a, b));
    // Another seed: other triples and orders. What must hold: it still relocates, and the run is
    // not the same one (the seed is used).
    const RunResult c = RunProblem(options, problem, 6);
    ExpectRecovers(c.estimates.back(), problem);
    bool differs = !SameTraces(a, c);
    for (std::size_t v = 0; v < a.estimates.size(); ++v) {
      differs = differs || a.estimates[v].hypotheses != c.estimates[v].hypotheses ||
                a.estimates[v].group_draws != c.estimates[v].group_draws;
    }
    EXPECT_TRUE(differs);
  }
}

// ---------------------------------------------------------------------------------------------
// Bad input

TEST(IncrementalRansacBadInput, WaitsForTheMapThenProceeds) {
  const Problem& problem = EasyProblem();
  IncrementalRansac relocator(Options(config::Relocator::HYBRID), 1);
  EXPECT_FALSE(relocator.has_map());
  std::size_t v = 0;
  for (; v < 5; ++v) {
    const std::optional<RelocatorEstimate> e = relocator.Process(problem.local_maps[v]);
    ASSERT_TRUE(e.has_value());
    EXPECT_EQ(e->state, RelocationState::kWaitingForMap);
    EXPECT_FALSE(e->valid);
    EXPECT_EQ(e->hypotheses, 0u);
    EXPECT_EQ(e->pairs_scored, 0u);
    EXPECT_EQ(e->stamp.seq, problem.local_maps[v].stamp.seq);
  }
  std::string why;
  ASSERT_TRUE(relocator.SetGlobalMap(problem.map, &why)) << why;
  EXPECT_TRUE(relocator.has_map());
  std::optional<RelocatorEstimate> e;
  for (; v < problem.local_maps.size(); ++v) {
    e = relocator.Process(problem.local_maps[v]);
    ASSERT_TRUE(e.has_value());
    EXPECT_NE(e->state, RelocationState::kWaitingForMap);
  }
  ExpectRecovers(*e, problem);
}

TEST(IncrementalRansacBadInput, RefusesAnEmptyOrUnusableMap) {
  IncrementalRansac relocator(Options(config::Relocator::HYBRID), 1);
  std::string why;
  GlobalMap empty;
  empty.mapped_area = kMappedArea;
  EXPECT_FALSE(relocator.SetGlobalMap(empty, &why));
  EXPECT_FALSE(why.empty());
  // Landmarks, but only two inside the mapped area (and a non-finite one).
  GlobalMap two = empty;
  for (int k = 0; k < 50; ++k) two.landmarks.emplace_back(-90.0 + 3.0 * k, 35.0);
  two.landmarks.emplace_back(1.0, 1.0);
  two.landmarks.emplace_back(5.0, 2.0);
  two.landmarks.emplace_back(NAN, 3.0);
  why.clear();
  EXPECT_FALSE(relocator.SetGlobalMap(two, &why));
  EXPECT_FALSE(why.empty());
  // A mapped area of no size, or not finite.
  GlobalMap flat = EasyProblem().map;
  flat.mapped_area.max_y_m = flat.mapped_area.min_y_m;
  why.clear();
  EXPECT_FALSE(relocator.SetGlobalMap(flat, &why));
  EXPECT_FALSE(why.empty());
  flat.mapped_area = kMappedArea;
  flat.mapped_area.max_x_m = NAN;
  EXPECT_FALSE(relocator.SetGlobalMap(flat, &why));
  EXPECT_FALSE(relocator.has_map());
  EXPECT_EQ(relocator.stats().map_updates, 0u);
  const std::optional<RelocatorEstimate> e = relocator.Process(EasyProblem().local_maps[0]);
  ASSERT_TRUE(e.has_value());
  EXPECT_EQ(e->state, RelocationState::kWaitingForMap);
  // A mapped area too large for the inlier grid is refused, not allocated (it once threw).
  GlobalMap huge = two;
  huge.mapped_area.min_x_m = huge.mapped_area.min_y_m = -1e6;
  huge.mapped_area.max_x_m = huge.mapped_area.max_y_m = 1e6;
  why.clear();
  EXPECT_FALSE(relocator.SetGlobalMap(huge, &why));
  EXPECT_NE(why.find("too large"), std::string::npos) << why;
  // Three is enough.
  two.landmarks.emplace_back(9.0, -4.0);
  EXPECT_TRUE(relocator.SetGlobalMap(two, &why)) << why;
}

TEST(IncrementalRansacBadInput, TheSameMapAgainChangesNothingAndAnotherMapRestarts) {
  const Problem& problem = EasyProblem();
  IncrementalRansac relocator(Options(config::Relocator::HYBRID), 1);
  std::string why;
  ASSERT_TRUE(relocator.SetGlobalMap(problem.map, &why));
  std::size_t v = 0;
  for (; v < 20; ++v) relocator.Process(problem.local_maps[v]);
  const std::size_t hypotheses = relocator.hypothesis_count();
  ASSERT_GT(hypotheses, 0u);
  EXPECT_TRUE(relocator.SetGlobalMap(problem.map, &why));
  EXPECT_EQ(relocator.stats().map_updates, 1u);
  EXPECT_EQ(relocator.hypothesis_count(), hypotheses);
  GlobalMap other = problem.map;
  other.landmarks.pop_back();
  EXPECT_TRUE(relocator.SetGlobalMap(other, &why));
  EXPECT_EQ(relocator.stats().map_updates, 2u);
  EXPECT_EQ(relocator.hypothesis_count(), 0u);
  std::optional<RelocatorEstimate> e;
  for (; v < problem.local_maps.size(); ++v) e = relocator.Process(problem.local_maps[v]);
  ASSERT_TRUE(e.has_value());
  ExpectRecovers(*e, problem);
}

// A mapper that restarts publishes a new map (new id, new frame, new feature ids): the relocator
// must not mix its features with the old map's hypotheses, and relocates again from the new one.
TEST(IncrementalRansacBadInput, ANewLocalMapIdStartsTheEstimationOver) {
  const Problem& problem = EasyProblem();
  IncrementalRansac relocator(Options(config::Relocator::HYBRID), 1);
  std::string why;
  ASSERT_TRUE(relocator.SetGlobalMap(problem.map, &why));
  std::size_t v = 0;
  for (; v < 20; ++v) {
    LocalMap local = problem.local_maps[v];
    local.map_id = 7;
    relocator.Process(local);
  }
  ASSERT_GT(relocator.hypothesis_count(), 0u);
  EXPECT_EQ(relocator.stats().local_map_restarts, 0u);
  // The rest of the run under another map id: only what that map holds from now on counts.
  std::optional<RelocatorEstimate> e;
  for (; v < problem.local_maps.size(); ++v) {
    LocalMap local = problem.local_maps[v];
    local.map_id = 8;
    e = relocator.Process(local);
    if (v == 20) {
      EXPECT_EQ(relocator.stats().local_map_restarts, 1u);
      ASSERT_TRUE(e.has_value());
      EXPECT_EQ(e->stamp.seq, local.stamp.seq);
    }
  }
  EXPECT_EQ(relocator.stats().local_map_restarts, 1u);
  ASSERT_TRUE(e.has_value());
  ExpectRecovers(*e, problem);
}

TEST(IncrementalRansacBadInput, FewerThanThreeFeaturesMakeNoHypothesis) {
  // Every scheme (breadth-first once read hypothesis 0 of none here and crashed).
  for (const auto scheme : {config::Relocator::HYBRID,
                            config::Relocator::DEPTH_FIRST,
                            config::Relocator::BREADTH_FIRST,
                            config::Relocator::EXHAUSTIVE}) {
    SCOPED_TRACE(SchemeName(scheme));
    IncrementalRansac relocator(Options(scheme), 1);
    std::string why;
    ASSERT_TRUE(relocator.SetGlobalMap(EasyProblem().map, &why));
    LocalMap local;
    for (std::uint64_t seq = 1; seq <= 6; ++seq) {
      local.stamp.seq = seq;
      if (seq == 2 || seq == 4) {  // one feature, then a second, 5 m apart
        LocalMapFeature f;
        f.id = static_cast<std::uint32_t>(seq);
        f.position_m = Eigen::Vector2d(5.0 * static_cast<double>(seq), 1.0);
        local.features.push_back(f);
      }
      local.observed_ids.clear();
      for (const auto& f : local.features) local.observed_ids.push_back(f.id);
      const std::optional<RelocatorEstimate> e = relocator.Process(local);
      ASSERT_TRUE(e.has_value());
      EXPECT_EQ(e->state, RelocationState::kNoHypothesis);
      EXPECT_FALSE(e->valid);
      EXPECT_EQ(e->hypotheses, 0u);
      EXPECT_EQ(e->pairs_scored, 0u);
      EXPECT_EQ(e->features, local.features.size());
    }
    EXPECT_EQ(relocator.hypothesis_count(), 0u);
    EXPECT_EQ(relocator.stats().triples, 0u);
  }
}

bool AllFinite(const RelocatorEstimate& e) {
  for (const Pose2& p : {e.global_from_local, e.raw_global_from_local, e.robot_in_global}) {
    if (!std::isfinite(p.x()) || !std::isfinite(p.y()) || !std::isfinite(p.theta())) return false;
  }
  return std::isfinite(e.best_ratio) && std::isfinite(e.best_preference) &&
         std::isfinite(e.false_alarms);
}

TEST(IncrementalRansacBadInput, NonFiniteFeaturesAreCountedAndKeptOutOfTheOutput) {
  Problem problem = EasyProblem();
  // A feature that is never finite, in every local map (and observed), and a known feature that
  // is NaN in one local map.
  constexpr std::uint32_t kNanId = 1;
  const std::uint32_t flicker = problem.local_maps[10].features.front().id;
  for (std::size_t v = 0; v < problem.local_maps.size(); ++v) {
    LocalMap& local = problem.local_maps[v];
    LocalMapFeature f;
    f.id = kNanId;
    f.position_m = Eigen::Vector2d(NAN, v % 2 == 0 ? NAN : 3.0);
    local.features.insert(local.features.begin() + static_cast<long>(v % local.features.size()), f);
    local.observed_ids.push_back(kNanId);
    if (v == 20) {
      for (auto& g : local.features) {
        if (g.id == flicker) g.position_m.x() = NAN;
      }
    }
  }
  for (const Scheme scheme : {config::Relocator::HYBRID, config::Relocator::EXHAUSTIVE}) {
    SCOPED_TRACE(SchemeName(scheme));
    IncrementalRansac relocator(Options(scheme), 1);
    const RunResult run = RunProblem(&relocator, problem);
    EXPECT_EQ(relocator.stats().non_finite_features, problem.local_maps.size() + 1);
    for (std::size_t v = 0; v < run.estimates.size(); ++v) {
      EXPECT_TRUE(AllFinite(run.estimates[v])) << "viewpoint " << v;
      const auto& features = problem.local_maps[v].features;
      const auto finite = std::count_if(features.begin(), features.end(), [](const auto& f) {
        return std::isfinite(f.position_m.x()) && std::isfinite(f.position_m.y());
      });
      EXPECT_EQ(run.estimates[v].features, static_cast<std::uint64_t>(finite)) << "viewpoint " << v;
      for (const ScoredPair& pair : run.traces[v]) {
        EXPECT_NE(pair.feature_id, kNanId);
        if (v == 20) {
          EXPECT_NE(pair.feature_id, flicker);
        }
      }
    }
    ExpectRecovers(run.estimates.back(), problem);
  }
}

TEST(IncrementalRansacBadInput, AVanishedFeatureIsCountedAndNeverScoredAgain) {
  const Problem& easy = EasyProblem();
  constexpr std::size_t kGone = 21;  // first local map without it
  // The feature scored most often before it goes (by the hybrid with seed 1).
  const RunResult baseline = RunProblem(Options(config::Relocator::HYBRID), easy);
  std::map<std::uint32_t, int> count;
  for (std::size_t v = 0; v < kGone; ++v) {
    for (const ScoredPair& pair : baseline.traces[v]) ++count[pair.feature_id];
  }
  const std::uint32_t gone =
      std::max_element(count.begin(), count.end(), [](const auto& a, const auto& b) {
        return a.second < b.second;
      })->first;
  ASSERT_GT(count[gone], 10);
  Problem problem = easy;
  for (std::size_t v = kGone; v < problem.local_maps.size(); ++v) {
    auto& features = problem.local_maps[v].features;
    features.erase(std::remove_if(features.begin(),
                                  features.end(),
                                  [&](const LocalMapFeature& f) { return f.id == gone; }),
                   features.end());
    auto& observed = problem.local_maps[v].observed_ids;
    observed.erase(std::remove(observed.begin(), observed.end(), gone), observed.end());
  }
  for (const Scheme scheme : kSchemes) {
    SCOPED_TRACE(SchemeName(scheme));
    IncrementalRansac relocator(Options(scheme), 1);
    const RunResult run = RunProblem(&relocator, problem);
    EXPECT_EQ(relocator.stats().vanished_features, 1u);
    EXPECT_EQ(run.stats[kGone - 1].vanished_features, 0u);
    EXPECT_EQ(run.estimates[kGone].features,
              run.estimates[kGone - 1].features + run.estimates[kGone].new_features - 1);
    for (std::size_t v = kGone; v < run.traces.size(); ++v) {
      for (const ScoredPair& pair : run.traces[v]) {
        EXPECT_NE(pair.feature_id, gone) << "viewpoint " << v;
      }
    }
    ExpectRecovers(run.estimates.back(), problem);
  }
}

TEST(IncrementalRansacBadInput, RepeatedOrOlderViewpointsAreRejected) {
  const Problem& problem = EasyProblem();
  IncrementalRansac relocator(Options(config::Relocator::HYBRID), 1);
  std::string why;
  ASSERT_TRUE(relocator.SetGlobalMap(problem.map, &why));
  for (std::size_t v = 0; v < 5; ++v)
    ASSERT_TRUE(relocator.Process(problem.local_maps[v]).has_value());
  const std::size_t hypotheses = relocator.hypothesis_count();
  const std::uint64_t pairs = relocator.stats().pairs_scored;
  EXPECT_FALSE(relocator.Process(problem.local_maps[4]).has_value());  // repeated
  EXPECT_FALSE(relocator.Process(problem.local_maps[1]).has_value());  // older
  LocalMap newer_content = problem.local_maps[8];                      // newer content, old seq
  newer_content.stamp.seq = 3;
  EXPECT_FALSE(relocator.Process(newer_content).has_value());
  EXPECT_EQ(relocator.stats().rejected_viewpoints, 3u);
  EXPECT_EQ(relocator.stats().viewpoints, 5u);
  EXPECT_EQ(relocator.hypothesis_count(), hypotheses);
  EXPECT_EQ(relocator.stats().pairs_scored, pairs);
  const std::optional<RelocatorEstimate> next = relocator.Process(problem.local_maps[5]);
  ASSERT_TRUE(next.has_value());
  EXPECT_EQ(next->stamp.seq, problem.local_maps[5].stamp.seq);
  EXPECT_EQ(relocator.stats().viewpoints, 6u);
}

// ---------------------------------------------------------------------------------------------
// Time budget (no timing is asserted: only that scoring happens and the answer holds)

TEST(IncrementalRansac, ATimeBudgetStillScoresAndRelocates) {
  const Problem& problem = EasyProblem();
  for (const Scheme scheme : {config::Relocator::HYBRID, config::Relocator::DEPTH_FIRST}) {
    SCOPED_TRACE(SchemeName(scheme));
    config::Relocator options = Options(scheme);
    options.set_time_budget_ms(20.0);
    IncrementalRansac relocator(options, 1);
    const RunResult run = RunProblem(&relocator, problem);
    std::uint64_t traced = 0;
    for (std::size_t v = 0; v < run.estimates.size(); ++v) {
      EXPECT_EQ(run.estimates[v].pairs_scored, run.traces[v].size());
      traced += run.traces[v].size();
    }
    EXPECT_GT(relocator.stats().pairs_scored, 0u);
    EXPECT_EQ(relocator.stats().pairs_scored, traced);
    ExpectRecovers(run.estimates.back(), problem);
  }
}

// ---------------------------------------------------------------------------------------------
// End to end: simulator -> detector -> SEIF -> relocator, in process

TEST(IncrementalRansacPipeline, HybridRelocatesOnTheSmallScenarioAtChangeRatio03) {
  // SmallScenario's path runs from y = -20 to 20 m across the mapped area (|y| <= 10 m): the
  // robot is inside it for half of its 80 viewpoints and sees mapped landmarks at all of them,
  // enough as it is (no adjusted copy needed).
  config::Scenario scenario = testing::SmallScenario();
  scenario.mutable_change()->set_ratio(0.3);
  pipeline::InProcessPipeline pipeline(
      scenario, {pipeline::SchemeOptions(scenario, config::Relocator::HYBRID)});
  ASSERT_GT(pipeline.viewpoint_count(), 40u);
  pipeline::ViewpointResult last;
  while (!pipeline.done()) last = pipeline.Next();
  ASSERT_EQ(last.estimates.size(), 1u);
  const RelocatorEstimate& e = last.estimates[0];
  ASSERT_TRUE(e.valid);
  EXPECT_LT((e.robot_in_global.translation() - last.true_robot_in_world.translation()).norm(), 2.0)
      << ToString(e.state) << " best " << e.best_inliers << "/" << e.best_scorings;
}
}  // namespace
}  // namespace reloc::relocator
