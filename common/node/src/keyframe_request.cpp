#include "reloc/node/keyframe_request.h"

#include <chrono>
#include <utility>

#include "reloc/node/topics.h"

namespace reloc::dds {

KeyframeAsker::KeyframeAsker(Participant& participant, std::string consumer)
    : writer_(participant, topics::kKeyframeRequest, QosPreset::kStream),
      consumer_(std::move(consumer)) {}

bool KeyframeAsker::CannotUse(const msg::LocalMap& m) {
  using Clock = std::chrono::steady_clock;
  const auto now = Clock::now();
  const auto [it, first] = unusable_.try_emplace(m.header().robot());
  Unusable& u = it->second;
  const bool again = u.since_asked + 1 >= kAskAgainEvery &&
                     std::chrono::duration<double>(now - u.asked_at).count() >= kAskAgainAfterS;
  ++u.since_asked;
  if (!first && !again) return false;
  u.since_asked = 0;
  u.asked_at = now;
  msg::KeyframeRequest request;
  request.header(m.header());
  request.map_id(m.map_id());
  request.consumer(consumer_);
  // A request is a hint: if it cannot go out now (a reader not acknowledging), the next unusable
  // local map asks again; the caller's thread is never held for long.
  const auto give_up = now + std::chrono::milliseconds(200);
  if (!writer_.Write(request, [&] { return Clock::now() < give_up; })) {
    return false;
  }
  ++asked_;
  return true;
}

}  // namespace reloc::dds
