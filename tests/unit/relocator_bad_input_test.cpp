// The relocator on bad input: no map, an unusable map, map and local-map changes, too few or
// non-finite features, vanished features, repeated or older viewpoints. Pure core code.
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

#include "reloc/relocator/incremental_ransac.h"
#include "relocator_test_support.h"

namespace reloc::relocator {
namespace {

// Behaviour every order rule shares, once per rule.
class EveryOrderRuleBadInput : public ::testing::TestWithParam<Scheme> {};
INSTANTIATE_TEST_SUITE_P(OrderRules,
                         EveryOrderRuleBadInput,
                         ::testing::ValuesIn(kSchemes),
                         RuleName);

// ---------------------------------------------------------------------------------------------
// Bad input

TEST(IncrementalRansacBadInput, WaitsForTheMapThenProceeds) {
  const Problem& problem = EasyProblem();
  IncrementalRansac relocator(Options(config::Relocator::HYBRID), 1);
  EXPECT_FALSE(relocator.has_map());
  std::size_t v = 0;
  for (; v < 5; ++v) {
    const std::optional<Estimate> e = relocator.Process(problem.local_maps[v]);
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
  std::optional<Estimate> e;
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
  const std::optional<Estimate> e = relocator.Process(EasyProblem().local_maps[0]);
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
  std::optional<Estimate> e;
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
  std::optional<Estimate> e;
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
      const std::optional<Estimate> e = relocator.Process(local);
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

bool AllFinite(const Estimate& e) {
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

TEST_P(EveryOrderRuleBadInput, AVanishedFeatureIsCountedAndNeverScoredAgain) {
  const Scheme scheme = GetParam();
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
  const std::optional<Estimate> next = relocator.Process(problem.local_maps[5]);
  ASSERT_TRUE(next.has_value());
  EXPECT_EQ(next->stamp.seq, problem.local_maps[5].stamp.seq);
  EXPECT_EQ(relocator.stats().viewpoints, 6u);
}

}  // namespace
}  // namespace reloc::relocator
