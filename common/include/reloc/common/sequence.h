#pragma once
// Per-stream bookkeeping of viewpoint sequence numbers. Fast DDS drops a sample that fails to
// deserialize without telling the reader, so only the application's own sequence numbers reveal
// a gap: every consumer of a stream runs one tracker per stream and reports its counts.

#include <cstdint>

namespace reloc {

class SequenceTracker {
 public:
  enum class Verdict {
    kNext,       // the expected next sample
    kGap,        // newer than expected: samples in between are missing (counted in missing())
    kDuplicate,  // the same seq as the last accepted one
    kStale,      // older than the last accepted one
  };

  // `first_expected` is the seq of the first sample the stream should deliver.
  explicit SequenceTracker(std::uint64_t first_expected = 1) : next_(first_expected) {}

  // Classifies `seq`; kNext and kGap samples are accepted and advance the expectation.
  Verdict Observe(std::uint64_t seq);

  std::uint64_t accepted() const { return accepted_; }
  std::uint64_t missing() const { return missing_; }
  std::uint64_t duplicates() const { return duplicates_; }
  std::uint64_t stale() const { return stale_; }
  // The seq the next in-order sample should have.
  std::uint64_t next_expected() const { return next_; }

 private:
  std::uint64_t next_;
  std::uint64_t accepted_ = 0;
  std::uint64_t missing_ = 0;
  std::uint64_t duplicates_ = 0;
  std::uint64_t stale_ = 0;
};

}  // namespace reloc
