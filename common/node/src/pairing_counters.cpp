#include "reloc/node/pairing_counters.h"

#include <spdlog/spdlog.h>

namespace reloc {

void PairingCounters::Count(PairVerdict verdict, const char* stream, std::uint64_t seq) {
  switch (verdict) {
    case PairVerdict::kAccepted:
      return;
    case PairVerdict::kDuplicate:
      ++duplicates;
      spdlog::warn("{} seq {}: duplicate", stream, seq);
      return;
    case PairVerdict::kStale:
      ++stale;
      spdlog::warn("{} seq {}: stale (already processed)", stream, seq);
      return;
    case PairVerdict::kReordered:
      ++reordered;
      spdlog::warn("{} seq {}: out of order (reordered)", stream, seq);
      return;
  }
}

}  // namespace reloc
