#pragma once
// What a stage's ViewpointPairer rejected or reordered: counted and logged, one line per sample.

#include <cstdint>

#include "reloc/common/viewpoint_pairer.h"

namespace reloc {

struct PairingCounters {
  std::uint64_t duplicates = 0;
  std::uint64_t stale = 0;
  std::uint64_t reordered = 0;

  // Records a verdict (kAccepted is not counted) of the sample `seq` of `stream`.
  void Count(PairVerdict verdict, const char* stream, std::uint64_t seq);
};

}  // namespace reloc
