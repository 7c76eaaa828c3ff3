#pragma once
// What a stage accepts of one sample from a peer: bounds on its sequences, so that a malformed or
// hostile sample cannot make a stage hold, or spend time on, more than a real one could need. A
// sample over a bound is rejected whole (counted by the stage's RunFollower, logged).
//   returns per scan / features / ground truth   65536  (a scan of the paper world: ~50)
//   landmarks of a global map (recording 1)      2^20   (the paper's mapped area: ~4000)
//   landmarks of a global map part               2^16   (map_parts.h cuts 16384)
//   parts of a global map                        256    (a run's early samples: 256)
//   landmarks of a global map in parts           2^24   (the city-scale scenario: 2 * 10^6)
//   features of a local map                      2^20   (a 5000-viewpoint soak: ~10^4)
//   preference groups of an estimate             4096   (the paper: 10)
// Fast CDR already refuses a sequence longer than the payload that carries it (fuzzed:
// tests/fuzz/topics_fuzz.cpp), so these bound what a sample of legal size may hold.

#include <cstddef>
#include <string>

#include "Estimate.h"
#include "Features.h"
#include "GlobalMap.h"
#include "GroundTruth.h"
#include "LocalMap.h"
#include "Odometry.h"
#include "Scan.h"

namespace reloc::dds {

inline constexpr std::size_t kMaxReturns = 1u << 16;
inline constexpr std::size_t kMaxMapPoints = 1u << 20;
inline constexpr std::size_t kMaxPreferenceGroups = 1u << 12;
inline constexpr std::size_t kMaxPartLandmarks = 1u << 16;
inline constexpr std::size_t kMaxMapParts = 256;
inline constexpr std::size_t kMaxPartedMapPoints = kMaxPartLandmarks * kMaxMapParts;

namespace detail {
inline std::string Over(const char* field, std::size_t size, std::size_t limit) {
  return size > limit ? std::string(field) + " holds " + std::to_string(size) + " (at most " +
                            std::to_string(limit) + ")"
                      : std::string();
}
}  // namespace detail

// Why `sample` is over a bound (naming the field), or empty when it is within them.
inline std::string Oversized(const msg::Odometry&) { return {}; }
inline std::string Oversized(const msg::Scan& s) {
  return detail::Over("returns", s.returns().size(), kMaxReturns);
}
inline std::string Oversized(const msg::Features& s) {
  auto why = detail::Over("returns", s.returns().size(), kMaxReturns);
  return why.empty() ? detail::Over("scan_indices", s.scan_indices().size(), kMaxReturns) : why;
}
inline std::string Oversized(const msg::GroundTruth& s) {
  return detail::Over("returns", s.returns().size(), kMaxReturns);
}
inline std::string Oversized(const msg::GlobalMap& s) {
  return detail::Over("landmarks", s.landmarks().size(), kMaxMapPoints);
}
inline std::string Oversized(const msg::GlobalMapPart& s) {
  auto why = detail::Over("landmarks", s.landmarks().size(), kMaxPartLandmarks);
  if (why.empty()) why = detail::Over("part_count", s.part_count(), kMaxMapParts);
  return why.empty() ? detail::Over("landmark_count", s.landmark_count(), kMaxPartedMapPoints)
                     : why;
}
inline std::string Oversized(const msg::LocalMap& s) {
  auto why = detail::Over("features", s.features().size(), kMaxMapPoints);
  if (why.empty()) why = detail::Over("removed_ids", s.removed_ids().size(), kMaxMapPoints);
  if (why.empty()) why = detail::Over("feature_count", s.feature_count(), kMaxMapPoints);
  return why.empty() ? detail::Over("observed_ids", s.observed_ids().size(), kMaxMapPoints) : why;
}
inline std::string Oversized(const msg::Estimate& s) {
  auto why = detail::Over("group_sizes", s.group_sizes().size(), kMaxPreferenceGroups);
  return why.empty() ? detail::Over("group_draws", s.group_draws().size(), kMaxPreferenceGroups)
                     : why;
}

}  // namespace reloc::dds
