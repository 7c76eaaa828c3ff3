// The order-rule interface (order_rule.h) from outside the relocator: a rule of one's own
// plugged into IncrementalRansac. Pure core code: no DDS, no network.
#include <gtest/gtest.h>

#include <cstdint>
#include <memory>

#include "reloc/relocator/incremental_ransac.h"
#include "reloc/relocator/order_rule.h"
#include "relocator_test_support.h"

namespace reloc::relocator {
namespace {

// A rule of one's own behind the OrderRule interface: only the oldest hypothesis, walked
// through the arrivals, at most the budget per viewpoint.
class OldestHypothesisOnly final : public OrderRule {
 public:
  std::unique_ptr<OrderRule> Clone() const override {
    return std::make_unique<OldestHypothesisOnly>(*this);
  }
  void Score(ScoringContext& context, Estimate*, std::uint64_t* scored) override {
    if (context.hypothesis_count() == 0) return;
    std::uint32_t& walk = context.walk(0);
    std::uint64_t done = 0;
    while (done < context.options().pairs_per_viewpoint() && walk < context.arrived_count()) {
      if (context.TryPair(0, context.arrived(walk++), -1)) ++done;
    }
    *scored += done;
  }
};

TEST(IncrementalRansacOrder, ARuleOfOnesOwnSpendsTheBudgetAndCopiesWithTheRelocator) {
  const Problem& problem = EasyProblem();
  config::Relocator options = Options(config::Relocator::DEPTH_FIRST);
  options.set_pairs_per_viewpoint(7);
  IncrementalRansac relocator(options, 1, std::make_unique<OldestHypothesisOnly>());
  const RunResult run = RunProblem(&relocator, problem);
  std::uint64_t total = 0;
  for (std::size_t v = 0; v < run.traces.size(); ++v) {
    EXPECT_LE(run.estimates[v].pairs_scored, 7u) << "viewpoint " << v;
    for (const ScoredPair& pair : run.traces[v]) EXPECT_EQ(pair.hypothesis, 0u);
    total += run.traces[v].size();
  }
  EXPECT_GT(total, 0u);
  EXPECT_GT(relocator.hypothesis_count(), 1u);
  EXPECT_EQ(relocator.hypothesis(0).scorings, total);
  for (std::size_t h = 1; h < relocator.hypothesis_count(); ++h) {
    EXPECT_EQ(relocator.hypothesis(h).scorings, 0u) << h;
  }
  // A copy carries its own copy of the rule: both go on alike from here.
  IncrementalRansac copy = relocator;
  LocalMap again = problem.local_maps.back();
  again.stamp.seq += 1;
  const auto a = relocator.Process(again);
  const auto b = copy.Process(again);
  ASSERT_TRUE(a && b);
  EXPECT_EQ(a->pairs_scored, b->pairs_scored);
  EXPECT_EQ(relocator.hypothesis(0).scorings, copy.hypothesis(0).scorings);
}

}  // namespace
}  // namespace reloc::relocator
