#include "reloc/node/lockstep_gate.h"

#include <spdlog/spdlog.h>

#include "reloc/node/health.h"
#include "reloc/node/shutdown.h"
#include "reloc/node/topics.h"

namespace reloc::dds {

LockstepGate::LockstepGate(Participant& participant,
                           std::vector<std::string> consumers,
                           double warn_after_s)
    : acks_(participant, topics::kAck, QosPreset::kStream, &wakeup_),
      book_(std::move(consumers)),
      warn_after_(std::chrono::duration_cast<std::chrono::steady_clock::duration>(
          std::chrono::duration<double>(warn_after_s))) {}

bool LockstepGate::Await(std::uint64_t seq) {
  using Clock = std::chrono::steady_clock;
  auto warn_at = Clock::now() + warn_after_;
  std::vector<msg::Ack> got;
  while (true) {
    got.clear();
    acks_.Take(&got);
    for (const auto& ack : got) {
      if (ack.header().run_id() == run_id_) book_.Record(ack.consumer(), ack.header().seq());
    }
    if (book_.acks_beyond_run() > 0 && !beyond_logged_) {
      spdlog::warn(
          "lockstep: an acknowledgement of a viewpoint beyond the run's last ignored (further "
          "ones counted)");
      beyond_logged_ = true;
    }
    if (book_.AllAcknowledged(seq)) return true;
    if (ShutdownRequested()) return false;
    if (Clock::now() >= warn_at) {
      spdlog::warn(
          "lockstep: viewpoint {} still waits for: {}", seq, fmt::join(book_.Missing(seq), ", "));
      warn_at = Clock::now() + warn_after_;
    }
    Heartbeat();
    wakeup_.WaitFor(std::chrono::milliseconds(200));
  }
}

}  // namespace reloc::dds
