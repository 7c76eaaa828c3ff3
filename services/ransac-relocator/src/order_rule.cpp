#include "reloc/relocator/order_rule.h"

namespace reloc::relocator {

std::unique_ptr<OrderRule> MakeOrderRule(config::Relocator::Scheme scheme) {
  switch (scheme) {
    case config::Relocator::HYBRID:
      return MakeHybridRule();
    case config::Relocator::DEPTH_FIRST:
      return MakeDepthFirstRule();
    case config::Relocator::BREADTH_FIRST:
      return MakeBreadthFirstRule();
    case config::Relocator::EXHAUSTIVE:
      return MakeExhaustiveRule();
  }
  return MakeHybridRule();  // unreachable: the scenario's validation knows every scheme
}

void RepeatPasses(ScoringContext& context,
                  std::uint64_t* scored,
                  const std::function<void()>& pass) {
  do {
    const std::uint64_t before = *scored;
    pass();
    if (*scored == before) break;
  } while (context.has_deadline() && !context.DeadlinePassed());
}

}  // namespace reloc::relocator
