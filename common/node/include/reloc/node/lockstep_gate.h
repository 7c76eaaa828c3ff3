#pragma once
// The source side of lockstep: the ack topic and who has acknowledged what. A source publishes a
// robot's viewpoint t+1 only once every expected consumer acknowledged that robot's t of this run
// (Await, or Acknowledged after Poll); seq 0 is "ready". Each robot goes at its own pace. The
// source node and the player's local-map mode share it.

#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "AckPubSubTypes.h"
#include "reloc/common/lockstep.h"
#include "reloc/node/endpoints.h"
#include "reloc/node/wakeup.h"

namespace reloc::dds {

class LockstepGate {
 public:
  // `warn_after_s`: how often a wait logs the consumers still missing.
  LockstepGate(Participant& participant, std::vector<std::string> consumers, double warn_after_s);

  // The run whose acknowledgements count, its robots and each one's viewpoint count (acks of
  // another robot, or beyond a robot's last viewpoint, are refused).
  void set_run(std::uint64_t run_id, const std::map<std::uint32_t, std::uint32_t>& robots);
  // Takes the acknowledgements that came into the book (those of other runs are ignored).
  void Poll();
  // After Poll: every expected consumer acknowledged `seq` of `robot`.
  bool Acknowledged(std::uint32_t robot, std::uint64_t seq) const {
    return book_.AllAcknowledged(robot, seq);
  }
  // Waits until every expected consumer acknowledged `seq` of `robot`; false on shutdown.
  bool Await(std::uint32_t robot, std::uint64_t seq);
  // Waits until every expected consumer is ready for every robot; false on shutdown.
  bool AwaitReady();
  // Polls until `done()`, logging `missing()` every warn_after_s and waking for new
  // acknowledgements; false on shutdown.
  bool AwaitUntil(const std::function<bool()>& done, const std::function<std::string()>& missing);

  AckBook& book() { return book_; }
  Reader<msg::AckPubSubType>& acks() { return acks_; }
  Wakeup& wakeup() { return wakeup_; }

 private:
  Wakeup wakeup_;
  Reader<msg::AckPubSubType> acks_;
  AckBook book_;
  std::chrono::steady_clock::duration warn_after_;
  std::uint64_t run_id_ = 0;
  bool beyond_logged_ = false;
  bool unknown_logged_ = false;
};

}  // namespace reloc::dds
