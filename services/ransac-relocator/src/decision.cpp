// Incremental RANSAC, the decision: the best hypothesis (or finalist), its refinement, and the
// relocation state.
#include <algorithm>
#include <cmath>
#include <limits>

#include "incremental_ransac_internal.h"
#include "reloc/relocator/incremental_ransac.h"
#include "reloc/relocator/rigid_fit.h"

namespace reloc::relocator {
using internal::kRefineRounds;

void IncrementalRansac::Conclude(const LocalMap& local, Estimate* out) {
  out->hypotheses = hyps_.size();
  if (!has_map()) {
    out->state = RelocationState::kWaitingForMap;
    return;
  }
  // argmax of the preference over scored hypotheses; ties: more scorings, then older.
  std::int64_t best = -1;
  for (std::uint32_t k = 0; k < hyps_.size(); ++k) {
    const Hypothesis& h = hyps_[k];
    if (h.scorings == 0) continue;
    if (best < 0) {
      best = k;
      continue;
    }
    const Hypothesis& b = hyps_[best];
    if (h.preference > b.preference || (h.preference == b.preference && h.scorings > b.scorings)) {
      best = k;
    }
  }
  if (best < 0) {
    out->state = RelocationState::kNoHypothesis;
    return;
  }
  if (options_.final_candidates() > 1) {
    best = ChooseFinalist(best, &out->final_inliers);
  }
  Hypothesis& h = hyps_[best];
  Follow(h);
  out->valid = true;
  out->best_id = static_cast<std::uint64_t>(best);
  out->best_inliers = h.inliers;
  out->best_scorings = h.scorings;
  out->best_ratio = static_cast<double>(h.inliers) / h.scorings;
  out->best_preference = h.preference;
  out->raw_global_from_local = Pose2(h.x, h.y, h.theta);
  out->global_from_local = out->raw_global_from_local;

  if (options_.refine()) {
    const Pose2 psi = Refine(out->raw_global_from_local, &out->refined_inliers);
    if (out->refined_inliers >= 3) out->global_from_local = psi;
  }
  if (options_.hold_answer() && options_.final_candidates() > 1) {
    HoldAnswer(local.robot_in_local, out);
  }
  out->robot_in_global = out->global_from_local * local.robot_in_local;
  // A contrario: the expected number of false hypotheses that would score this well.
  const double false_alarms = static_cast<double>(hyps_.size()) *
                              std::exp(-ChanceSurprise(h.inliers, h.scorings, index_->chance_rate));
  out->false_alarms = false_alarms;
  const bool confident = h.scorings >= options_.relocated_min_scorings() &&
                         false_alarms <= options_.relocated_max_false_alarms();
  out->state = confident ? RelocationState::kRelocated : RelocationState::kCandidate;
}

Pose2 IncrementalRansac::Refine(const Pose2& start, std::uint32_t* matched) const {
  // Least squares over the features that the current psi puts within r of a landmark.
  Pose2 psi = start;
  *matched = 0;
  std::vector<Eigen::Vector2d> from, to;
  for (int round = 0; round < kRefineRounds; ++round) {
    from.clear();
    to.clear();
    for (const std::uint32_t slot : order_) {
      const Eigen::Vector2d p(features_[slot].x, features_[slot].y);
      const Eigen::Vector2d g = psi * p;
      const int landmark = index_->grid.Nearest(g.x(), g.y(), options_.inlier_radius_m());
      if (landmark < 0) continue;
      from.push_back(p);
      to.push_back(index_->map.landmarks[landmark]);
    }
    Pose2 fitted;
    if (from.size() < 3 || !FitRigid2d(from, to, &fitted)) break;
    psi = Pose2(fitted.translation(), NormalizeAngle(fitted.theta()));
    *matched = static_cast<std::uint32_t>(from.size());
  }
  return *matched >= 3 ? psi : start;
}

std::uint32_t IncrementalRansac::CountWithin(const Pose2& psi, double radius) const {
  std::uint32_t count = 0;
  for (const std::uint32_t slot : order_) {
    const Eigen::Vector2d g = psi * Eigen::Vector2d(features_[slot].x, features_[slot].y);
    if (index_->grid.Nearest(g.x(), g.y(), radius) >= 0) ++count;
  }
  return count;
}

std::int64_t IncrementalRansac::ChooseFinalist(std::int64_t best,
                                               std::uint32_t* final_inliers) const {
  // The finalists: the scored hypotheses of highest preference (ties: more scorings, older).
  std::vector<std::uint32_t> finalists;
  for (std::uint32_t k = 0; k < hyps_.size(); ++k) {
    if (hyps_[k].scorings > 0) finalists.push_back(k);
  }
  const auto ahead = [&](std::uint32_t a, std::uint32_t b) {
    const Hypothesis& ha = hyps_[a];
    const Hypothesis& hb = hyps_[b];
    if (ha.preference != hb.preference) return ha.preference > hb.preference;
    if (ha.scorings != hb.scorings) return ha.scorings > hb.scorings;
    return a < b;
  };
  const std::size_t keep = std::min<std::size_t>(options_.final_candidates(), finalists.size());
  std::partial_sort(finalists.begin(), finalists.begin() + keep, finalists.end(), ahead);
  finalists.resize(keep);
  const double radius = FinalRadius();
  std::int64_t chosen = best;
  std::uint32_t most = 0;
  bool any = false;
  for (const std::uint32_t k : finalists) {  // in rank order: ties keep the higher ranked
    const Hypothesis& h = hyps_[k];
    Pose2 psi(h.x, h.y, h.theta);
    if (options_.refine()) {
      std::uint32_t matched = 0;
      psi = Refine(psi, &matched);
    }
    const std::uint32_t count = CountWithin(psi, radius);
    if (!any || count > most) {
      any = true;
      most = count;
      chosen = k;
    }
  }
  *final_inliers = most;
  return chosen;
}

double IncrementalRansac::FinalRadius() const {
  return options_.final_radius_m() > 0.0 ? options_.final_radius_m() : options_.inlier_radius_m();
}

void IncrementalRansac::HoldAnswer(const Pose2& robot_in_local, Estimate* out) {
  if (held_) {
    const double radius = FinalRadius();
    // The held psi follows the local map as the front end revises it: refined again, but only
    // when that matches more (a refinement over two or three pairs can turn it by tenths of a
    // radian).
    Pose2 psi = *held_;
    std::uint32_t count = CountWithin(psi, radius);
    if (options_.refine()) {
      std::uint32_t matched = 0;
      const Pose2 refined = Refine(psi, &matched);
      const std::uint32_t refined_count = CountWithin(refined, radius);
      if (refined_count > count) {
        psi = refined;
        count = refined_count;
      }
    }
    // The finalist that puts the robot where the held psi does is the same answer, fitted to
    // the current map: it is taken.
    const bool same_place = ((psi * robot_in_local).translation() -
                             (out->global_from_local * robot_in_local).translation())
                                .norm() <= options_.inlier_radius_m();
    if (!same_place && count >= out->final_inliers) {
      out->global_from_local = psi;
      out->final_inliers = count;
      out->answer_held = true;
    }
  }
  held_ = out->global_from_local;
}

IncrementalRansac::HypothesisView IncrementalRansac::hypothesis(std::size_t k) const {
  const Hypothesis& h = hyps_[k];
  HypothesisView view;
  view.global_from_local = Pose2(h.x, h.y, h.theta);
  view.inliers = h.inliers;
  view.scorings = h.scorings;
  view.preference = h.preference;
  for (int i = 0; i < 3; ++i) view.feature_ids[i] = features_[h.generators[i]].id;
  for (std::uint32_t v = 0; v < h.verified_count; ++v) {
    view.verified_ids.push_back(features_[verified_pool_[h.verified_begin + v]].id);
  }
  return view;
}

}  // namespace reloc::relocator
