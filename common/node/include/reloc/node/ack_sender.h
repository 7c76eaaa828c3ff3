#pragma once
// A lockstep consumer's acknowledgements: "`consumer` has finished viewpoint seq of robot `robot`
// of run run_id" (seq 0: ready; robot 0 with seq 0: ready for every robot of the run). Every
// stage that a lockstep source waits for sends them through this.

#include <chrono>
#include <string>

#include "AckPubSubTypes.h"
#include "reloc/node/endpoints.h"

namespace reloc::dds {

class AckSender {
 public:
  AckSender(Participant& participant, std::string consumer);

  // Blocks while the writer's history is full, until written or shutdown is requested.
  void Send(std::uint64_t run_id, std::uint32_t robot, std::uint64_t seq);
  // Ready (seq 0) for every robot of the run.
  void SendReady(std::uint64_t run_id) { Send(run_id, 0, 0); }
  bool WaitForAcknowledgments(std::chrono::milliseconds timeout) {
    return writer_.WaitForAcknowledgments(timeout);
  }
  const std::string& consumer() const { return consumer_; }

 private:
  std::string consumer_;
  Writer<msg::AckPubSubType> writer_;
};

}  // namespace reloc::dds
