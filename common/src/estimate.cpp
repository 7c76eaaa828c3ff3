#include "reloc/common/estimate.h"

namespace reloc {

const char* ToString(RelocationState state) {
  switch (state) {
    case RelocationState::kWaitingForMap:
      return "waiting-for-map";
    case RelocationState::kNoHypothesis:
      return "no-hypothesis";
    case RelocationState::kCandidate:
      return "candidate";
    case RelocationState::kRelocated:
      return "relocated";
  }
  return "unknown";
}

}  // namespace reloc
