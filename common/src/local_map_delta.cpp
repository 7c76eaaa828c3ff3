#include "reloc/common/local_map_delta.h"

#include <algorithm>
#include <cstring>
#include <map>
#include <utility>

namespace reloc {
namespace {

bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

bool Same(const LocalMapFeature& a, const LocalMapFeature& b) {
  return a.id == b.id && SameBits(a.position_m.x(), b.position_m.x()) &&
         SameBits(a.position_m.y(), b.position_m.y()) && a.first_seq == b.first_seq;
}

bool OrderedById(const std::vector<LocalMapFeature>& features) {
  for (std::size_t k = 1; k < features.size(); ++k) {
    if (!(features[k - 1].id < features[k].id)) return false;
  }
  return true;
}

// Everything but the features.
LocalMap Frame(const LocalMap& map) {
  LocalMap out;
  out.stamp = map.stamp;
  out.map_id = map.map_id;
  out.robot_in_local = map.robot_in_local;
  out.observed_ids = map.observed_ids;
  return out;
}

}  // namespace

void LocalMapEncoder::Encode(LocalMap whole, LocalMap* sent, LocalMapDelta* delta) {
  *delta = LocalMapDelta();
  const bool ordered = OrderedById(whole.features);
  const bool periodic = keyframe_every_ > 0 && since_keyframe_ + 1 >= keyframe_every_;
  const bool keyframe =
      !last_ || last_->map_id != whole.map_id || periodic || requested_ || !ordered;
  requested_ = false;
  if (!keyframe) {
    *sent = Frame(whole);
    // Both maps are ordered by id: one merge pass.
    const auto& before = last_->features;
    std::size_t b = 0;
    for (const auto& f : whole.features) {
      while (b < before.size() && before[b].id < f.id) delta->removed_ids.push_back(before[b++].id);
      if (b < before.size() && before[b].id == f.id) {
        if (!Same(before[b], f)) sent->features.push_back(f);
        ++b;
      } else {
        sent->features.push_back(f);
      }
    }
    for (; b < before.size(); ++b) delta->removed_ids.push_back(before[b].id);
    if (sent->features.size() + delta->removed_ids.size() < whole.features.size()) {
      delta->delta = true;
      delta->base_seq = last_->stamp.seq;
      delta->feature_count = static_cast<std::uint32_t>(whole.features.size());
      ++since_keyframe_;
      last_ = std::move(whole);
      return;
    }
    *delta = LocalMapDelta();
  }
  *sent = whole;
  since_keyframe_ = 0;
  // A map not ordered by id is never a delta's base.
  if (ordered) {
    last_ = std::move(whole);
  } else {
    last_.reset();
  }
}

LocalMapDecoder::Result LocalMapDecoder::Apply(const LocalMap& received,
                                               const LocalMapDelta& delta,
                                               LocalMap* whole) {
  if (!delta.delta) {
    if (whole != nullptr) *whole = received;
    // A repeated or older whole map of the map held (a replayed history) leaves it held.
    if (!current_ || current_->map_id != received.map_id ||
        current_->stamp.seq < received.stamp.seq) {
      current_ = received;
    }
    return Result::kWhole;
  }
  if (!current_ || current_->map_id != received.map_id || current_->stamp.seq != delta.base_seq) {
    return Result::kNoBase;
  }
  std::map<std::uint32_t, LocalMapFeature> by_id;
  for (const auto& f : current_->features) by_id[f.id] = f;
  for (const std::uint32_t id : delta.removed_ids) {
    if (by_id.erase(id) == 0) {
      current_.reset();
      return Result::kInconsistent;
    }
  }
  for (const auto& f : received.features) by_id[f.id] = f;
  if (by_id.size() != delta.feature_count) {
    current_.reset();
    return Result::kInconsistent;
  }
  LocalMap out = Frame(received);
  out.features.reserve(by_id.size());
  for (const auto& [id, f] : by_id) out.features.push_back(f);
  if (whole != nullptr) *whole = out;
  current_ = std::move(out);
  return Result::kApplied;
}

}  // namespace reloc
