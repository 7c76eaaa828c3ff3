#pragma once
// The book a lockstep producer keeps of its consumers' acknowledgements: a robot's viewpoint t+1
// may go out only when every expected consumer has acknowledged that robot's t. Each robot of a
// run goes at its own pace. Plain data, no middleware, no clock.

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace reloc {

class AckBook {
 public:
  // A book of robot 1 alone, with no bound on its viewpoints, until set_robots says otherwise.
  explicit AckBook(std::vector<std::string> expected_consumers);

  // The run's robots and each one's last viewpoint (its viewpoint count): forgets every record.
  void set_robots(const std::map<std::uint32_t, std::uint64_t>& last_viewpoints);
  // One robot's last viewpoint, the others kept as they are (a robot not in the book is added).
  void set_last_viewpoint(std::uint32_t robot, std::uint64_t seq);

  // Records that `consumer` finished viewpoint `seq` of `robot` (seq 0: ready; robot 0 with seq
  // 0: ready for every robot). Acknowledgements from consumers that are not expected are ignored
  // and counted; so are those of a robot the run does not have, and those of a viewpoint beyond
  // the robot's last (a malformed ack would otherwise let the source run ahead of its consumers
  // for the rest of the run). A seq between the newest published and the last is taken:
  // consumers of a restarted source are legitimately ahead of it. An older seq never lowers the
  // record.
  void Record(const std::string& consumer, std::uint32_t robot, std::uint64_t seq);

  // True when every expected consumer has acknowledged `seq` of `robot` or later.
  bool AllAcknowledged(std::uint32_t robot, std::uint64_t seq) const;
  // True when every expected consumer is ready for every robot.
  bool AllReady() const;
  // Expected consumers that have not acknowledged `seq` of `robot` yet, in name order.
  std::vector<std::string> Missing(std::uint32_t robot, std::uint64_t seq) const;
  // Expected consumers not ready for some robot, in name order.
  std::vector<std::string> MissingReady() const;

  const std::vector<std::string>& expected() const { return expected_; }
  std::uint64_t unexpected_acks() const { return unexpected_acks_; }
  std::uint64_t acks_beyond_run() const { return acks_beyond_run_; }
  std::uint64_t unknown_robot_acks() const { return unknown_robot_acks_; }

 private:
  struct Robot {
    std::uint64_t last_viewpoint = static_cast<std::uint64_t>(INT64_MAX);
    std::map<std::string, std::int64_t> last_acked;  // -1: nothing heard yet
  };
  Robot& Fresh(Robot& robot) const;
  static void Take(Robot& robot, const std::string& consumer, std::uint64_t seq);

  std::vector<std::string> expected_;
  std::map<std::uint32_t, Robot> robots_;
  std::uint64_t unexpected_acks_ = 0;
  std::uint64_t acks_beyond_run_ = 0;
  std::uint64_t unknown_robot_acks_ = 0;
};

// One acknowledgement heard: `consumer` finished viewpoint `seq` of `robot` of run `run_id`.
struct HeardAck {
  std::uint64_t run_id = 0;
  std::string consumer;
  std::uint64_t seq = 0;
  std::uint32_t robot = 1;
};

// Where a restarted lockstep source picks up: the run its consumers are on and, per robot, the
// last viewpoint each of them has finished.
struct ResumePoint {
  std::uint64_t run_id = 0;
  std::map<std::uint32_t, std::uint64_t> last_done;  // robot -> the source publishes from +1
};

// From the acknowledgements a restarted source hears (the consumers' writers keep their latest
// ones for late joiners): the run most expected consumers acknowledged (ties: the one acknowledged
// furthest), and per robot the smallest of the expected consumers' latest viewpoints in it (one
// heard on the run but not of that robot has done none of it). A consumer not heard (not running,
// or on another run) does not hold the others back: it takes what it gets when it joins, as after
// any restart. std::nullopt when no expected consumer was heard.
std::optional<ResumePoint> FindResumePoint(const std::vector<std::string>& expected,
                                           const std::vector<HeardAck>& heard);

// What a resumed source's AckBook starts from: every heard acknowledgement of the point's run,
// and, for each expected consumer not heard on it, the point itself. The viewpoints up to the
// point went out with the killed source: a consumer killed too (not heard) starts again on the
// resumed source's viewpoints and could never acknowledge the point's, so waiting for that would
// stall the run for good (scripts/soak --mrclam 3: source, SEIF and detector killed within 3 s).
std::vector<HeardAck> ResumeAcks(const std::vector<std::string>& expected,
                                 const std::vector<HeardAck>& heard,
                                 const ResumePoint& point);

}  // namespace reloc
