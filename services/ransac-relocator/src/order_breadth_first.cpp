// Breadth-first (the paper's section III-D): every hypothesis with one feature before the next.
// S_o is drawn in random order (features still in the local map); once every feature has
// started, the first started one with hypotheses left goes on (new hypotheses were made).
#include <random>

#include "incremental_ransac_internal.h"
#include "reloc/relocator/incremental_ransac.h"
#include "reloc/relocator/order_rule.h"

namespace reloc::relocator {
namespace {

class BreadthFirstRule final : public OrderRule {
 public:
  std::unique_ptr<OrderRule> Clone() const override {
    return std::make_unique<BreadthFirstRule>(*this);
  }

  void Score(ScoringContext& context, RelocatorEstimate* /*out*/, std::uint64_t* scored) override {
    const std::uint64_t budget = context.options().pairs_per_viewpoint();
    RepeatPasses(context, scored, [&] { Pass(context, budget, scored); });
  }

  void FeatureArrived(std::uint32_t slot) override { unstarted_.push_back(slot); }

  void Restart() override {
    unstarted_.clear();
    started_.clear();
    current_ = -1;
    revisit_ = 0;
  }

 private:
  void Pass(ScoringContext& context, std::uint64_t budget, std::uint64_t* scored) {
    std::uint64_t tries = 0;
    std::uint64_t done = 0;
    const std::uint64_t max_tries = internal::kTriesPerPair * budget;
    const std::uint32_t hypotheses = context.hypothesis_count();
    while (done < budget && tries < max_tries) {
      if (context.has_deadline() && (tries & 31) == 0 && context.DeadlinePassed()) break;
      if (current_ < 0 ||
          context.next_hypothesis(static_cast<std::uint32_t>(current_)) >= hypotheses ||
          !context.active(static_cast<std::uint32_t>(current_))) {
        current_ = -1;
        while (!unstarted_.empty() && current_ < 0) {
          // S_o in random order: a uniform unstarted feature that is still in the map.
          std::uniform_int_distribution<std::size_t> pick(0, unstarted_.size() - 1);
          const std::size_t at = pick(context.rng());
          const std::uint32_t slot = unstarted_[at];
          unstarted_[at] = unstarted_.back();
          unstarted_.pop_back();
          started_.push_back(slot);
          if (context.active(slot)) current_ = slot;
        }
        if (current_ < 0) {
          for (std::size_t k = 0; k < started_.size() && current_ < 0; ++k) {
            const std::uint32_t slot = started_[(revisit_ + k) % started_.size()];
            if (context.active(slot) && context.next_hypothesis(slot) < hypotheses) {
              current_ = slot;
              revisit_ = (revisit_ + k) % started_.size();
            }
          }
          if (current_ < 0) break;
        }
      }
      const auto slot = static_cast<std::uint32_t>(current_);
      std::uint32_t& next = context.next_hypothesis(slot);
      // A newly started feature may have no hypothesis to meet yet (none made so far).
      if (next >= hypotheses) break;
      const std::uint32_t h = next++;
      ++tries;
      if (context.TryPair(h, slot, -1)) ++done;
    }
    *scored += done;
    if (done < budget && tries >= max_tries) context.CountUnscorableDraw();
  }

  std::vector<std::uint32_t> unstarted_;  // S_o
  std::int64_t current_ = -1;
  std::vector<std::uint32_t> started_;  // for revisits
  std::size_t revisit_ = 0;
};

}  // namespace

std::unique_ptr<OrderRule> MakeBreadthFirstRule() { return std::make_unique<BreadthFirstRule>(); }

}  // namespace reloc::relocator
