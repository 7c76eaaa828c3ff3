#include "reloc/evaluation/run_collation.h"

#include <utility>

namespace reloc::evaluation {

RunCollation::RunCollation(std::vector<std::string> schemes) : schemes_(std::move(schemes)) {
  for (const auto& s : schemes_) estimates_.emplace(s, SequenceTracker(1));
}

RunCollation::Verdict RunCollation::AddTruth(std::uint64_t seq, const Pose2& robot_in_world) {
  if (!robot_in_world.IsFinite()) {
    ++nonfinite_truths_;
    return Verdict::kNonFinite;
  }
  bool joined = false;
  if (truth_.accepted() == 0 && settled_ == 0 && seq > 1) {
    settled_ = seq - 1;
    truth_ = SequenceTracker(seq);
    for (auto& [name, tracker] : estimates_) tracker = SequenceTracker(seq);
    joined = true;
  }
  const auto verdict = truth_.Observe(seq);
  if (verdict == SequenceTracker::Verdict::kDuplicate ||
      verdict == SequenceTracker::Verdict::kStale) {
    return Verdict::kRepeat;
  }
  record_.AddTruth(seq, robot_in_world);
  ++arrived_[seq];
  if (joined) return Verdict::kJoined;
  return verdict == SequenceTracker::Verdict::kGap ? Verdict::kRecordedAfterGap
                                                   : Verdict::kRecorded;
}

RunCollation::Verdict RunCollation::AddEstimate(const std::string& scheme,
                                                const Estimate& estimate) {
  const auto tracker = estimates_.find(scheme);
  if (tracker == estimates_.end()) {
    ++not_asked_for_;
    return Verdict::kNotAskedFor;
  }
  if (estimate.valid &&
      !(estimate.global_from_local.IsFinite() && estimate.robot_in_global.IsFinite())) {
    ++nonfinite_estimates_;
    return Verdict::kNonFinite;
  }
  const auto verdict = tracker->second.Observe(estimate.stamp.seq);
  // A repeat (a restarted relocator resends a few) leaves the record as it was: the first stays.
  record_.AddEstimate(scheme, estimate);
  if (verdict == SequenceTracker::Verdict::kDuplicate ||
      verdict == SequenceTracker::Verdict::kStale) {
    return Verdict::kRepeat;
  }
  ++arrived_[estimate.stamp.seq];
  return verdict == SequenceTracker::Verdict::kGap ? Verdict::kRecordedAfterGap
                                                   : Verdict::kRecorded;
}

std::optional<RunCollation::Settled> RunCollation::Settle() {
  const std::uint64_t next = settled_ + 1;
  const auto it = arrived_.find(next);
  const bool complete = it != arrived_.end() && it->second >= 1 + schemes_.size();
  bool passed = truth_.next_expected() > next;
  for (const auto& [name, t] : estimates_) passed = passed && t.next_expected() > next;
  if (!complete && !passed) return std::nullopt;
  settled_ = next;
  if (it != arrived_.end()) arrived_.erase(it);
  return Settled{next, complete};
}

std::uint64_t RunCollation::missing(const std::string& scheme) const {
  const auto it = estimates_.find(scheme);
  return it == estimates_.end() ? 0 : it->second.missing();
}

bool RunCollation::clean() const {
  for (const auto& [name, t] : estimates_) {
    if (t.missing() > 0) return false;
  }
  return truth_.missing() == 0;
}

}  // namespace reloc::evaluation
