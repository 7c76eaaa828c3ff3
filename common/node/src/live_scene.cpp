#include "reloc/node/live_scene.h"

#include "reloc/node/convert.h"

namespace reloc::dds {

LiveScene::LiveScene(Participant& participant, const std::string& consumer, bool viz)
    : keyframes_(participant, consumer), viz_(viz) {}

std::vector<viz::VizMessage> LiveScene::OnMapPart(const msg::GlobalMapPart& part) {
  if (!viz_ || !parts_.Add(part).empty()) return {};
  if (auto map = parts_.TakeWhole(part.header().run_id())) return scene_.OnGlobalMap(*map);
  return {};
}

std::vector<viz::VizMessage> LiveScene::OnTruth(const msg::GroundTruth& truth) {
  if (!viz_) return {};
  return scene_.OnTruth(FromIdl(truth));
}

void LiveScene::OnLocalMap(const msg::LocalMap& m) {
  auto& decoder = decoders_[m.header().robot()];
  LocalMap whole;
  if (LocalMapDecoder::Whole(decoder.Apply(FromIdl(m), DeltaOf(m), viz_ ? &whole : nullptr))) {
    if (viz_) scene_.OnLocalMap(whole);
    keyframes_.Used(m.header().robot());
  } else {
    keyframes_.CannotUse(m);  // joined mid-run: SEIF sends a whole one
  }
}

std::vector<viz::VizMessage> LiveScene::OnEstimate(const msg::Estimate& e) {
  if (!viz_) return {};
  return scene_.OnEstimate(FromIdl(e), e.scheme());
}

void LiveScene::Reset() {
  decoders_.clear();
  scene_.Reset();
}

}  // namespace reloc::dds
