// Incremental RANSAC, hypothesis generation: triples of covisible features matched to congruent
// landmark triples, pre-verification, regeneration, and psi following its features.
#include <algorithm>
#include <cmath>
#include <limits>

#include "incremental_ransac_internal.h"
#include "reloc/relocator/incremental_ransac.h"
#include "reloc/relocator/rigid_fit.h"

namespace reloc::relocator {
using internal::kMinTriangleHeightM;
using internal::kTripleAttempts;

void IncrementalRansac::Generate(Estimate* out) {
  const std::size_t before = hyps_.size();
  std::uint32_t budget = options_.max_new_features_per_viewpoint();
  while (budget > 0 && queue_head_ < queue_.size()) {
    const std::uint32_t slot = queue_[queue_head_++];
    features_[slot].queued = false;
    if (!features_[slot].active) continue;  // vanished before its turn: it cannot anchor
    GenerateFrom(slot);
    --budget;
    ++out->generated_from;
  }
  if (queue_head_ == queue_.size()) {
    queue_.clear();
    queue_head_ = 0;
  }
  out->queued_features = queue_.size() - queue_head_;
  out->new_hypotheses = hyps_.size() - before;
}

void IncrementalRansac::GenerateFrom(std::uint32_t slot) {
  Feature& anchor = features_[slot];
  anchor.generated = true;
  anchor.gen_x = anchor.x;
  anchor.gen_y = anchor.y;
  const double min_side = options_.min_triangle_side_m();
  const double max_side = options_.max_triangle_side_m();
  // Candidates: active features observed with it when it arrived; without that record (a
  // feature that arrived in a batch, e.g. after a restart), active features within max_side.
  std::vector<std::uint32_t> candidates;
  for (const std::uint32_t id : anchor.covisible) {
    const auto it = slot_of_id_.find(id);
    if (it == slot_of_id_.end() || it->second == slot || !features_[it->second].active) continue;
    candidates.push_back(it->second);
  }
  if (candidates.size() < 2) {
    candidates.clear();
    for (const std::uint32_t other : order_) {
      if (other == slot) continue;
      const double d = std::hypot(features_[other].x - anchor.x, features_[other].y - anchor.y);
      if (d <= max_side) candidates.push_back(other);
    }
    std::sort(candidates.begin(), candidates.end());  // order_ is random: keep determinism plain
  }
  anchor.covisible.clear();
  anchor.covisible.shrink_to_fit();
  if (candidates.size() < 2) return;

  std::uniform_int_distribution<std::size_t> pick(0, candidates.size() - 1);
  std::vector<std::pair<std::uint32_t, std::uint32_t>> used;
  std::vector<TriangleMatch> matches;
  // Pre-verification: the candidates in a random order; a triple (anchor, a, b) is checked on
  // the first verify_features of them that are neither a nor b.
  const std::uint32_t verify = options_.verify_features();
  std::vector<std::uint32_t> verifiers;
  if (verify > 0) {
    verifiers = candidates;
    std::shuffle(verifiers.begin(), verifiers.end(), rng_);
  }
  std::array<std::uint32_t, kMaxVerifyFeatures> checked{};
  const std::uint32_t wanted = options_.triples_per_feature();
  for (int attempt = 0;
       attempt < kTripleAttempts * static_cast<int>(wanted) && used.size() < wanted;
       ++attempt) {
    std::uint32_t a = candidates[pick(rng_)];
    std::uint32_t b = candidates[pick(rng_)];
    if (a == b) continue;
    if (a > b) std::swap(a, b);
    if (std::find(used.begin(), used.end(), std::make_pair(a, b)) != used.end()) continue;
    const std::array<Eigen::Vector2d, 3> t = {Eigen::Vector2d(anchor.x, anchor.y),
                                              Eigen::Vector2d(features_[a].x, features_[a].y),
                                              Eigen::Vector2d(features_[b].x, features_[b].y)};
    const double sides[3] = {(t[1] - t[0]).norm(), (t[2] - t[1]).norm(), (t[0] - t[2]).norm()};
    const double longest = *std::max_element(sides, sides + 3);
    if (*std::min_element(sides, sides + 3) < min_side || longest > max_side) continue;
    const Eigen::Vector2d e1 = t[1] - t[0], e2 = t[2] - t[0];
    const double height = std::abs(e1.x() * e2.y() - e1.y() * e2.x()) / longest;
    if (height < kMinTriangleHeightM) continue;
    used.emplace_back(a, b);
    ++stats_.triples;
    matches.clear();
    index_->MatchTriangle(t, &matches);
    const std::array<std::uint32_t, 3> generators = {slot, a, b};
    std::uint32_t checked_count = 0;
    for (std::size_t k = 0; k < verifiers.size() && checked_count < verify; ++k) {
      if (verifiers[k] != a && verifiers[k] != b) checked[checked_count++] = verifiers[k];
    }
    for (const auto& m : matches) {
      const std::vector<Eigen::Vector2d> global = {index_->map.landmarks[m.landmarks[0]],
                                                   index_->map.landmarks[m.landmarks[1]],
                                                   index_->map.landmarks[m.landmarks[2]]};
      Pose2 psi;
      if (!FitRigid2d(t.data(), global.data(), 3, &psi)) continue;
      if (verify > 0) {
        // The T(d,d) test: enough of the checked features must land on landmarks under psi
        // (stop as soon as it passes, or can no longer).
        const std::uint32_t needed = options_.verify_min_inliers();
        std::uint32_t inliers = 0;
        for (std::uint32_t k = 0; k < checked_count && inliers < needed; ++k) {
          if (inliers + (checked_count - k) < needed) break;
          const Feature& f = features_[checked[k]];
          const Eigen::Vector2d g = psi * Eigen::Vector2d(f.x, f.y);
          if (index_->grid.AnyWithin(g.x(), g.y())) ++inliers;
        }
        if (inliers < needed) {
          ++stats_.verify_rejected;
          continue;
        }
      }
      AddHypothesis(psi, generators, m.landmarks, checked.data(), verify > 0 ? checked_count : 0);
    }
  }
}

void IncrementalRansac::AddHypothesis(const Pose2& psi,
                                      const std::array<std::uint32_t, 3>& generators,
                                      const std::array<int, 3>& landmarks,
                                      const std::uint32_t* verified,
                                      std::uint32_t verified_count) {
  Hypothesis h;
  SetPsi(h, psi);
  h.generators = generators;
  h.verified_begin = static_cast<std::uint32_t>(verified_pool_.size());
  h.verified_count = verified_count;
  verified_pool_.insert(verified_pool_.end(), verified, verified + verified_count);
  h.landmarks = landmarks;
  h.fitted_at = moves_;
  const auto index = static_cast<std::uint32_t>(hyps_.size());
  if (options_.scheme() == config::Relocator::HYBRID && !arrival_.empty()) {
    std::uniform_int_distribution<std::uint32_t> start(
        0, static_cast<std::uint32_t>(arrival_.size()) - 1);
    h.start = start(rng_);
    h.forward = h.start;
  }
  h.group = 0;
  h.group_pos = static_cast<std::uint32_t>(groups_[0].size());
  groups_[0].push_back(index);
  hyps_.push_back(h);
  is_touched_.push_back(false);
  rule_->HypothesisAdded(index);
  ++stats_.hypotheses;
}

void IncrementalRansac::SetPsi(Hypothesis& h, const Pose2& psi) {
  h.x = psi.x();
  h.y = psi.y();
  h.theta = NormalizeAngle(psi.theta());
  h.c = std::cos(h.theta);
  h.s = std::sin(h.theta);
}

void IncrementalRansac::Follow(Hypothesis& h) {
  if (options_.follow_tolerance_m() <= 0.0) return;
  std::uint64_t moved = 0;
  for (const std::uint32_t slot : h.generators) moved = std::max(moved, features_[slot].moved_at);
  if (moved <= h.fitted_at) return;
  h.fitted_at = moves_;
  std::array<Eigen::Vector2d, 3> local, global;
  for (int i = 0; i < 3; ++i) {
    const Feature& f = features_[h.generators[i]];
    local[i] = Eigen::Vector2d(f.x, f.y);
    global[i] = index_->map.landmarks[h.landmarks[i]];
  }
  Pose2 psi;
  if (!FitRigid2d(local.data(), global.data(), 3, &psi)) return;  // degenerate now: keep psi
  // The three pairs must still be congruent (as when generated), else a feature has gone wrong
  // (a wrong association, a mover): psi stays where the pairs last agreed.
  for (int i = 0; i < 3; ++i) {
    if (!((psi * local[i] - global[i]).norm() <= options_.triangle_tolerance_m())) {
      ++stats_.refits_refused;
      return;
    }
  }
  SetPsi(h, psi);
  ++stats_.refits;
}

}  // namespace reloc::relocator
