// Incremental RANSAC (services/ransac-relocator) on synthetic matching problems whose psi is
// known: recovery, following a revised local map, regeneration, pre-verification, finalists,
// determinism, a time budget, and one end-to-end run in process. Pure core code: no DDS.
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
class EveryOrderRule : public ::testing::TestWithParam<Scheme> {};
INSTANTIATE_TEST_SUITE_P(OrderRules, EveryOrderRule, ::testing::ValuesIn(kSchemes), RuleName);

// ---------------------------------------------------------------------------------------------
// IncrementalRansac on synthetic problems with a known psi

TEST_P(EveryOrderRule, RecoversPsiOnAnEasyProblem) {
  const Scheme scheme = GetParam();
  const Problem& problem = EasyProblem();  // 10 % outlier features, 5 % moved landmarks
  ASSERT_GT(problem.map.landmarks.size(), 900u);
  IncrementalRansac relocator(Options(scheme), 1);
  const RunResult run = RunProblem(&relocator, problem);
  const Estimate& last = run.estimates.back();
  ExpectRecovers(last, problem);
  EXPECT_GT(last.best_inliers, 10u);
  EXPECT_EQ(last.features, problem.position.size());
  EXPECT_EQ(last.hypotheses, relocator.hypothesis_count());
  // The best hypothesis is a true one: its own psi is close too.
  const Pose2 raw_robot = last.raw_global_from_local * problem.local_maps.back().robot_in_local;
  EXPECT_LT((raw_robot.translation() - problem.robot_in_global.back().translation()).norm(), 0.5);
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
    for (const Estimate& e : run.estimates) {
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
    const Estimate& last = run.estimates.back();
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
    const Estimate& last = run.estimates.back();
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
    const auto right = [&](const Estimate& e) { return RobotError(e, problem) < 0.3; };
    const config::Relocator plain = Options(config::Relocator::HYBRID);
    const Estimate before = RunProblem(plain, problem).estimates.back();
    EXPECT_EQ(before.final_inliers, 0u);
    config::Relocator options = plain;
    options.set_final_candidates(16);
    options.set_final_radius_m(0.1);
    IncrementalRansac relocator(options, 1);
    const Estimate after = RunProblem(&relocator, problem).estimates.back();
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
// Determinism

void ExpectSameEstimate(const Estimate& a, const Estimate& b) {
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

TEST_P(EveryOrderRule, TheSameSeedGivesTheSameEstimatesAndAnotherSeedDiffers) {
  const Scheme scheme = GetParam();
  const Problem& problem = EasyProblem();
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
  const Estimate& e = last.estimates[0];
  ASSERT_TRUE(e.valid);
  EXPECT_LT((e.robot_in_global.translation() - last.true_robot_in_world.translation()).norm(), 2.0)
      << ToString(e.state) << " best " << e.best_inliers << "/" << e.best_scorings;
}

}  // namespace
}  // namespace reloc::relocator
