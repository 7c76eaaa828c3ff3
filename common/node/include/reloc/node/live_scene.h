#pragma once
// What a subscriber that draws a run keeps of it (the recorder's visualization channels, the
// foxglove-bridge's): the global map put together from its parts, each robot's local map decoded
// from its deltas (asking SEIF for a whole one when it joined mid-run, KeyframeAsker), and the
// reloc::viz::Scene fed with the samples. Each On* returns the visualization messages the sample
// makes; with `viz` false it only decodes the local maps (and asks), and returns nothing.

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "EstimatePubSubTypes.h"
#include "GlobalMapPubSubTypes.h"
#include "GroundTruthPubSubTypes.h"
#include "LocalMapPubSubTypes.h"
#include "reloc/common/local_map_delta.h"
#include "reloc/node/keyframe_request.h"
#include "reloc/node/map_parts.h"
#include "reloc/viz/scene.h"

namespace reloc::dds {

class LiveScene {
 public:
  // `consumer`: who asks for whole local maps, for SEIF's log.
  LiveScene(Participant& participant, const std::string& consumer, bool viz);

  std::vector<viz::VizMessage> OnMapPart(const msg::GlobalMapPart& part);
  std::vector<viz::VizMessage> OnTruth(const msg::GroundTruth& truth);
  // Decodes the local map (a delta needs its base: asks for a whole one when it has none).
  void OnLocalMap(const msg::LocalMap& map);
  std::vector<viz::VizMessage> OnEstimate(const msg::Estimate& estimate);
  // A new run: forgets the local maps and the scene.
  void Reset();

 private:
  KeyframeAsker keyframes_;
  bool viz_;
  std::map<std::uint32_t, LocalMapDecoder> decoders_;  // by robot
  MapAssembler parts_;
  viz::Scene scene_;
};

}  // namespace reloc::dds
