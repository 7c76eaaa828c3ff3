// Breadth-first (the paper's section III-D): every hypothesis with one feature before the next.
// S_o is drawn in random order (features still in the local map); once every feature has
// started, the first started one with hypotheses left goes on (new hypotheses were made).
#include "order_walk.h"
#include "reloc/relocator/incremental_ransac.h"
#include "reloc/relocator/order_rule.h"

namespace reloc::relocator {
namespace {

class BreadthFirstRule final : public OrderRule {
 public:
  std::unique_ptr<OrderRule> Clone() const override {
    return std::make_unique<BreadthFirstRule>(*this);
  }

  void Score(ScoringContext& context, Estimate* /*out*/, std::uint64_t* scored) override {
    const std::uint32_t hypotheses = context.hypothesis_count();
    const auto in_map = [&](std::uint32_t slot) { return context.active(slot); };
    const auto has_hypotheses = [&](std::uint32_t slot) {
      return context.active(slot) && context.next_hypothesis(slot) < hypotheses;
    };
    internal::ScoreInPasses(context, scored, [&](std::uint32_t* h, std::uint32_t* slot) {
      const std::int64_t current = features_.Next(context.rng(), in_map, has_hypotheses);
      if (current < 0) return false;
      *slot = static_cast<std::uint32_t>(current);
      std::uint32_t& next = context.next_hypothesis(*slot);
      // A newly started feature may have no hypothesis to meet yet (none made so far).
      if (next >= hypotheses) return false;
      *h = next++;
      return true;
    });
  }

  void FeatureArrived(std::uint32_t slot) override { features_.Add(slot); }
  void Restart() override { features_.Clear(); }

 private:
  internal::RandomOrderWalk features_;  // S_o
};

}  // namespace

std::unique_ptr<OrderRule> MakeBreadthFirstRule() { return std::make_unique<BreadthFirstRule>(); }

}  // namespace reloc::relocator
