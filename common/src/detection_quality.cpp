#include "reloc/eval/detection_quality.h"

namespace reloc::eval {

void DetectionQuality::Add(const GroundTruth& truth,
                           const std::vector<std::size_t>& emitted_indices) {
  ++viewpoints;
  for (const auto& r : truth.returns) {
    if (r.landmark_id >= 0) ++static_returns;
    if (r.object_id >= 0) ++moving_returns;
  }
  for (const std::size_t i : emitted_indices) {
    if (i >= truth.returns.size()) continue;
    ++emitted;
    if (truth.returns[i].landmark_id >= 0) ++emitted_static;
    if (truth.returns[i].object_id >= 0) ++moving_emitted;
  }
}

void DetectionQuality::Merge(const DetectionQuality& other) {
  viewpoints += other.viewpoints;
  emitted += other.emitted;
  emitted_static += other.emitted_static;
  static_returns += other.static_returns;
  moving_returns += other.moving_returns;
  moving_emitted += other.moving_emitted;
}

}  // namespace reloc::eval
