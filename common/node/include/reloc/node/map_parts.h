#pragma once
// The global map on the wire: the latched global_map topic carries it as GlobalMapPart samples
// (idl/GlobalMap.idl), each at most kMaxPartLandmarks landmarks, so that a map of millions of
// landmarks (32 MB for 2 000 000) is no single sample. SplitMap cuts a map into parts;
// MapAssembler puts the parts of each run back together in any order and says when a map is
// whole. Every consumer of global_map (relocators, the recorder, the monitor) uses it.

#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "GlobalMap.h"
#include "reloc/common/types.h"

namespace reloc::dds {

// Landmarks per part by default: 256 kB of points, about 6 viewpoints' local maps of the long
// soak. The paper's map (about 4 000 landmarks) is one part; 2 000 000 are 123.
inline constexpr std::size_t kDefaultPartLandmarks = 16384;

// The map's landmarks in parts of at most `landmarks_per_part` (>= 1), in order; an empty map is
// one empty part. All parts carry the map's stamp and area.
std::vector<msg::GlobalMapPart> SplitMap(const GlobalMap& map,
                                         std::size_t landmarks_per_part = kDefaultPartLandmarks);

// Writes `map` in parts on `writer` (a dds::Writer of GlobalMapPart); the number of parts, or 0
// when a write failed (keep_trying turned false, a DDS error).
template <class PartWriter, class KeepTrying>
std::size_t WriteMap(PartWriter& writer,
                     const GlobalMap& map,
                     std::size_t landmarks_per_part,
                     const KeepTrying& keep_trying) {
  const std::vector<msg::GlobalMapPart> parts = SplitMap(map, landmarks_per_part);
  for (const auto& part : parts) {
    if (!writer.Write(part, keep_trying)) return 0;
  }
  return parts.size();
}

// Collects parts by run, in any order. A part that contradicts itself (its number beyond its
// count, landmarks beyond landmark_count, over sample_limits.h) is refused with the reason. A
// part that contradicts the parts held of its run (another part_count, landmark_count, area or
// stamp; the same number with other landmarks; landmarks that overlap another part's) is of a
// newer version of the map: the held parts are dropped and it starts the map again (counted,
// restarts). An identical repeat is ignored. Parts that end up whole in number but leave
// landmarks uncovered drop their map (refused). At most kRuns runs are held at a time (the one
// least recently added to is dropped for a new one).
class MapAssembler {
 public:
  static constexpr std::size_t kRuns = 4;

  // Empty when the part is held (or an identical repeat), else why it was refused.
  std::string Add(const msg::GlobalMapPart& part);
  // The whole map of `run_id` when every part has come (then forgotten), else nothing.
  std::optional<GlobalMap> TakeWhole(std::uint64_t run_id);
  // Parts held so far of `run_id`, and how many it has (0 when none is held).
  std::uint32_t parts_held(std::uint64_t run_id) const;
  std::uint32_t part_count(std::uint64_t run_id) const;

  std::uint64_t refused() const { return refused_; }
  std::uint64_t repeats() const { return repeats_; }
  std::uint64_t restarts() const { return restarts_; }
  const std::string& last_restart() const { return last_restart_; }  // why the latest happened

 private:
  struct Partial {
    msg::Header header;
    std::uint32_t part_count = 0;
    std::uint32_t landmark_count = 0;
    msg::Box2 mapped_area;
    // Held parts by number: their first landmark and their landmarks (memory grows with what
    // came, not with what a part claims the map holds).
    std::map<std::uint32_t, std::pair<std::uint32_t, std::vector<Eigen::Vector2d>>> held;
    std::uint64_t landmarks_held = 0;
    std::uint64_t arrival = 0;
  };

  std::string Refuse(std::string why) {
    ++refused_;
    return why;
  }

  std::map<std::uint64_t, Partial> runs_;
  std::uint64_t arrivals_ = 0;
  std::uint64_t refused_ = 0;
  std::uint64_t repeats_ = 0;
  std::uint64_t restarts_ = 0;
  std::string last_restart_;
};

}  // namespace reloc::dds
