#include "reloc/common/sequence.h"

namespace reloc {

SequenceTracker::Verdict SequenceTracker::Observe(std::uint64_t seq) {
  if (seq >= next_) {
    const Verdict verdict = seq == next_ ? Verdict::kNext : Verdict::kGap;
    missing_ += seq - next_;
    next_ = seq + 1;
    ++accepted_;
    return verdict;
  }
  if (accepted_ > 0 && seq + 1 == next_) {
    ++duplicates_;
    return Verdict::kDuplicate;
  }
  ++stale_;
  return Verdict::kStale;
}

}  // namespace reloc
