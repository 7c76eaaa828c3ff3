#pragma once
// What the relocator's unit tests share: synthetic matching problems whose psi is known, a run
// of a relocator over one with its trace, and what such a run could have scored (the oracle
// the order rules are checked against). Pure core code: no DDS, no network.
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

#include "reloc/pipeline/pipeline.h"
#include "reloc/relocator/incremental_ransac.h"
#include "reloc/testing/test_support.h"

namespace reloc::relocator {

using Scheme = config::Relocator::Scheme;

inline config::Relocator Options(Scheme scheme) {
  static const config::Scenario scenario = testing::PaperScenario();
  return pipeline::SchemeOptions(scenario, scheme);
}

// ---------------------------------------------------------------------------------------------
// Synthetic matching problems with a known psi (global_from_local).

inline constexpr double kDensity = 0.125;  // landmarks per m^2, the paper's
inline constexpr double kRangeM = 10.0;  // a feature is observed within this distance of the robot
inline constexpr double kNoiseM = 0.02;  // feature position noise per axis
inline const Box2 kWorld{-100.0, -60.0, 100.0, 60.0};
inline const Box2 kMappedArea{-100.0, -20.0, 100.0, 20.0};  // 200 m x 40 m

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

inline Problem MakeProblem(const ProblemSpec& spec) {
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

inline const Problem& EasyProblem() {
  static const Problem problem = MakeProblem(ProblemSpec{});
  return problem;
}

// One run of a relocator over a problem: the estimate and the trace of every viewpoint.
struct RunResult {
  std::vector<Estimate> estimates;
  std::vector<std::vector<ScoredPair>> traces;
  std::vector<RelocatorStats> stats;
};

inline RunResult RunProblem(IncrementalRansac* relocator, const Problem& problem) {
  RunResult run;
  std::string why;
  if (!relocator->has_map()) {
    EXPECT_TRUE(relocator->SetGlobalMap(problem.map, &why)) << why;
  }
  for (const LocalMap& local : problem.local_maps) {
    run.traces.emplace_back();
    relocator->set_trace(&run.traces.back());
    const std::optional<Estimate> estimate = relocator->Process(local);
    relocator->set_trace(nullptr);
    EXPECT_TRUE(estimate.has_value()) << "viewpoint " << local.stamp.seq;
    run.estimates.push_back(estimate.value_or(Estimate{}));
    run.stats.push_back(relocator->stats());
  }
  return run;
}

inline RunResult RunProblem(const config::Relocator& options,
                            const Problem& problem,
                            std::uint64_t seed = 1) {
  IncrementalRansac relocator(options, seed);
  return RunProblem(&relocator, problem);
}

inline std::uint64_t PairKey(std::uint32_t hypothesis, std::uint32_t feature_id) {
  return (static_cast<std::uint64_t>(hypothesis) << 32) | feature_id;
}

// The header's informative pair, seen from outside: the feature is not one of h's three
// generating features, and h maps it into the mapped area.
inline bool Informative(const IncrementalRansac& relocator,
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

inline Oracle MakeOracle(const IncrementalRansac& relocator,
                         const RunResult& run,
                         const Problem& p) {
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

inline std::vector<TracedPair> Flatten(const RunResult& run) {
  std::vector<TracedPair> all;
  for (std::size_t v = 0; v < run.traces.size(); ++v) {
    for (const ScoredPair& pair : run.traces[v]) all.push_back({pair, v});
  }
  return all;
}

// The estimate's distance from the robot's true position at the problem's last viewpoint
// (infinite without an estimate).
inline double RobotError(const Estimate& estimate, const Problem& problem) {
  if (!estimate.valid) return std::numeric_limits<double>::infinity();
  return (estimate.robot_in_global.translation() - problem.robot_in_global.back().translation())
      .norm();
}

inline void ExpectRecovers(const Estimate& estimate, const Problem& problem) {
  ASSERT_TRUE(estimate.valid);
  const Pose2& truth = problem.robot_in_global.back();
  EXPECT_LT((estimate.robot_in_global.translation() - truth.translation()).norm(), 0.3);
  EXPECT_LT(std::abs(NormalizeAngle(estimate.robot_in_global.theta() - truth.theta())), 0.01);
  EXPECT_LT(std::abs(NormalizeAngle(estimate.global_from_local.theta() -
                                    problem.global_from_local.theta())),
            0.01);
}

inline constexpr Scheme kSchemes[] = {config::Relocator::HYBRID,
                                      config::Relocator::DEPTH_FIRST,
                                      config::Relocator::BREADTH_FIRST,
                                      config::Relocator::EXHAUSTIVE};

// A gtest parameter name for an order rule ("depth-first" -> "depth_first").
inline std::string RuleName(const ::testing::TestParamInfo<Scheme>& info) {
  std::string name = SchemeName(info.param);
  std::replace(name.begin(), name.end(), '-', '_');
  return name;
}

inline std::uint64_t Sum(const std::vector<std::uint32_t>& v) {
  std::uint64_t s = 0;
  for (const auto x : v) s += x;
  return s;
}

}  // namespace reloc::relocator
