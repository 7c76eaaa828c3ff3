#include "reloc/node/ack_sender.h"

#include "reloc/node/shutdown.h"
#include "reloc/node/topics.h"

namespace reloc::dds {

AckSender::AckSender(Participant& participant, std::string consumer)
    : consumer_(std::move(consumer)), writer_(participant, topics::kAck, QosPreset::kStream) {}

void AckSender::Send(std::uint64_t run_id, std::uint32_t robot, std::uint64_t seq) {
  msg::Ack ack;
  ack.consumer(consumer_);
  ack.header().run_id(run_id);
  ack.header().robot(robot);
  ack.header().seq(seq);
  writer_.Write(ack, [] { return !ShutdownRequested(); });
}

}  // namespace reloc::dds
