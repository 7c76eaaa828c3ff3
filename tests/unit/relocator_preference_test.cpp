// The relocator's preference: the hybrid's group draws (the paper's plan), the Wilson bound, the
// chance surprise. Pure core code: no DDS, no network.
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

}  // namespace
}  // namespace reloc::relocator
