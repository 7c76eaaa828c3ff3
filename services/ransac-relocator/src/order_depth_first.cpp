// Depth-first (the paper's section III-D): one hypothesis with every feature before the next.
// S_h is drawn in random order; once every hypothesis has started, the first started one that
// has features left goes on (new features arrived for it).
#include "order_walk.h"
#include "reloc/relocator/incremental_ransac.h"
#include "reloc/relocator/order_rule.h"

namespace reloc::relocator {
namespace {

class DepthFirstRule final : public OrderRule {
 public:
  std::unique_ptr<OrderRule> Clone() const override {
    return std::make_unique<DepthFirstRule>(*this);
  }

  void Score(ScoringContext& context, Estimate* /*out*/, std::uint64_t* scored) override {
    const auto has_features = [&](std::uint32_t h) {
      return context.walk(h) < context.arrived_count();
    };
    internal::ScoreInPasses(context, scored, [&](std::uint32_t* h, std::uint32_t* slot) {
      const std::int64_t current = hypotheses_.Next(
          context.rng(), [](std::uint32_t) { return true; }, has_features);
      if (current < 0) return false;  // every pair has been scored
      *h = static_cast<std::uint32_t>(current);
      *slot = context.arrived(context.walk(*h)++);
      return true;
    });
  }

  void HypothesisAdded(std::uint32_t h) override { hypotheses_.Add(h); }
  void Restart() override { hypotheses_.Clear(); }

 private:
  internal::RandomOrderWalk hypotheses_;  // S_h
};

}  // namespace

std::unique_ptr<OrderRule> MakeDepthFirstRule() { return std::make_unique<DepthFirstRule>(); }

}  // namespace reloc::relocator
