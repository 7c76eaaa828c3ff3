#include "reloc/detector/detector_node.h"

#include <spdlog/spdlog.h>

#include "FeaturesPubSubTypes.h"
#include "ScanPubSubTypes.h"
#include "reloc/detector/detector.h"
#include "reloc/node/convert.h"
#include "reloc/node/paired_stage.h"
#include "reloc/node/topics.h"

namespace reloc::detector {
namespace {

// The detector on the paired-stage skeleton: a scan and its odometry in, the static returns out.
// One per robot of a run.
class DetectorCore : public dds::PairedCore<Scan, msg::Features> {
 public:
  explicit DetectorCore(const config::Scenario& scenario)
      : detector_(scenario.detector(), scenario.laser()) {}

  std::optional<msg::Features> Handle(const Paired& viewpoint) override {
    if (viewpoint.complete()) {
      const Detection detection = detector_.Process(*viewpoint.odometry, *viewpoint.observation);
      if (detection.rejected > 0) {
        spdlog::warn("scan seq {}: {} invalid return(s) rejected (NaN, infinite or out of range)",
                     viewpoint.seq,
                     detection.rejected);
      }
      Features features;
      features.stamp = viewpoint.observation->stamp;
      features.max_range_m = viewpoint.observation->max_range_m;
      for (const std::size_t i : detection.static_indices) {
        features.returns.push_back(viewpoint.observation->returns[i]);
        features.scan_indices.push_back(static_cast<std::uint32_t>(i));
      }
      spdlog::debug("viewpoint {}: {} static, {} moving, {} held",
                    viewpoint.seq,
                    detection.static_indices.size(),
                    detection.moving,
                    detection.held);
      return ToIdl(features);
    }
    if (viewpoint.odometry) {
      spdlog::warn("viewpoint {}: scan never arrived; tracks moved by its odometry only",
                   viewpoint.seq);
      detector_.Coast(*viewpoint.odometry);
    } else {
      spdlog::warn("viewpoint {}: odometry never arrived; scan dropped and tracks reset",
                   viewpoint.seq);
      detector_.Reset();
    }
    return std::nullopt;
  }

  std::string Stats() const override {
    const auto& s = detector_.stats();
    return fmt::format(
        "returns {} -> static {}, moving {}, held {}; rejected: {} non-finite, {} out of range, "
        "{} bad odometry, {} empty scans",
        s.returns,
        s.emitted,
        s.moving,
        s.held,
        s.rejected_nonfinite,
        s.rejected_range,
        s.rejected_odometry,
        s.empty_scans);
  }

 private:
  LandmarkDetector detector_;
};

}  // namespace

int RunDetectorNode(const DetectorNodeOptions& options) {
  spdlog::info(
      "landmark-detector '{}': min_sightings {}, speed threshold {} m/s, gating {} m, "
      "track lifetime {} viewpoints",
      options.stage.name,
      options.scenario.detector().min_sightings(),
      options.scenario.detector().speed_threshold_mps(),
      options.scenario.detector().gating_distance_m(),
      options.scenario.detector().track_lifetime_viewpoints());
  dds::PairedStage<msg::ScanPubSubType, Scan, msg::FeaturesPubSubType> stage(
      options.stage,
      options.common,
      {topics::kScan, "scans", topics::kFeatures, "viewpoints"},
      [&](std::uint32_t) { return std::make_unique<DetectorCore>(options.scenario); });
  return stage.Run();
}

}  // namespace reloc::detector
