#include "reloc/relocator/incremental_ransac.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "reloc/relocator/rigid_fit.h"

namespace reloc::relocator {
namespace {

using Clock = std::chrono::steady_clock;

// A triple thinner than this (its least height) fixes the rotation poorly: not used.
constexpr double kMinTriangleHeightM = 0.5;
// Draws of triples per requested triple before a feature gives up (few covisible features).
constexpr int kTripleAttempts = 16;
// Depth- and breadth-first skip uninformative pairs; their work per viewpoint is bounded by this
// many tries per pair of the budget.
constexpr std::uint64_t kTriesPerPair = 64;
// Refinement: re-association rounds over the inliers of the best hypothesis.
constexpr int kRefineRounds = 2;
// The inlier grid's size limit (4 bytes of offsets per cell): 2^28 cells, 1 GB, e.g. 4900 km^2 at
// r = 0.3 m. A larger mapped area is refused, not allocated.
constexpr double kMaxGridCells = 268435456.0;

double ElapsedMs(Clock::time_point since) {
  return std::chrono::duration<double, std::milli>(Clock::now() - since).count();
}

bool Finite(const Eigen::Vector2d& p) { return std::isfinite(p.x()) && std::isfinite(p.y()); }

std::uint64_t PairKey(std::uint32_t h, std::uint32_t slot) {
  return (static_cast<std::uint64_t>(h) << 32) | slot;
}

}  // namespace

const char* ToString(RelocationState state) {
  switch (state) {
    case RelocationState::kWaitingForMap:
      return "waiting-for-map";
    case RelocationState::kNoHypothesis:
      return "no-hypothesis";
    case RelocationState::kCandidate:
      return "candidate";
    case RelocationState::kRelocated:
      return "relocated";
  }
  return "unknown";
}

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

std::vector<std::uint32_t> PlanGroupDraws(const std::vector<std::uint32_t>& group_sizes,
                                          double exponent,
                                          std::uint32_t total) {
  const std::size_t g = group_sizes.size();
  std::vector<std::uint32_t> draws(g, 0);
  std::vector<double> weight(g, 0.0);
  std::size_t nonempty = 0;
  std::size_t top = 0;  // the highest non-empty group
  for (std::size_t i = 0; i < g; ++i) {
    if (group_sizes[i] > 0) {
      ++nonempty;
      top = i;
    }
  }
  for (std::size_t i = 0; i < g; ++i) {
    // 2^(m i) relative to the highest non-empty group's, so that no weight overflows (alpha
    // absorbs the scale); a weight that underflows to 0 still gets its one draw below.
    weight[i] = group_sizes[i] * std::pow(2.0, exponent * (static_cast<double>(i) - top));
  }
  if (nonempty == 0 || total == 0) return draws;
  if (nonempty >= total) {
    std::uint32_t left = total;
    for (std::size_t i = g; i-- > 0 && left > 0;) {
      if (group_sizes[i] > 0) {
        draws[i] = 1;
        --left;
      }
    }
    return draws;
  }
  auto sum_at = [&](double alpha) {
    double sum = 0.0;
    for (std::size_t i = 0; i < g; ++i) sum += std::ceil(alpha * weight[i]);
    return sum;
  };
  // The largest alpha with sum <= total: sum is non-decreasing in alpha; bisection.
  double lo = 0.0;
  double hi = 1.0;
  while (sum_at(hi) <= total) hi *= 2.0;
  for (int it = 0; it < 200 && hi - lo > 1e-15 * hi; ++it) {
    const double mid = 0.5 * (lo + hi);
    (sum_at(mid) <= total ? lo : hi) = mid;
  }
  std::uint32_t assigned = 0;
  for (std::size_t i = 0; i < g; ++i) {
    const double ceiling = std::ceil(lo * weight[i]);
    draws[i] = weight[i] > 0.0 && ceiling < total ? static_cast<std::uint32_t>(ceiling)
               : weight[i] > 0.0                  ? total
                                                  : 0;
    draws[i] = std::max<std::uint32_t>(draws[i], group_sizes[i] > 0 ? 1 : 0);
    assigned += draws[i];
  }
  while (assigned < total) {
    // The group whose ceil steps up first as alpha grows: least draws / weight; ties higher.
    std::size_t next = g;
    double next_alpha = std::numeric_limits<double>::infinity();
    for (std::size_t i = g; i-- > 0;) {
      if (weight[i] <= 0.0) continue;
      const double alpha = draws[i] / weight[i];
      if (alpha < next_alpha) {
        next_alpha = alpha;
        next = i;
      }
    }
    if (next == g) next = top;  // every weight underflowed: the top group takes the rest
    ++draws[next];
    ++assigned;
  }
  while (assigned > total) {  // only if rounding pushed past (never in exact arithmetic)
    std::size_t most = 0;
    for (std::size_t i = 1; i < g; ++i) {
      if (draws[i] > draws[most]) most = i;
    }
    --draws[most];
    --assigned;
  }
  return draws;
}

double WilsonLowerBound(std::uint32_t s, std::uint32_t q, double z) {
  if (q == 0) return 0.0;
  const double n = q;
  const double p = s / n;
  const double z2 = z * z;
  const double centre = p + z2 / (2.0 * n);
  const double spread = z * std::sqrt(p * (1.0 - p) / n + z2 / (4.0 * n * n));
  return std::max(0.0, (centre - spread) / (1.0 + z2 / n));
}

double ChanceSurprise(std::uint32_t s, std::uint32_t q, double p0) {
  if (q == 0 || !(p0 > 0.0 && p0 < 1.0)) return 0.0;
  const double p = static_cast<double>(s) / q;
  if (p <= p0) return 0.0;
  // q KL(p || p0), with 0 log 0 = 0.
  double kl = p * std::log(p / p0);
  if (p < 1.0) kl += (1.0 - p) * std::log((1.0 - p) / (1.0 - p0));
  return q * kl;
}

GlobalMapIndex::GlobalMapIndex(const GlobalMap& m, const config::Relocator& options) : map(m) {
  const Clock::time_point start = Clock::now();
  grid = LandmarkGrid(map.landmarks, map.mapped_area, options.inlier_radius_m());
  triangles = TriangleIndex(grid,
                            options.min_triangle_side_m(),
                            options.max_triangle_side_m(),
                            options.triangle_tolerance_m());
  const double density = static_cast<double>(grid.size()) / map.mapped_area.Area();
  const double r = options.inlier_radius_m();
  chance_rate = 1.0 - std::exp(-density * M_PI * r * r);
  build_ms = ElapsedMs(start);
}

IncrementalRansac::IncrementalRansac(const config::Relocator& options, std::uint64_t seed)
    : options_(options),
      seed_(seed),
      rng_(MakeRandomStream(seed, std::string("ransac-relocator/") + SchemeName(options.scheme()))),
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
  groups_.assign(options_.preference_groups(), {});
  touched_.clear();
  is_touched_.clear();
  scored_now_.clear();
  unstarted_h_.clear();
  current_h_ = -1;
  started_h_.clear();
  revisit_h_ = 0;
  unstarted_o_.clear();
  current_o_ = -1;
  started_o_.clear();
  revisit_o_ = 0;
  local_index_.reset();
  local_index_slots_.clear();
  last_seq_ = 0;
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
  index_ = std::make_shared<const GlobalMapIndex>(map, options_);
  ++stats_.map_updates;
  if (replacing) {
    // Hypotheses refer to the old map: start over, but keep the features (re-queued).
    hyps_.clear();
    groups_.assign(options_.preference_groups(), {});
    touched_.clear();
    is_touched_.clear();
    unstarted_h_.clear();
    current_h_ = -1;
    started_h_.clear();
    revisit_h_ = 0;
    queue_.clear();
    queue_head_ = 0;
    unstarted_o_.clear();
    started_o_.clear();
    current_o_ = -1;
    revisit_o_ = 0;
    for (std::uint32_t slot = 0; slot < features_.size(); ++slot) {
      features_[slot].next_hypothesis = 0;
      queue_.push_back(slot);
      unstarted_o_.push_back(slot);
    }
  }
  return true;
}

std::optional<RelocatorEstimate> IncrementalRansac::Process(const LocalMap& local) {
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

  RelocatorEstimate out;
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

void IncrementalRansac::TakeLocalMap(const LocalMap& local, RelocatorEstimate* out) {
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
    if (tolerance > 0.0 &&
        (inserted || std::hypot(feature.x - feature.fit_x, feature.y - feature.fit_y) > tolerance)) {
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
    unstarted_o_.push_back(slot);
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

void IncrementalRansac::Generate(RelocatorEstimate* out) {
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
    index_->triangles.Match(t, &matches);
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
  h.verified_count = verified_count;
  std::copy(verified, verified + verified_count, h.verified.begin());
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
  unstarted_h_.push_back(index);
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
    if (h.verified[k] == slot) return false;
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
  switch (options_.scheme()) {
    case config::Relocator::HYBRID:
      ScoreHybrid(out, &scored);
      break;
    case config::Relocator::DEPTH_FIRST:
      do {
        const std::uint64_t before = scored;
        ScoreDepthFirst(budget, &scored);
        if (scored == before) break;
      } while (has_deadline_ && !DeadlinePassed());
      break;
    case config::Relocator::BREADTH_FIRST:
      do {
        const std::uint64_t before = scored;
        ScoreBreadthFirst(budget, &scored);
        if (scored == before) break;
      } while (has_deadline_ && !DeadlinePassed());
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

double IncrementalRansac::Preference(std::uint32_t s, std::uint32_t q) const {
  if (q == 0) return 0.0;
  switch (options_.preference()) {
    case config::Relocator::RATIO:
      return static_cast<double>(s) / q;
    case config::Relocator::SIGNIFICANCE:
      return ChanceSurprise(s, q, index_->chance_rate);
    case config::Relocator::WILSON:
      break;
  }
  return WilsonLowerBound(s, q, options_.wilson_z());
}

int IncrementalRansac::GroupOf(double ratio) const {
  const int g = static_cast<int>(groups_.size());
  return std::clamp(static_cast<int>(std::floor(g * ratio)), 0, g - 1);
}

void IncrementalRansac::Regroup() {
  for (const std::uint32_t index : touched_) {
    Hypothesis& h = hyps_[index];
    is_touched_[index] = false;
    h.preference = Preference(h.inliers, h.scorings);
    // The paper's groups: floor(k r_h) of the raw ratio, whatever the preference rule.
    const int group = GroupOf(static_cast<double>(h.inliers) / h.scorings);
    if (group == h.group) continue;
    auto& from = groups_[h.group];
    from[h.group_pos] = from.back();
    hyps_[from[h.group_pos]].group_pos = h.group_pos;
    from.pop_back();
    h.group = group;
    h.group_pos = static_cast<std::uint32_t>(groups_[group].size());
    groups_[group].push_back(index);
  }
  touched_.clear();
}

void IncrementalRansac::Conclude(const LocalMap& local, RelocatorEstimate* out) {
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
  const double radius =
      options_.final_radius_m() > 0.0 ? options_.final_radius_m() : options_.inlier_radius_m();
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

IncrementalRansac::HypothesisView IncrementalRansac::hypothesis(std::size_t k) const {
  const Hypothesis& h = hyps_[k];
  HypothesisView view;
  view.global_from_local = Pose2(h.x, h.y, h.theta);
  view.inliers = h.inliers;
  view.scorings = h.scorings;
  for (int i = 0; i < 3; ++i) view.feature_ids[i] = features_[h.generators[i]].id;
  for (std::uint32_t k = 0; k < h.verified_count; ++k) {
    view.verified_ids.push_back(features_[h.verified[k]].id);
  }
  return view;
}

}  // namespace reloc::relocator
