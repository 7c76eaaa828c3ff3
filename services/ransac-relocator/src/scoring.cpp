// Incremental RANSAC, scoring: what the order rules (order_rule.h, one per order_*.cpp) share:
// which (hypothesis, feature) pairs are informative, scoring one, the hybrid's feature choice,
// and the ScoringContext they spend the N_p budget through.
#include <algorithm>
#include <cmath>
#include <limits>

#include "incremental_ransac_internal.h"
#include "reloc/relocator/incremental_ransac.h"
#include "reloc/relocator/rigid_fit.h"

namespace reloc::relocator {
using internal::Clock;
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
  // NEAREST_TO_SAMPLE may draw a pair again within the viewpoint: remember it.
  if (nearest_choice_) scored_now_.insert(PairKey(h_index, slot));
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

// The ScoringContext over this relocator's state (order_rule.h), for the length of one Score.
class IncrementalRansac::Context final : public ScoringContext {
 public:
  explicit Context(IncrementalRansac& r) : r_(r) {}
  const config::Relocator& options() const override { return r_.options_; }
  std::uint32_t hypothesis_count() const override {
    return static_cast<std::uint32_t>(r_.hyps_.size());
  }
  std::uint32_t arrived_count() const override {
    return static_cast<std::uint32_t>(r_.arrival_.size());
  }
  std::uint32_t arrived(std::uint32_t k) const override { return r_.arrival_[k]; }
  bool active(std::uint32_t slot) const override { return r_.features_[slot].active; }
  std::uint32_t& walk(std::uint32_t h) override { return r_.hyps_[h].forward; }
  std::uint32_t& next_hypothesis(std::uint32_t slot) override {
    return r_.features_[slot].next_hypothesis;
  }
  bool TryPair(std::uint32_t h, std::uint32_t slot, std::int32_t group) override {
    return r_.TryPair(h, slot, group);
  }
  int NextFeature(std::uint32_t h) override {
    int slot = -1;
    if (r_.nearest_choice_) slot = r_.NearestToSample(h);
    if (slot < 0) slot = r_.NextCursorFeature(r_.hyps_[h], h);
    return slot;
  }
  const std::vector<std::vector<std::uint32_t>>& groups() const override { return r_.groups_; }
  bool has_deadline() const override { return r_.has_deadline_; }
  bool DeadlinePassed() const override { return r_.DeadlinePassed(); }
  RandomStream& rng() override { return r_.rng_; }
  void CountUnscorableDraw() override { ++r_.stats_.unscorable_draws; }

 private:
  IncrementalRansac& r_;
};

void IncrementalRansac::Score(Estimate* out) {
  scored_now_.clear();  // the paper's memory of scored pairs lasts one viewpoint
  std::uint64_t scored = 0;
  Context context(*this);
  rule_->Score(context, out, &scored);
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

}  // namespace reloc::relocator
