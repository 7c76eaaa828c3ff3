#include "reloc/common/viewpoint_pairer.h"

#include <algorithm>

namespace reloc {

ViewpointPairer::Verdict ViewpointPairer::Classify(std::uint64_t seq,
                                                   bool duplicate_part,
                                                   std::uint64_t highest_of_stream) const {
  if (seq <= last_released_) return Verdict::kStale;
  if (duplicate_part) return Verdict::kDuplicate;
  return seq < highest_of_stream ? Verdict::kReordered : Verdict::kAccepted;
}

ViewpointPairer::Entry& ViewpointPairer::EntryFor(std::uint64_t seq, double now_s) {
  auto [it, inserted] = pending_.try_emplace(seq);
  if (inserted) {
    it->second.viewpoint.seq = seq;
    it->second.first_seen_s = now_s;
  }
  return it->second;
}

ViewpointPairer::Verdict ViewpointPairer::AddOdometry(OdometryStep odometry, double now_s) {
  const auto seq = odometry.stamp.seq;
  const auto it = pending_.find(seq);
  const Verdict verdict = Classify(
      seq, it != pending_.end() && it->second.viewpoint.odometry.has_value(), highest_odometry_);
  if (verdict == Verdict::kDuplicate || verdict == Verdict::kStale) return verdict;
  highest_odometry_ = std::max(highest_odometry_, seq);
  EntryFor(seq, now_s).viewpoint.odometry = std::move(odometry);
  return verdict;
}

ViewpointPairer::Verdict ViewpointPairer::AddScan(Scan scan, double now_s) {
  const auto seq = scan.stamp.seq;
  const auto it = pending_.find(seq);
  const Verdict verdict =
      Classify(seq, it != pending_.end() && it->second.viewpoint.scan.has_value(), highest_scan_);
  if (verdict == Verdict::kDuplicate || verdict == Verdict::kStale) return verdict;
  highest_scan_ = std::max(highest_scan_, seq);
  EntryFor(seq, now_s).viewpoint.scan = std::move(scan);
  return verdict;
}

std::vector<PairedViewpoint> ViewpointPairer::Release(double now_s) {
  std::vector<PairedViewpoint> out;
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

void ViewpointPairer::Reset() {
  pending_.clear();
  last_released_ = 0;
  highest_odometry_ = 0;
  highest_scan_ = 0;
}

}  // namespace reloc
