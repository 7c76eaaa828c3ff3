#pragma once
// Asking for a whole local map (idl/KeyframeRequest.idl). A consumer of the local map that holds
// no base for the deltas it gets (it joined late, restarted, or lost a map) asks for the robot's
// next local map whole: at the first local map it cannot use, and again once kAskAgainEvery more
// could not be used and kAskAgainAfterS passed (a request lost, or SEIF restarted in between; a
// late joiner's burst of the writer's history asks once). SEIF sends a local map whole only at a
// map's start and when asked, so what a late joiner waits is a viewpoint, not a period.

#include <chrono>
#include <cstdint>
#include <map>
#include <string>

#include "KeyframeRequestPubSubTypes.h"
#include "LocalMapPubSubTypes.h"
#include "reloc/node/endpoints.h"

namespace reloc::dds {

class KeyframeAsker {
 public:
  static constexpr std::uint64_t kAskAgainEvery = 8;
  static constexpr double kAskAgainAfterS = 1.0;

  // `consumer`: who asks, for SEIF's log.
  KeyframeAsker(Participant& participant, std::string consumer);

  // A local map `m` could not be used: asks when it is the first since the last usable one of
  // its robot, or kAskAgainEvery later. True when it asked.
  bool CannotUse(const msg::LocalMap& m);
  // One of `robot`'s local maps was used.
  void Used(std::uint32_t robot) { unusable_.erase(robot); }
  std::uint64_t asked() const { return asked_; }

 private:
  Writer<msg::KeyframeRequestPubSubType> writer_;
  std::string consumer_;
  struct Unusable {
    std::uint64_t since_asked = 0;  // local maps not used since the last request
    std::chrono::steady_clock::time_point asked_at;
  };
  std::map<std::uint32_t, Unusable> unusable_;  // by robot, since its last usable local map
  std::uint64_t asked_ = 0;
};

}  // namespace reloc::dds
