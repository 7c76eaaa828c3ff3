#pragma once
// What the depth-first and breadth-first order rules share (private to the relocator's sources):
// a set walked in random order with revisits, and the budgeted passes that spend N_p on it.

#include <cstdint>
#include <random>
#include <vector>

#include "incremental_ransac_internal.h"
#include "reloc/relocator/order_rule.h"

namespace reloc::relocator::internal {

// S_h (depth-first) or S_o (breadth-first) in random order: the current element while it has
// work left; else a uniform unstarted one (each one drawn is started, the first eligible one is
// taken); else, round robin from the last one revisited, the first started one with work left
// (what arrived since it was started).
class RandomOrderWalk {
 public:
  void Add(std::uint32_t x) { unstarted_.push_back(x); }
  void Clear() {
    unstarted_.clear();
    current_ = -1;
    started_.clear();
    revisit_ = 0;
  }
  // The element to go on with, or -1 when none has work left.
  template <class Eligible, class HasWork>
  std::int64_t Next(RandomStream& rng, Eligible eligible, HasWork has_work) {
    if (current_ >= 0 && has_work(static_cast<std::uint32_t>(current_))) return current_;
    current_ = -1;
    while (!unstarted_.empty() && current_ < 0) {
      std::uniform_int_distribution<std::size_t> pick(0, unstarted_.size() - 1);
      const std::size_t at = pick(rng);
      const std::uint32_t x = unstarted_[at];
      unstarted_[at] = unstarted_.back();
      unstarted_.pop_back();
      started_.push_back(x);
      if (eligible(x)) current_ = x;
    }
    for (std::size_t k = 0; k < started_.size() && current_ < 0; ++k) {
      const std::uint32_t x = started_[(revisit_ + k) % started_.size()];
      if (has_work(x)) {
        current_ = x;
        revisit_ = (revisit_ + k) % started_.size();
      }
    }
    return current_;
  }

 private:
  std::vector<std::uint32_t> unstarted_;
  std::int64_t current_ = -1;
  std::vector<std::uint32_t> started_;  // for revisits
  std::size_t revisit_ = 0;
};

// Passes of at most N_p scored pairs (and kTriesPerPair tries per pair of it): `next(&h, &slot)`
// names the pair to try, false when none is left. Under a time budget passes repeat until the
// deadline or until a pass scores nothing.
template <class NextPair>
void ScoreInPasses(ScoringContext& context, std::uint64_t* scored, NextPair next) {
  const std::uint64_t budget = context.options().pairs_per_viewpoint();
  const std::uint64_t max_tries = kTriesPerPair * budget;
  std::uint64_t pass_scored = 0;
  do {
    std::uint64_t tries = 0;
    pass_scored = 0;
    while (pass_scored < budget && tries < max_tries) {
      if (context.has_deadline() && (tries & 31) == 0 && context.DeadlinePassed()) break;
      std::uint32_t h = 0, slot = 0;
      if (!next(&h, &slot)) break;
      ++tries;
      if (context.TryPair(h, slot, -1)) ++pass_scored;
    }
    *scored += pass_scored;
    if (pass_scored < budget && tries >= max_tries) context.CountUnscorableDraw();
  } while (pass_scored > 0 && context.has_deadline() && !context.DeadlinePassed());
}

}  // namespace reloc::relocator::internal
