#pragma once
// Detector quality against ground truth (evaluation only: algorithm stages never link this).
// precision = emitted returns that are static landmarks / all emitted returns
// recall    = static-landmark returns emitted / all static-landmark returns
// A landmark that moved before the map was made is static now: it counts as a static landmark.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "reloc/common/types.h"

namespace reloc::eval {

struct DetectionQuality {
  std::uint64_t viewpoints = 0;
  std::uint64_t emitted = 0;
  std::uint64_t emitted_static = 0;
  std::uint64_t static_returns = 0;
  std::uint64_t moving_returns = 0;
  std::uint64_t moving_emitted = 0;

  // One viewpoint: its ground truth and the indices (into its scan) the detector emitted.
  void Add(const GroundTruth& truth, const std::vector<std::size_t>& emitted_indices);
  void Merge(const DetectionQuality& other);

  double precision() const {
    return emitted == 0 ? 1.0 : static_cast<double>(emitted_static) / static_cast<double>(emitted);
  }
  double recall() const {
    return static_returns == 0
               ? 1.0
               : static_cast<double>(emitted_static) / static_cast<double>(static_returns);
  }
  // Share of moving-object returns that got through.
  double moving_leak() const {
    return moving_returns == 0
               ? 0.0
               : static_cast<double>(moving_emitted) / static_cast<double>(moving_returns);
  }
};

}  // namespace reloc::eval
