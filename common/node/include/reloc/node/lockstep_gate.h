#pragma once
// The source side of lockstep: the ack topic and who has acknowledged what. A source publishes
// viewpoint t+1 only once Await(t) returned true, i.e. every expected consumer acknowledged t of
// this run; seq 0 is "ready". The source node and the player's local-map mode share it.

#include <chrono>
#include <cstdint>
#include <string>
#include <vector>

#include "AckPubSubTypes.h"
#include "reloc/common/lockstep.h"
#include "reloc/node/endpoints.h"
#include "reloc/node/participant.h"

namespace reloc::dds {

class LockstepGate {
 public:
  // `warn_after_s`: how often a wait logs the consumers still missing.
  LockstepGate(Participant& participant, std::vector<std::string> consumers, double warn_after_s);

  // The run whose acknowledgements count, and its viewpoint count (acks beyond it are refused).
  void set_run(std::uint64_t run_id, std::uint32_t viewpoint_count) {
    run_id_ = run_id;
    book_.set_last_viewpoint(viewpoint_count);
  }
  // Waits until every expected consumer acknowledged `seq` of the run (acks of other runs are
  // ignored); false on shutdown.
  bool Await(std::uint64_t seq);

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
};

}  // namespace reloc::dds
