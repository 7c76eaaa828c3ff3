#include "reloc/relocator/incremental_ransac.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <new>
#include <stdexcept>

#include "incremental_ransac_internal.h"
#include "reloc/relocator/rigid_fit.h"

namespace reloc::relocator {
using internal::Clock;
using internal::ElapsedMs;
using internal::Finite;
using internal::kMaxGridCells;

const char* SchemeName(config::Relocator::Scheme scheme) {
  switch (scheme) {
    case config::Relocator::HYBRID:
      return "hybrid";
    case config::Relocator::DEPTH_FIRST:
      return "depth-first";
    case config::Relocator::BREADTH_FIRST:
      return "breadth-first";
    case config::Relocator::EXHAUSTIVE:
      return "exhaustive";
  }
  return "unknown";
}

bool ParseScheme(const std::string& name, config::Relocator::Scheme* scheme) {
  for (const auto s : {config::Relocator::HYBRID,
                       config::Relocator::DEPTH_FIRST,
                       config::Relocator::BREADTH_FIRST,
                       config::Relocator::EXHAUSTIVE}) {
    if (name == SchemeName(s)) {
      *scheme = s;
      return true;
    }
  }
  return false;
}

const char* PreferenceName(config::Relocator::Preference preference) {
  switch (preference) {
    case config::Relocator::SIGNIFICANCE:
      return "significance";
    case config::Relocator::WILSON:
      return "wilson";
    case config::Relocator::RATIO:
      return "ratio";
  }
  return "unknown";
}

bool ParsePreference(const std::string& name, config::Relocator::Preference* preference) {
  for (const auto p :
       {config::Relocator::SIGNIFICANCE, config::Relocator::WILSON, config::Relocator::RATIO}) {
    if (name == PreferenceName(p)) {
      *preference = p;
      return true;
    }
  }
  return false;
}

const char* FeatureChoiceName(config::Relocator::FeatureChoice choice) {
  switch (choice) {
    case config::Relocator::CURSOR:
      return "cursor";
    case config::Relocator::NEAREST_TO_SAMPLE:
      return "nearest";
  }
  return "unknown";
}

bool ParseFeatureChoice(const std::string& name, config::Relocator::FeatureChoice* choice) {
  for (const auto c : {config::Relocator::CURSOR, config::Relocator::NEAREST_TO_SAMPLE}) {
    if (name == FeatureChoiceName(c)) {
      *choice = c;
      return true;
    }
  }
  return false;
}

GlobalMapIndex::GlobalMapIndex(const GlobalMap& m, const config::Relocator& options) : map(m) {
  const Clock::time_point start = Clock::now();
  grid = LandmarkGrid(map.landmarks, map.mapped_area, options.inlier_radius_m());
  kind = options.index();
  if (kind == config::Relocator::TRIANGLE_HASH) {
    hashed = TriangleHash(grid,
                          options.min_triangle_side_m(),
                          options.max_triangle_side_m(),
                          options.triangle_tolerance_m());
  } else {
    triangles = TriangleIndex(grid,
                              options.min_triangle_side_m(),
                              options.max_triangle_side_m(),
                              options.triangle_tolerance_m());
  }
  const double density = static_cast<double>(grid.size()) / map.mapped_area.Area();
  const double r = options.inlier_radius_m();
  chance_rate = 1.0 - std::exp(-density * M_PI * r * r);
  build_ms = ElapsedMs(start);
}

std::size_t GlobalMapIndex::MatchTriangle(const std::array<Eigen::Vector2d, 3>& triangle,
                                          std::vector<TriangleMatch>* out) const {
  return kind == config::Relocator::TRIANGLE_HASH ? hashed.Match(triangle, out)
                                                  : triangles.Match(triangle, out);
}

std::size_t GlobalMapIndex::index_entries() const {
  return kind == config::Relocator::TRIANGLE_HASH ? hashed.triangle_count()
                                                  : triangles.pair_count();
}

std::size_t GlobalMapIndex::index_bytes() const {
  return kind == config::Relocator::TRIANGLE_HASH ? hashed.memory_bytes()
                                                  : triangles.memory_bytes();
}

std::string GlobalMapIndex::Describe() const {
  return std::to_string(index_entries()) +
         (kind == config::Relocator::TRIANGLE_HASH ? " triangles (" : " landmark pairs (") +
         std::to_string(index_bytes() >> 20) + " MB)";
}

IncrementalRansac::IncrementalRansac(const config::Relocator& options, std::uint64_t seed)
    : IncrementalRansac(options, seed, MakeOrderRule(options.scheme())) {}

IncrementalRansac::IncrementalRansac(const config::Relocator& options,
                                     std::uint64_t seed,
                                     std::unique_ptr<OrderRule> rule)
    : options_(options),
      seed_(seed),
      rng_(MakeRandomStream(seed, std::string("ransac-relocator/") + SchemeName(options.scheme()))),
      rule_(rule != nullptr ? std::move(rule) : MakeOrderRule(options.scheme())),
      nearest_choice_(options.scheme() == config::Relocator::HYBRID &&
                      options.feature_choice() == config::Relocator::NEAREST_TO_SAMPLE) {
  Reset();
}

void IncrementalRansac::Reset() {
  rng_ = MakeRandomStream(seed_, std::string("ransac-relocator/") + SchemeName(options_.scheme()));
  features_.clear();
  slot_of_id_.clear();
  order_.clear();
  arrival_.clear();
  queue_.clear();
  queue_head_ = 0;
  hyps_.clear();
  verified_pool_.clear();
  groups_.assign(options_.preference_groups(), {});
  touched_.clear();
  is_touched_.clear();
  scored_now_.clear();
  rule_->Restart();
  local_index_.reset();
  local_index_slots_.clear();
  last_seq_ = 0;
  held_.reset();
  any_viewpoint_ = false;
  moves_ = 0;
}

bool IncrementalRansac::SetGlobalMap(const GlobalMap& map, std::string* why) {
  const Box2& area = map.mapped_area;
  const bool area_ok = std::isfinite(area.min_x_m) && std::isfinite(area.max_x_m) &&
                       std::isfinite(area.min_y_m) && std::isfinite(area.max_y_m) &&
                       area.Width() > 0.0 && area.Height() > 0.0;
  if (!area_ok) {
    *why = "the mapped area is empty or not finite";
    return false;
  }
  const double r = options_.inlier_radius_m();
  const double cells = std::ceil(area.Width() / r) * std::ceil(area.Height() / r);
  if (!(cells <= kMaxGridCells)) {
    *why = "the mapped area is too large for a grid of " + std::to_string(r) + " m cells (" +
           std::to_string(cells) + " cells, at most " + std::to_string(kMaxGridCells) + ")";
    return false;
  }
  std::size_t inside = 0;
  for (const auto& p : map.landmarks) inside += Finite(p) && area.Contains(p) ? 1 : 0;
  if (inside < 3) {
    *why = "the map has " + std::to_string(inside) +
           " landmarks inside the mapped area (at least 3 are needed)";
    return false;
  }
  if (index_ && index_->map.landmarks == map.landmarks &&
      index_->map.mapped_area.min_x_m == area.min_x_m &&
      index_->map.mapped_area.max_x_m == area.max_x_m &&
      index_->map.mapped_area.min_y_m == area.min_y_m &&
      index_->map.mapped_area.max_y_m == area.max_y_m) {
    return true;  // the same map again (a re-sent latched sample)
  }
  const bool replacing = index_ != nullptr;
  try {
    index_ = std::make_shared<const GlobalMapIndex>(map, options_);
  } catch (const std::bad_alloc&) {
    // The triangle hash holds every triangle: a map far larger than the machine's memory allows
    // is refused, not a crash (the pair bands need about 12 bytes a pair).
    *why = "the map's index does not fit in memory (" + std::to_string(map.landmarks.size()) +
           " landmarks; relocator.index " + config::Relocator::Index_Name(options_.index()) + ")";
    return false;
  } catch (const std::length_error& e) {
    *why = std::string("the map's index is too large: ") + e.what();
    return false;
  }
  ++stats_.map_updates;
  if (replacing) {
    // Hypotheses refer to the old map: start over, but keep the features (re-queued).
    hyps_.clear();
    held_.reset();
    verified_pool_.clear();
    groups_.assign(options_.preference_groups(), {});
    touched_.clear();
    is_touched_.clear();
    queue_.clear();
    queue_head_ = 0;
    rule_->Restart();
    for (std::uint32_t slot = 0; slot < features_.size(); ++slot) {
      features_[slot].next_hypothesis = 0;
      queue_.push_back(slot);
      rule_->FeatureArrived(slot);
    }
  }
  return true;
}

std::optional<Estimate> IncrementalRansac::Process(const LocalMap& local) {
  const Clock::time_point start = Clock::now();
  if (any_viewpoint_ && local.stamp.seq <= last_seq_) {
    ++stats_.rejected_viewpoints;
    return std::nullopt;
  }
  if (any_viewpoint_ && local.map_id != map_id_) {
    // The mapper started over: its features are in a new frame with new ids, so every
    // hypothesis is void. Start over with the new map (the global map's index stays).
    Reset();
    ++stats_.local_map_restarts;
  }
  map_id_ = local.map_id;
  any_viewpoint_ = true;
  last_seq_ = local.stamp.seq;
  ++stats_.viewpoints;
  has_deadline_ = options_.time_budget_ms() > 0.0;
  if (has_deadline_) {
    deadline_ = start + std::chrono::duration_cast<Clock::duration>(
                            std::chrono::duration<double, std::milli>(options_.time_budget_ms()));
  }

  Estimate out;
  out.stamp = local.stamp;
  TakeLocalMap(local, &out);
  if (has_map()) {
    const Clock::time_point generation = Clock::now();
    Generate(&out);
    out.generation_ms = ElapsedMs(generation);
    const Clock::time_point scoring = Clock::now();
    Score(&out);
    out.scoring_ms = ElapsedMs(scoring);
  }
  Conclude(local, &out);
  out.compute_ms = ElapsedMs(start);
  return out;
}

void IncrementalRansac::TakeLocalMap(const LocalMap& local, Estimate* out) {
  const std::uint64_t seq = local.stamp.seq;
  std::unordered_set<std::uint32_t> observed(local.observed_ids.begin(), local.observed_ids.end());
  std::vector<std::uint32_t> arrived;
  for (const auto& f : local.features) {
    if (!Finite(f.position_m)) {
      ++stats_.non_finite_features;
      continue;  // left out of this viewpoint: deactivated below if it was known
    }
    auto [it, inserted] =
        slot_of_id_.try_emplace(f.id, static_cast<std::uint32_t>(features_.size()));
    const std::uint32_t slot = it->second;
    if (inserted) {
      Feature feature;
      feature.id = f.id;
      if (observed.count(f.id) > 0) {
        feature.covisible.assign(local.observed_ids.begin(), local.observed_ids.end());
      }
      features_.push_back(std::move(feature));
      arrived.push_back(slot);
    } else if (features_[slot].seen_seq == seq) {
      ++stats_.duplicate_feature_ids;
      continue;
    }
    Feature& feature = features_[slot];
    feature.x = f.position_m.x();
    feature.y = f.position_m.y();
    feature.seen_seq = seq;
    const double tolerance = options_.follow_tolerance_m();
    if (tolerance > 0.0 && (inserted || std::hypot(feature.x - feature.fit_x,
                                                   feature.y - feature.fit_y) > tolerance)) {
      feature.fit_x = feature.x;
      feature.fit_y = feature.y;
      feature.moved_at = ++moves_;
    }
    const double regenerate = options_.regenerate_moved_m();
    if (regenerate > 0.0 && feature.generated && !feature.queued &&
        std::hypot(feature.x - feature.gen_x, feature.y - feature.gen_y) > regenerate) {
      feature.queued = true;
      queue_.push_back(slot);
      ++stats_.regenerations;
    }
    if (!feature.active) Activate(slot);
  }
  for (std::uint32_t slot = 0; slot < features_.size(); ++slot) {
    if (features_[slot].active && features_[slot].seen_seq != seq) {
      ++stats_.vanished_features;
      Deactivate(slot);
    }
  }
  // New features: a random order within the batch (the paper's "randomly permute S_o").
  std::shuffle(arrived.begin(), arrived.end(), rng_);
  for (const std::uint32_t slot : arrived) {
    arrival_.push_back(slot);
    queue_.push_back(slot);
    features_[slot].queued = true;
    rule_->FeatureArrived(slot);
  }
  out->new_features = arrived.size();
  out->features = order_.size();

  if (options_.feature_choice() == config::Relocator::NEAREST_TO_SAMPLE &&
      options_.scheme() == config::Relocator::HYBRID) {
    std::vector<Eigen::Vector2d> points;
    local_index_slots_.assign(order_.begin(), order_.end());
    std::sort(local_index_slots_.begin(), local_index_slots_.end());
    points.reserve(local_index_slots_.size());
    for (const std::uint32_t slot : local_index_slots_) {
      points.emplace_back(features_[slot].x, features_[slot].y);
    }
    local_index_ = std::make_shared<const PointIndex2d>(std::move(points));
  }
}

void IncrementalRansac::Activate(std::uint32_t slot) {
  Feature& f = features_[slot];
  f.active = true;
  // A random position in the shared order: append, then swap with a uniform slot.
  order_.push_back(slot);
  std::uniform_int_distribution<std::size_t> pick(0, order_.size() - 1);
  const std::size_t at = pick(rng_);
  std::swap(order_[at], order_.back());
  features_[order_[at]].order_pos = static_cast<std::int32_t>(at);
  features_[order_.back()].order_pos = static_cast<std::int32_t>(order_.size() - 1);
}

void IncrementalRansac::Deactivate(std::uint32_t slot) {
  Feature& f = features_[slot];
  f.active = false;
  const auto pos = static_cast<std::size_t>(f.order_pos);
  order_[pos] = order_.back();
  features_[order_[pos]].order_pos = static_cast<std::int32_t>(pos);
  order_.pop_back();
  f.order_pos = -1;
}

}  // namespace reloc::relocator
