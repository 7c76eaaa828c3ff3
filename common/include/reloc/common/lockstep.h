#pragma once
// The book a lockstep producer keeps of its consumers' acknowledgements: viewpoint t+1 may go out
// only when every expected consumer has acknowledged t. Plain data, no middleware, no clock.

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace reloc {

class AckBook {
 public:
  explicit AckBook(std::vector<std::string> expected_consumers);

  // Records that `consumer` finished viewpoint `seq` (0: ready). Acknowledgements from consumers
  // that are not expected are ignored and counted; so are those of a viewpoint beyond the run's
  // last (set_last_viewpoint; a malformed ack would otherwise let the source run ahead of its
  // consumers for the rest of the run). A seq between the newest published and the last is
  // taken: consumers of a restarted source are legitimately ahead of it. An older seq never
  // lowers the record.
  void Record(const std::string& consumer, std::uint64_t seq);
  // The run's last viewpoint (its viewpoint count; no bound until set).
  void set_last_viewpoint(std::uint64_t seq) { last_viewpoint_ = seq; }

  // True when every expected consumer has acknowledged `seq` or later.
  bool AllAcknowledged(std::uint64_t seq) const;
  // Expected consumers that have not acknowledged `seq` yet, in name order.
  std::vector<std::string> Missing(std::uint64_t seq) const;

  const std::vector<std::string>& expected() const { return expected_; }
  std::uint64_t unexpected_acks() const { return unexpected_acks_; }
  std::uint64_t acks_beyond_run() const { return acks_beyond_run_; }

 private:
  std::vector<std::string> expected_;
  std::map<std::string, std::int64_t> last_acked_;  // -1: nothing heard yet
  std::uint64_t unexpected_acks_ = 0;
  std::uint64_t acks_beyond_run_ = 0;
  std::uint64_t last_viewpoint_ = static_cast<std::uint64_t>(INT64_MAX);
};

// One acknowledgement heard: `consumer` finished viewpoint `seq` of run `run_id`.
struct HeardAck {
  std::uint64_t run_id = 0;
  std::string consumer;
  std::uint64_t seq = 0;
};

// Where a restarted lockstep source picks up: the run its consumers are on and the last viewpoint
// each of them has finished.
struct ResumePoint {
  std::uint64_t run_id = 0;
  std::uint64_t last_done = 0;  // the source publishes from last_done + 1
};

// From the acknowledgements a restarted source hears (the consumers' writers keep their latest
// ones for late joiners): the run most expected consumers acknowledged (ties: the one acknowledged
// furthest), and the smallest of the expected consumers' latest viewpoints in it. A consumer not
// heard (not running, or on another run) does not hold the others back: it takes what it gets
// when it joins, as after any restart. std::nullopt when no expected consumer was heard.
std::optional<ResumePoint> FindResumePoint(const std::vector<std::string>& expected,
                                           const std::vector<HeardAck>& heard);

}  // namespace reloc
