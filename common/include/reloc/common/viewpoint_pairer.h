#pragma once
// Pairs the odometry and the observation (a scan for the detector, features for SEIF) of each
// viewpoint by seq, for a stage that needs both. The streams are reliable and ordered, but a stage
// must survive bad input without losing a valid viewpoint:
// - a part whose seq was already received (duplicate) or already released (stale) is rejected;
// - parts that arrive out of order on their stream are put back in seq order (reordered): after a
// gap
//   in seq, the next viewpoint is held until the missing ones arrive or it has waited timeout_s
//   (seq counts from 1, so a consumer that joins mid-run waits the timeout once);
// - a viewpoint whose other part never arrives is released incomplete once it has waited
//   timeout_s; later viewpoints wait behind it, so that nothing is released out of order. (A later
//   complete viewpoint proves nothing: with reordering, the missing part may still be on its way.)
// Time is passed in by the caller (seconds on any monotonic clock), so this is deterministic.

#include <algorithm>
#include <cstdint>
#include <map>
#include <optional>
#include <vector>

#include "reloc/common/types.h"

namespace reloc {

// What a pairer said of one sample.
enum class PairVerdict { kAccepted, kReordered, kDuplicate, kStale };

template <class Observation>
struct PairedViewpoint {
  std::uint64_t seq = 0;
  std::optional<OdometryStep> odometry;
  std::optional<Observation> observation;
  bool complete() const { return odometry.has_value() && observation.has_value(); }
};

template <class Observation>
class ViewpointPairer {
 public:
  using Verdict = PairVerdict;
  using Paired = PairedViewpoint<Observation>;

  explicit ViewpointPairer(double timeout_s) : timeout_s_(timeout_s) {}

  Verdict AddOdometry(OdometryStep odometry, double now_s) {
    const auto seq = odometry.stamp.seq;
    const auto it = pending_.find(seq);
    const Verdict verdict = Classify(
        seq, it != pending_.end() && it->second.viewpoint.odometry.has_value(), highest_odometry_);
    if (verdict == Verdict::kDuplicate || verdict == Verdict::kStale) return verdict;
    highest_odometry_ = std::max(highest_odometry_, seq);
    EntryFor(seq, now_s).viewpoint.odometry = std::move(odometry);
    return verdict;
  }

  Verdict AddObservation(Observation observation, double now_s) {
    const auto seq = observation.stamp.seq;
    const auto it = pending_.find(seq);
    const Verdict verdict =
        Classify(seq,
                 it != pending_.end() && it->second.viewpoint.observation.has_value(),
                 highest_observation_);
    if (verdict == Verdict::kDuplicate || verdict == Verdict::kStale) return verdict;
    highest_observation_ = std::max(highest_observation_, seq);
    EntryFor(seq, now_s).viewpoint.observation = std::move(observation);
    return verdict;
  }

  // Viewpoints ready to process, in seq order (see the rules above).
  std::vector<Paired> Release(double now_s) {
    std::vector<Paired> out;
    while (!pending_.empty()) {
      auto front = pending_.begin();
      // Viewpoints before this one never arrived (yet): wait for them up to the timeout.
      const bool gap = front->first > last_released_ + 1;
      const bool complete = front->second.viewpoint.complete();
      const bool expired = now_s - front->second.first_seen_s >= timeout_s_;
      if (!expired && (gap || !complete)) break;
      last_released_ = front->first;
      out.push_back(std::move(front->second.viewpoint));
      pending_.erase(front);
    }
    return out;
  }

  // Forgets everything pending and the last released seq (a new run).
  void Reset() {
    pending_.clear();
    last_released_ = 0;
    highest_odometry_ = 0;
    highest_observation_ = 0;
  }

  std::size_t pending() const { return pending_.size(); }
  std::uint64_t last_released() const { return last_released_; }

 private:
  struct Entry {
    Paired viewpoint;
    double first_seen_s = 0.0;
  };

  Verdict Classify(std::uint64_t seq, bool duplicate_part, std::uint64_t highest_of_stream) const {
    if (seq <= last_released_) return Verdict::kStale;
    if (duplicate_part) return Verdict::kDuplicate;
    return seq < highest_of_stream ? Verdict::kReordered : Verdict::kAccepted;
  }

  Entry& EntryFor(std::uint64_t seq, double now_s) {
    auto [it, inserted] = pending_.try_emplace(seq);
    if (inserted) {
      it->second.viewpoint.seq = seq;
      it->second.first_seen_s = now_s;
    }
    return it->second;
  }

  double timeout_s_;
  std::map<std::uint64_t, Entry> pending_;
  std::uint64_t last_released_ = 0;
  // Highest seq seen per stream: order is defined within a stream, not across the two.
  std::uint64_t highest_odometry_ = 0;
  std::uint64_t highest_observation_ = 0;
};

}  // namespace reloc
