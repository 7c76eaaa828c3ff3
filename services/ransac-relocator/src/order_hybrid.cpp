// Hybrid (the paper's section III-D, Fig. 6): the hypotheses in preference groups; group i gets
// n'(i) of the N_p draws (PlanGroupDraws: more per hypothesis for better groups), each draw a
// uniform hypothesis of its group and that hypothesis' next feature (the feature choice). A
// hypothesis with no informative feature left leaves its group's list for the viewpoint, and a
// draw whose group is empty goes to the nearest group that still has one (higher first), so that
// N_p pairs are scored whenever that many informative pairs exist.
#include <algorithm>
#include <random>

#include "reloc/relocator/incremental_ransac.h"
#include "reloc/relocator/order_rule.h"

namespace reloc::relocator {
namespace {

class HybridRule final : public OrderRule {
 public:
  std::unique_ptr<OrderRule> Clone() const override { return std::make_unique<HybridRule>(*this); }

  void Score(ScoringContext& context, Estimate* out, std::uint64_t* scored) override {
    const auto& groups = context.groups();
    const std::size_t g = groups.size();
    std::vector<std::uint32_t> sizes(g);
    for (std::size_t i = 0; i < g; ++i) sizes[i] = static_cast<std::uint32_t>(groups[i].size());
    const config::Relocator& options = context.options();
    const std::vector<std::uint32_t> draws =
        PlanGroupDraws(sizes, options.preemption_exponent(), options.pairs_per_viewpoint());
    out->group_sizes = sizes;
    out->group_draws = draws;
    if (context.hypothesis_count() == 0) return;
    std::vector<std::int32_t> plan;
    for (std::size_t i = 0; i < g; ++i)
      plan.insert(plan.end(), draws[i], static_cast<std::int32_t>(i));
    // The hypotheses a draw may still pick.
    std::vector<std::vector<std::uint32_t>> drawable = groups;
    auto pick_group = [&](std::int32_t wanted) -> std::int32_t {
      const auto n = static_cast<std::int32_t>(g);
      for (std::int32_t d = 0; d < n; ++d) {
        if (wanted + d < n && !drawable[wanted + d].empty()) return wanted + d;
        if (wanted - d >= 0 && !drawable[wanted - d].empty()) return wanted - d;
      }
      return -1;
    };
    RandomStream& rng = context.rng();
    bool round_scored = true;
    while (round_scored) {
      round_scored = false;
      std::shuffle(plan.begin(), plan.end(), rng);
      for (std::size_t k = 0; k < plan.size(); ++k) {
        if (context.has_deadline() && (k & 31) == 0 && context.DeadlinePassed()) return;
        bool done = false;
        while (!done) {
          const std::int32_t group = pick_group(plan[k]);
          if (group < 0) break;  // no informative pair left anywhere
          auto& members = drawable[group];
          std::uniform_int_distribution<std::size_t> pick(0, members.size() - 1);
          const std::size_t at = pick(rng);
          const std::uint32_t h = members[at];
          const int slot = context.NextFeature(h);
          if (slot < 0) {
            members[at] = members.back();
            members.pop_back();
            continue;
          }
          // The trace keeps the planned group: the draws per group are the plan's n'(i).
          if (context.TryPair(h, static_cast<std::uint32_t>(slot), plan[k])) {
            ++*scored;
            if (group != plan[k]) ++out->moved_draws;
            done = true;
          }
        }
        if (!done) {
          context.CountUnscorableDraw();
          break;  // nothing left to draw from at this viewpoint
        }
        round_scored = true;
      }
      // Another round only under a time budget.
      if (!context.has_deadline() || context.DeadlinePassed()) return;
    }
  }
};

}  // namespace

std::unique_ptr<OrderRule> MakeHybridRule() { return std::make_unique<HybridRule>(); }

}  // namespace reloc::relocator
