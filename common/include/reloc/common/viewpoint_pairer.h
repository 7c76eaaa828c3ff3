#pragma once
// Pairs the odometry and the scan (or the features, same core type) of each viewpoint by seq, for
// a stage that needs both. The streams are reliable and ordered, but a stage must survive bad
// input without losing a valid viewpoint:
// - a part whose seq was already received (duplicate) or already released (stale) is rejected;
// - parts that arrive out of order on their stream are put back in seq order (reordered): after a
// gap
//   in seq, the next viewpoint is held until the missing ones arrive or it has waited timeout_s
//   (seq counts from 1, so a consumer that joins mid-run waits the timeout once);
// - a viewpoint whose other part never arrives is released incomplete once it has waited
//   timeout_s; later viewpoints wait behind it, so that nothing is released out of order. (A later
//   complete viewpoint proves nothing: with reordering, the missing part may still be on its way.)
// Time is passed in by the caller (seconds on any monotonic clock), so this is deterministic.

#include <cstdint>
#include <map>
#include <optional>
#include <vector>

#include "reloc/common/types.h"

namespace reloc {

struct PairedViewpoint {
  std::uint64_t seq = 0;
  std::optional<OdometryStep> odometry;
  std::optional<Scan> scan;
  bool complete() const { return odometry.has_value() && scan.has_value(); }
};

class ViewpointPairer {
 public:
  enum class Verdict { kAccepted, kReordered, kDuplicate, kStale };

  explicit ViewpointPairer(double timeout_s) : timeout_s_(timeout_s) {}

  Verdict AddOdometry(OdometryStep odometry, double now_s);
  Verdict AddScan(Scan scan, double now_s);

  // Viewpoints ready to process, in seq order (see the rules above).
  std::vector<PairedViewpoint> Release(double now_s);

  // Forgets everything pending and the last released seq (a new run).
  void Reset();

  std::size_t pending() const { return pending_.size(); }
  std::uint64_t last_released() const { return last_released_; }

 private:
  struct Entry {
    PairedViewpoint viewpoint;
    double first_seen_s = 0.0;
  };
  Verdict Classify(std::uint64_t seq, bool duplicate_part, std::uint64_t highest_of_stream) const;
  Entry& EntryFor(std::uint64_t seq, double now_s);

  double timeout_s_;
  std::map<std::uint64_t, Entry> pending_;
  std::uint64_t last_released_ = 0;
  // Highest seq seen per stream: order is defined within a stream, not across the two.
  std::uint64_t highest_odometry_ = 0;
  std::uint64_t highest_scan_ = 0;
};

}  // namespace reloc
