#include "reloc/common/lockstep.h"

#include <algorithm>

namespace reloc {

AckBook::AckBook(std::vector<std::string> expected_consumers)
    : expected_(std::move(expected_consumers)) {
  std::sort(expected_.begin(), expected_.end());
  expected_.erase(std::unique(expected_.begin(), expected_.end()), expected_.end());
  for (const auto& name : expected_) last_acked_[name] = -1;
}

void AckBook::Record(const std::string& consumer, std::uint64_t seq) {
  const auto it = last_acked_.find(consumer);
  if (it == last_acked_.end()) {
    ++unexpected_acks_;
    return;
  }
  if (seq > last_viewpoint_ || seq > static_cast<std::uint64_t>(INT64_MAX)) {
    ++acks_beyond_run_;
    return;
  }
  it->second = std::max(it->second, static_cast<std::int64_t>(seq));
}

bool AckBook::AllAcknowledged(std::uint64_t seq) const {
  return std::all_of(last_acked_.begin(), last_acked_.end(), [seq](const auto& entry) {
    return entry.second >= static_cast<std::int64_t>(seq);
  });
}

std::vector<std::string> AckBook::Missing(std::uint64_t seq) const {
  std::vector<std::string> missing;
  for (const auto& [name, last] : last_acked_) {
    if (last < static_cast<std::int64_t>(seq)) missing.push_back(name);
  }
  return missing;
}

std::optional<ResumePoint> FindResumePoint(const std::vector<std::string>& expected,
                                           const std::vector<HeardAck>& heard) {
  // run -> consumer -> latest viewpoint acknowledged
  std::map<std::uint64_t, std::map<std::string, std::uint64_t>> latest;
  for (const auto& ack : heard) {
    if (std::find(expected.begin(), expected.end(), ack.consumer) == expected.end()) continue;
    auto& seq = latest[ack.run_id][ack.consumer];
    seq = std::max(seq, ack.seq);
  }
  std::optional<ResumePoint> best;
  std::size_t best_consumers = 0;
  std::uint64_t best_furthest = 0;
  for (const auto& [run, consumers] : latest) {
    std::uint64_t furthest = 0;
    std::uint64_t least = UINT64_MAX;
    for (const auto& [name, seq] : consumers) {
      furthest = std::max(furthest, seq);
      least = std::min(least, seq);
    }
    if (!best || consumers.size() > best_consumers ||
        (consumers.size() == best_consumers && furthest > best_furthest)) {
      best = ResumePoint{run, least};
      best_consumers = consumers.size();
      best_furthest = furthest;
    }
  }
  return best;
}

}  // namespace reloc
