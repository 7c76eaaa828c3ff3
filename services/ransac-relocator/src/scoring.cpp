// Incremental RANSAC, scoring: the order rules (hybrid, depth-first, breadth-first, exhaustive)
// spend the N_p budget on informative feature-hypothesis pairs.
#include <algorithm>
#include <cmath>
#include <limits>

#include "incremental_ransac_internal.h"
#include "reloc/relocator/incremental_ransac.h"
#include "reloc/relocator/rigid_fit.h"

namespace reloc::relocator {
using internal::Clock;
using internal::kTriesPerPair;
using internal::PairKey;

bool IncrementalRansac::Informative(const Hypothesis& h,
                                    std::uint32_t slot,
                                    double* gx,
                                    double* gy) const {
  const Feature& f = features_[slot];
  if (!f.active) return false;
  *gx = h.c * f.x - h.s * f.y + h.x;
  *gy = h.s * f.x + h.c * f.y + h.y;
  // The paper's literal scoring: every pair counts, outside the mapped area and h's own too.
  if (options_.literal_scoring()) return true;
  if (slot == h.generators[0] || slot == h.generators[1] || slot == h.generators[2]) return false;
  // The features its pre-verification used: evidence already spent on its admission.
  for (std::uint32_t k = 0; k < h.verified_count; ++k) {
    if (verified_pool_[h.verified_begin + k] == slot) return false;
  }
  return index_->map.mapped_area.Contains(Eigen::Vector2d(*gx, *gy));
}

bool IncrementalRansac::TryPair(std::uint32_t h_index, std::uint32_t slot, std::int32_t group) {
  Hypothesis& h = hyps_[h_index];
  Follow(h);
  double gx, gy;
  if (!Informative(h, slot, &gx, &gy)) return false;
  const bool inlier = index_->grid.AnyWithin(gx, gy);
  ++h.scorings;
  if (inlier) ++h.inliers;
  Touch(h_index);
  ++stats_.pairs_scored;
  if (trace_ != nullptr) trace_->push_back({h_index, features_[slot].id, inlier, group});
  return true;
}

void IncrementalRansac::Touch(std::uint32_t h) {
  if (is_touched_[h]) return;
  is_touched_[h] = true;
  touched_.push_back(h);
}

bool IncrementalRansac::DeadlinePassed() const {
  return has_deadline_ && Clock::now() >= deadline_;
}

void IncrementalRansac::Score(RelocatorEstimate* out) {
  scored_now_.clear();  // the paper's memory of scored pairs lasts one viewpoint
  std::uint64_t scored = 0;
  const std::uint64_t budget = options_.pairs_per_viewpoint();
  // One pass scores at most the budget; with a time budget, passes repeat until the deadline or
  // until a pass scores nothing.
  const auto passes = [&](auto pass) {
    do {
      const std::uint64_t before = scored;
      pass();
      if (scored == before) break;
    } while (has_deadline_ && !DeadlinePassed());
  };
  switch (options_.scheme()) {
    case config::Relocator::HYBRID:
      ScoreHybrid(out, &scored);
      break;
    case config::Relocator::DEPTH_FIRST:
      passes([&] { ScoreDepthFirst(budget, &scored); });
      break;
    case config::Relocator::BREADTH_FIRST:
      passes([&] { ScoreBreadthFirst(budget, &scored); });
      break;
    case config::Relocator::EXHAUSTIVE:
      ScoreExhaustive(&scored);
      break;
  }
  out->pairs_scored = scored;
  Regroup();
}

int IncrementalRansac::NextCursorFeature(Hypothesis& h, std::uint32_t h_index) {
  Follow(h);
  const auto n = static_cast<std::uint32_t>(arrival_.size());
  while (h.forward < n || h.back < h.start) {
    const std::uint32_t slot = h.forward < n ? arrival_[h.forward++] : arrival_[h.back++];
    double gx, gy;
    if (!Informative(h, slot, &gx, &gy)) continue;  // never informative for h: passed for good
    // Only NEAREST_TO_SAMPLE can have scored this pair already (the walk never repeats).
    if (nearest_choice_ && scored_now_.count(PairKey(h_index, slot)) > 0) continue;
    return static_cast<int>(slot);
  }
  return -1;  // every arrived feature examined: nothing until new ones arrive
}

int IncrementalRansac::NearestToSample(std::uint32_t h_index) {
  Hypothesis& h = hyps_[h_index];
  Follow(h);
  const Box2& area = index_->map.mapped_area;
  std::uniform_real_distribution<double> ux(area.min_x_m, area.max_x_m);
  std::uniform_real_distribution<double> uy(area.min_y_m, area.max_y_m);
  const double lx = ux(rng_), ly = uy(rng_);
  // The sample in the local frame: R^T (l - t).
  const double dx = lx - h.x, dy = ly - h.y;
  const Eigen::Vector2d local(h.c * dx + h.s * dy, -h.s * dx + h.c * dy);
  std::vector<std::size_t> nearest;
  local_index_->KNearest(local, 8, &nearest);
  for (const std::size_t k : nearest) {
    const std::uint32_t slot = local_index_slots_[k];
    double gx, gy;
    if (!Informative(h, slot, &gx, &gy)) continue;
    if (scored_now_.count(PairKey(h_index, slot)) > 0) continue;
    return static_cast<int>(slot);
  }
  return -1;
}

void IncrementalRansac::ScoreHybrid(RelocatorEstimate* out, std::uint64_t* scored) {
  const std::size_t g = groups_.size();
  std::vector<std::uint32_t> sizes(g);
  for (std::size_t i = 0; i < g; ++i) sizes[i] = static_cast<std::uint32_t>(groups_[i].size());
  const std::vector<std::uint32_t> draws =
      PlanGroupDraws(sizes, options_.preemption_exponent(), options_.pairs_per_viewpoint());
  out->group_sizes = sizes;
  out->group_draws = draws;
  if (hyps_.empty()) return;
  std::vector<std::int32_t> plan;
  for (std::size_t i = 0; i < g; ++i)
    plan.insert(plan.end(), draws[i], static_cast<std::int32_t>(i));
  // The hypotheses a draw may still pick: a hypothesis that has no informative feature left
  // leaves its group's list for the rest of the viewpoint, so that draws are not wasted on it.
  std::vector<std::vector<std::uint32_t>> drawable = groups_;
  // A draw from group i whose list is empty goes to the nearest group that still has one
  // (higher first), so that N_p pairs are scored whenever that many informative pairs exist.
  auto pick_group = [&](std::int32_t wanted) -> std::int32_t {
    const auto n = static_cast<std::int32_t>(g);
    for (std::int32_t d = 0; d < n; ++d) {
      if (wanted + d < n && !drawable[wanted + d].empty()) return wanted + d;
      if (wanted - d >= 0 && !drawable[wanted - d].empty()) return wanted - d;
    }
    return -1;
  };
  bool round_scored = true;
  while (round_scored) {
    round_scored = false;
    std::shuffle(plan.begin(), plan.end(), rng_);
    for (std::size_t k = 0; k < plan.size(); ++k) {
      if (has_deadline_ && (k & 31) == 0 && DeadlinePassed()) return;
      bool done = false;
      while (!done) {
        const std::int32_t group = pick_group(plan[k]);
        if (group < 0) break;  // no informative pair left anywhere
        auto& members = drawable[group];
        std::uniform_int_distribution<std::size_t> pick(0, members.size() - 1);
        const std::size_t at = pick(rng_);
        const std::uint32_t h_index = members[at];
        int slot = -1;
        if (nearest_choice_) slot = NearestToSample(h_index);
        if (slot < 0) slot = NextCursorFeature(hyps_[h_index], h_index);
        if (slot < 0) {
          members[at] = members.back();
          members.pop_back();
          continue;
        }
        const auto s = static_cast<std::uint32_t>(slot);
        // The trace keeps the planned group: the draws per group are the plan's n'(i).
        if (TryPair(h_index, s, plan[k])) {
          if (nearest_choice_) scored_now_.insert(PairKey(h_index, s));
          ++*scored;
          if (group != plan[k]) ++out->moved_draws;
          done = true;
        }
      }
      if (!done) {
        ++stats_.unscorable_draws;
        break;  // nothing left to draw from at this viewpoint
      }
      round_scored = true;
    }
    if (!has_deadline_ || DeadlinePassed()) return;  // another round only under a time budget
  }
}

void IncrementalRansac::ScoreDepthFirst(std::uint64_t budget, std::uint64_t* scored) {
  std::uint64_t tries = 0;
  std::uint64_t done = 0;
  const std::uint64_t max_tries = kTriesPerPair * budget;
  while (done < budget && tries < max_tries) {
    if (has_deadline_ && (tries & 31) == 0 && DeadlinePassed()) break;
    if (current_h_ < 0 || hyps_[current_h_].forward >= arrival_.size()) {
      current_h_ = -1;
      if (!unstarted_h_.empty()) {
        // S_h in random order: a uniform unstarted hypothesis.
        std::uniform_int_distribution<std::size_t> pick(0, unstarted_h_.size() - 1);
        const std::size_t at = pick(rng_);
        current_h_ = unstarted_h_[at];
        unstarted_h_[at] = unstarted_h_.back();
        unstarted_h_.pop_back();
        started_h_.push_back(static_cast<std::uint32_t>(current_h_));
      } else {
        // Every hypothesis started: the first started one that has features left.
        for (std::size_t k = 0; k < started_h_.size() && current_h_ < 0; ++k) {
          const std::uint32_t h = started_h_[(revisit_h_ + k) % started_h_.size()];
          if (hyps_[h].forward < arrival_.size()) {
            current_h_ = h;
            revisit_h_ = (revisit_h_ + k) % started_h_.size();
          }
        }
        if (current_h_ < 0) break;  // every pair has been scored
      }
    }
    Hypothesis& h = hyps_[current_h_];
    const std::uint32_t slot = arrival_[h.forward++];
    ++tries;
    if (TryPair(static_cast<std::uint32_t>(current_h_), slot, -1)) ++done;
  }
  *scored += done;
  if (done < budget && tries >= max_tries) ++stats_.unscorable_draws;
}

void IncrementalRansac::ScoreBreadthFirst(std::uint64_t budget, std::uint64_t* scored) {
  std::uint64_t tries = 0;
  std::uint64_t done = 0;
  const std::uint64_t max_tries = kTriesPerPair * budget;
  while (done < budget && tries < max_tries) {
    if (has_deadline_ && (tries & 31) == 0 && DeadlinePassed()) break;
    if (current_o_ < 0 || features_[current_o_].next_hypothesis >= hyps_.size() ||
        !features_[current_o_].active) {
      current_o_ = -1;
      while (!unstarted_o_.empty() && current_o_ < 0) {
        // S_o in random order: a uniform unstarted feature that is still in the map.
        std::uniform_int_distribution<std::size_t> pick(0, unstarted_o_.size() - 1);
        const std::size_t at = pick(rng_);
        const std::uint32_t slot = unstarted_o_[at];
        unstarted_o_[at] = unstarted_o_.back();
        unstarted_o_.pop_back();
        started_o_.push_back(slot);
        if (features_[slot].active) current_o_ = slot;
      }
      if (current_o_ < 0) {
        for (std::size_t k = 0; k < started_o_.size() && current_o_ < 0; ++k) {
          const std::uint32_t slot = started_o_[(revisit_o_ + k) % started_o_.size()];
          if (features_[slot].active && features_[slot].next_hypothesis < hyps_.size()) {
            current_o_ = slot;
            revisit_o_ = (revisit_o_ + k) % started_o_.size();
          }
        }
        if (current_o_ < 0) break;
      }
    }
    Feature& f = features_[current_o_];
    // A newly started feature may have no hypothesis to meet yet (none made so far).
    if (f.next_hypothesis >= hyps_.size()) break;
    const std::uint32_t h = f.next_hypothesis++;
    ++tries;
    if (TryPair(h, static_cast<std::uint32_t>(current_o_), -1)) ++done;
  }
  *scored += done;
  if (done < budget && tries >= max_tries) ++stats_.unscorable_draws;
}

void IncrementalRansac::ScoreExhaustive(std::uint64_t* scored) {
  // Every hypothesis against every feature that arrived since it was last brought up to date:
  // after each viewpoint, every (hypothesis, feature) pair so far has been scored once.
  for (std::uint32_t h = 0; h < hyps_.size(); ++h) {
    Hypothesis& hyp = hyps_[h];
    while (hyp.forward < arrival_.size()) {
      if (TryPair(h, arrival_[hyp.forward++], -1)) ++*scored;
    }
  }
}

}  // namespace reloc::relocator
