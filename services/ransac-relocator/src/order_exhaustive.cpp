// Exhaustive (the offline RANSAC reference): every hypothesis against every feature that arrived
// since it was last brought up to date, no budget. After each viewpoint every (hypothesis,
// feature) pair so far has been scored once.
#include "reloc/relocator/incremental_ransac.h"
#include "reloc/relocator/order_rule.h"

namespace reloc::relocator {
namespace {

class ExhaustiveRule final : public OrderRule {
 public:
  std::unique_ptr<OrderRule> Clone() const override {
    return std::make_unique<ExhaustiveRule>(*this);
  }
  void Score(ScoringContext& context, Estimate* /*out*/, std::uint64_t* scored) override {
    for (std::uint32_t h = 0; h < context.hypothesis_count(); ++h) {
      std::uint32_t& walk = context.walk(h);
      while (walk < context.arrived_count()) {
        if (context.TryPair(h, context.arrived(walk++), -1)) ++*scored;
      }
    }
  }
};

}  // namespace

std::unique_ptr<OrderRule> MakeExhaustiveRule() { return std::make_unique<ExhaustiveRule>(); }

}  // namespace reloc::relocator
