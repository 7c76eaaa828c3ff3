// Depth-first (the paper's section III-D): one hypothesis with every feature before the next.
// S_h is drawn in random order; once every hypothesis has started, the first started one that
// has features left goes on (new features arrived for it).
#include <random>

#include "incremental_ransac_internal.h"
#include "reloc/relocator/incremental_ransac.h"
#include "reloc/relocator/order_rule.h"

namespace reloc::relocator {
namespace {

class DepthFirstRule final : public OrderRule {
 public:
  std::unique_ptr<OrderRule> Clone() const override {
    return std::make_unique<DepthFirstRule>(*this);
  }

  void Score(ScoringContext& context, RelocatorEstimate* /*out*/, std::uint64_t* scored) override {
    const std::uint64_t budget = context.options().pairs_per_viewpoint();
    RepeatPasses(context, scored, [&] { Pass(context, budget, scored); });
  }

  void HypothesisAdded(std::uint32_t h) override { unstarted_.push_back(h); }

  void Restart() override {
    unstarted_.clear();
    current_ = -1;
    started_.clear();
    revisit_ = 0;
  }

 private:
  void Pass(ScoringContext& context, std::uint64_t budget, std::uint64_t* scored) {
    std::uint64_t tries = 0;
    std::uint64_t done = 0;
    const std::uint64_t max_tries = internal::kTriesPerPair * budget;
    while (done < budget && tries < max_tries) {
      if (context.has_deadline() && (tries & 31) == 0 && context.DeadlinePassed()) break;
      if (current_ < 0 ||
          context.walk(static_cast<std::uint32_t>(current_)) >= context.arrived_count()) {
        current_ = -1;
        if (!unstarted_.empty()) {
          // S_h in random order: a uniform unstarted hypothesis.
          std::uniform_int_distribution<std::size_t> pick(0, unstarted_.size() - 1);
          const std::size_t at = pick(context.rng());
          current_ = unstarted_[at];
          unstarted_[at] = unstarted_.back();
          unstarted_.pop_back();
          started_.push_back(static_cast<std::uint32_t>(current_));
        } else {
          // Every hypothesis started: the first started one that has features left.
          for (std::size_t k = 0; k < started_.size() && current_ < 0; ++k) {
            const std::uint32_t h = started_[(revisit_ + k) % started_.size()];
            if (context.walk(h) < context.arrived_count()) {
              current_ = h;
              revisit_ = (revisit_ + k) % started_.size();
            }
          }
          if (current_ < 0) break;  // every pair has been scored
        }
      }
      const auto h = static_cast<std::uint32_t>(current_);
      const std::uint32_t slot = context.arrived(context.walk(h)++);
      ++tries;
      if (context.TryPair(h, slot, -1)) ++done;
    }
    *scored += done;
    if (done < budget && tries >= max_tries) context.CountUnscorableDraw();
  }

  std::vector<std::uint32_t> unstarted_;  // S_h
  std::int64_t current_ = -1;
  std::vector<std::uint32_t> started_;  // for revisits
  std::size_t revisit_ = 0;
};

}  // namespace

std::unique_ptr<OrderRule> MakeDepthFirstRule() { return std::make_unique<DepthFirstRule>(); }

}  // namespace reloc::relocator
