#pragma once
// A local map sent as what changed: the mapper's LocalMapEncoder turns each whole map into a
// keyframe (the whole map) or a delta against the previous one (the features new or moved since,
// bit for bit, and the ids of those that left), and a consumer's LocalMapDecoder puts the whole
// map back together, identical to the one encoded. A keyframe goes out first, whenever the map
// starts over (another map_id), when a consumer asked for one (RequestKeyframe: it joined late or
// restarted; KeyframeRequest.idl), every `keyframe_every` maps if that is not 0, when a map's
// features are not ordered by id (a delta rebuilds the map in id order), and whenever a delta
// would carry as much as the map.

#include <cstdint>
#include <optional>
#include <vector>

#include "reloc/common/types.h"

namespace reloc {

struct LocalMapDelta {
  bool delta = false;          // false: the map is whole (a keyframe)
  std::uint64_t base_seq = 0;  // delta: the seq of the map it changes
  std::vector<std::uint32_t> removed_ids;
  std::uint32_t feature_count = 0;  // delta: features of the whole map
};

class LocalMapEncoder {
 public:
  // `keyframe_every`: a keyframe every that many maps besides the others (0: none).
  explicit LocalMapEncoder(std::uint32_t keyframe_every) : keyframe_every_(keyframe_every) {}

  // What to send for `whole` (kept as the next delta's base: pass it moved when done with it):
  // *sent holds the stamp, map_id, robot pose and observed ids, and every feature (keyframe) or
  // the new and moved ones (delta).
  void Encode(LocalMap whole, LocalMap* sent, LocalMapDelta* delta);
  // Forget the previous map: the next one is a keyframe.
  void Reset() { last_.reset(); }
  // The next map goes out whole (a consumer holds no base for the deltas).
  void RequestKeyframe() { requested_ = true; }

 private:
  std::uint32_t keyframe_every_;
  std::uint32_t since_keyframe_ = 0;
  bool requested_ = false;
  std::optional<LocalMap> last_;
};

class LocalMapDecoder {
 public:
  enum class Result {
    kWhole,         // a keyframe (one older than the map held, of the same map, is not held)
    kApplied,       // a delta, applied
    kNoBase,        // a delta whose base map is not the one held (joined late, a map lost):
                    // nothing until the next keyframe
    kInconsistent,  // a delta that removes an unknown feature or ends at another count: the
                    // held map is dropped, nothing until the next keyframe
  };

  // `received` and its delta fields as they came; *whole: the whole map (kWhole, kApplied), unless
  // `whole` is null (only the map held is brought up to date: a consumer that does not use it now).
  Result Apply(const LocalMap& received, const LocalMapDelta& delta, LocalMap* whole);
  // The newest whole map held (the last kWhole or kApplied one of its map), or null.
  const LocalMap* held() const { return current_ ? &*current_ : nullptr; }
  // Whether Apply gave the whole map.
  static bool Whole(Result r) { return r == Result::kWhole || r == Result::kApplied; }
  void Reset() { current_.reset(); }

 private:
  std::optional<LocalMap> current_;
};

}  // namespace reloc
