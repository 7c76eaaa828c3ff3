#include "reloc/common/lockstep.h"

#include <algorithm>
#include <set>

namespace reloc {

AckBook::AckBook(std::vector<std::string> expected_consumers)
    : expected_(std::move(expected_consumers)) {
  std::sort(expected_.begin(), expected_.end());
  expected_.erase(std::unique(expected_.begin(), expected_.end()), expected_.end());
  Fresh(robots_[1]);
}

AckBook::Robot& AckBook::Fresh(Robot& robot) const {
  robot.last_acked.clear();
  for (const auto& name : expected_) robot.last_acked[name] = -1;
  return robot;
}

void AckBook::set_robots(const std::map<std::uint32_t, std::uint64_t>& last_viewpoints) {
  robots_.clear();
  for (const auto& [robot, last] : last_viewpoints) Fresh(robots_[robot]).last_viewpoint = last;
}

void AckBook::set_last_viewpoint(std::uint32_t robot, std::uint64_t seq) {
  auto [it, added] = robots_.try_emplace(robot);
  if (added) Fresh(it->second);
  it->second.last_viewpoint = seq;
}

void AckBook::Take(Robot& robot, const std::string& consumer, std::uint64_t seq) {
  auto& last = robot.last_acked[consumer];
  last = std::max(last, static_cast<std::int64_t>(seq));
}

void AckBook::Record(const std::string& consumer, std::uint32_t robot, std::uint64_t seq) {
  if (std::find(expected_.begin(), expected_.end(), consumer) == expected_.end()) {
    ++unexpected_acks_;
    return;
  }
  if (robot == 0 && seq == 0) {
    for (auto& [id, r] : robots_) Take(r, consumer, 0);
    return;
  }
  const auto it = robots_.find(robot);
  if (it == robots_.end()) {
    ++unknown_robot_acks_;
    return;
  }
  if (seq > it->second.last_viewpoint || seq > static_cast<std::uint64_t>(INT64_MAX)) {
    ++acks_beyond_run_;
    return;
  }
  Take(it->second, consumer, seq);
}

bool AckBook::AllAcknowledged(std::uint32_t robot, std::uint64_t seq) const {
  const auto it = robots_.find(robot);
  if (it == robots_.end()) return false;
  const auto& acked = it->second.last_acked;
  return std::all_of(acked.begin(), acked.end(), [seq](const auto& entry) {
    return entry.second >= static_cast<std::int64_t>(seq);
  });
}

bool AckBook::AllReady() const {
  return std::all_of(robots_.begin(), robots_.end(), [this](const auto& entry) {
    return AllAcknowledged(entry.first, 0);
  });
}

std::vector<std::string> AckBook::Missing(std::uint32_t robot, std::uint64_t seq) const {
  std::vector<std::string> missing;
  const auto it = robots_.find(robot);
  if (it == robots_.end()) return expected_;
  for (const auto& [name, last] : it->second.last_acked) {
    if (last < static_cast<std::int64_t>(seq)) missing.push_back(name);
  }
  return missing;
}

std::vector<std::string> AckBook::MissingReady() const {
  std::set<std::string> missing;
  for (const auto& [robot, r] : robots_) {
    for (const auto& name : Missing(robot, 0)) missing.insert(name);
  }
  return {missing.begin(), missing.end()};
}

std::optional<ResumePoint> FindResumePoint(const std::vector<std::string>& expected,
                                           const std::vector<HeardAck>& heard) {
  struct Run {
    std::set<std::string> consumers;
    // robot -> consumer -> latest viewpoint acknowledged
    std::map<std::uint32_t, std::map<std::string, std::uint64_t>> latest;
  };
  std::map<std::uint64_t, Run> runs;
  for (const auto& ack : heard) {
    if (std::find(expected.begin(), expected.end(), ack.consumer) == expected.end()) continue;
    auto& run = runs[ack.run_id];
    run.consumers.insert(ack.consumer);
    if (ack.robot == 0) continue;  // a ready ack: on the run
    auto& seq = run.latest[ack.robot][ack.consumer];
    seq = std::max(seq, ack.seq);
  }
  // A consumer heard on the run but not of a robot has done nothing of it yet.
  for (auto& [id, run] : runs) {
    for (auto& [robot, consumers] : run.latest) {
      for (const auto& name : run.consumers) consumers.try_emplace(name, 0);
    }
  }
  std::optional<ResumePoint> best;
  std::size_t best_consumers = 0;
  std::uint64_t best_furthest = 0;
  for (const auto& [id, run] : runs) {
    ResumePoint point{id, {}};
    std::uint64_t furthest = 0;
    for (const auto& [robot, consumers] : run.latest) {
      std::uint64_t least = UINT64_MAX;
      for (const auto& [name, seq] : consumers) {
        furthest = std::max(furthest, seq);
        least = std::min(least, seq);
      }
      point.last_done[robot] = least;
    }
    if (!best || run.consumers.size() > best_consumers ||
        (run.consumers.size() == best_consumers && furthest > best_furthest)) {
      best = point;
      best_consumers = run.consumers.size();
      best_furthest = furthest;
    }
  }
  return best;
}

std::vector<HeardAck> ResumeAcks(const std::vector<std::string>& expected,
                                 const std::vector<HeardAck>& heard,
                                 const ResumePoint& point) {
  std::vector<HeardAck> acks;
  std::set<std::string> on_run;
  for (const auto& ack : heard) {
    if (ack.run_id != point.run_id) continue;
    acks.push_back(ack);
    on_run.insert(ack.consumer);
  }
  for (const auto& name : expected) {
    if (on_run.count(name) > 0) continue;
    for (const auto& [robot, last] : point.last_done) {
      acks.push_back(HeardAck{point.run_id, name, last, robot});
    }
  }
  return acks;
}

}  // namespace reloc
