// The relocator's order rules against what incremental_ransac.h promises, through its trace of
// scored pairs. Pure core code: no DDS, no network.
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
#include "reloc/relocator/incremental_ransac.h"
#include "relocator_test_support.h"

namespace reloc::relocator {
namespace {

// Behaviour every order rule shares, once per rule.
class EveryOrderRuleTrace : public ::testing::TestWithParam<Scheme> {};
INSTANTIATE_TEST_SUITE_P(OrderRules, EveryOrderRuleTrace, ::testing::ValuesIn(kSchemes), RuleName);

// ---------------------------------------------------------------------------------------------
// Order rules, through the trace

TEST_P(EveryOrderRuleTrace, EveryTracedPairIsInformativeCorrectAndScoredOnce) {
  const Scheme scheme = GetParam();
  const Problem& problem = EasyProblem();
  const PointIndex2d landmarks(problem.map.landmarks);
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
      const Eigen::Vector2d mapped = view.global_from_local * problem.position.at(pair.feature_id);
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
    const Estimate& e = run.estimates[v];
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
  EXPECT_TRUE(std::any_of(run.estimates.begin(), run.estimates.end(), [](const Estimate& e) {
    return e.group_sizes.back() > 0;
  }));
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

}  // namespace
}  // namespace reloc::relocator
