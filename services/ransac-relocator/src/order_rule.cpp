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

}  // namespace reloc::relocator
