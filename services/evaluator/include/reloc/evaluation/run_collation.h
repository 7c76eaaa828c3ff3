#pragma once
// The evaluator's bookkeeping of one run: ground truth and each asked-for relocator's estimates,
// collated by viewpoint into a RunRecord, and which viewpoints are settled (may be acknowledged to
// a lockstep source): in order, each once its truth and every estimate have arrived, or once every
// stream has delivered a later viewpoint (streams are reliable and ordered, so a gap stays a gap;
// it is counted as missing). Rejected and counted: non-finite poses, estimates of schemes not
// asked for, repeated and older samples. Joined mid-run (the first truth is past viewpoint 1, a
// restart past the writers' history): the record starts there.

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "reloc/common/estimate.h"
#include "reloc/common/se2.h"
#include "reloc/common/sequence.h"
#include "reloc/evaluation/run_record.h"

namespace reloc::evaluation {

class RunCollation {
 public:
  enum class Verdict {
    kRecorded,
    kRecordedAfterGap,  // recorded; samples before it never came (counted as missing)
    kJoined,            // recorded, the first truth: the record starts at its viewpoint
    kRepeat,            // a repeated or older sample: the record keeps the first
    kNonFinite,         // rejected: a non-finite truth, or a valid estimate with a non-finite pose
    kNotAskedFor,       // rejected: an estimate of another scheme
  };

  explicit RunCollation(std::vector<std::string> schemes);

  Verdict AddTruth(std::uint64_t seq, const Pose2& robot_in_world);
  Verdict AddEstimate(const std::string& scheme, const Estimate& estimate);

  struct Settled {
    std::uint64_t seq;
    bool complete;  // false: recorded without the samples that never came
  };
  // The next viewpoint to settle, if it can be now.
  std::optional<Settled> Settle();
  // Viewpoints settled so far (the last one's seq).
  std::uint64_t settled() const { return settled_; }

  const RunRecord& record() const { return record_; }
  const std::vector<std::string>& schemes() const { return schemes_; }
  std::uint64_t truth_missing() const { return truth_.missing(); }
  // Estimates of `scheme` that never came (gaps in its stream).
  std::uint64_t missing(const std::string& scheme) const;
  // Every truth and every asked-for estimate up to the newest of each arrived.
  bool clean() const;

  std::uint64_t nonfinite_truths() const { return nonfinite_truths_; }
  std::uint64_t nonfinite_estimates() const { return nonfinite_estimates_; }
  std::uint64_t not_asked_for() const { return not_asked_for_; }
  std::uint64_t repeated_truths() const { return truth_.duplicates() + truth_.stale(); }

 private:
  std::vector<std::string> schemes_;
  RunRecord record_;
  SequenceTracker truth_{1};
  std::map<std::string, SequenceTracker> estimates_;
  std::map<std::uint64_t, std::size_t> arrived_;  // viewpoint -> truth + estimates arrived
  std::uint64_t settled_ = 0;
  std::uint64_t nonfinite_truths_ = 0;
  std::uint64_t nonfinite_estimates_ = 0;
  std::uint64_t not_asked_for_ = 0;
};

}  // namespace reloc::evaluation
