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

void LockstepGate::set_run(std::uint64_t run_id,
                           const std::map<std::uint32_t, std::uint32_t>& robots) {
  run_id_ = run_id;
  std::map<std::uint32_t, std::uint64_t> last;
  for (const auto& [robot, count] : robots) last[robot] = count;
  book_.set_robots(last);
}

void LockstepGate::Poll() {
  std::vector<msg::Ack> got;
  acks_.Take(&got);
  for (const auto& ack : got) {
    if (ack.header().run_id() == run_id_) {
      book_.Record(ack.consumer(), ack.header().robot(), ack.header().seq());
    }
  }
  if (book_.acks_beyond_run() > 0 && !beyond_logged_) {
    spdlog::warn(
        "lockstep: an acknowledgement of a viewpoint beyond its robot's last ignored (further "
        "ones counted)");
    beyond_logged_ = true;
  }
  if (book_.unknown_robot_acks() > 0 && !unknown_logged_) {
    spdlog::warn(
        "lockstep: an acknowledgement of a robot the run does not have ignored (further ones "
        "counted)");
    unknown_logged_ = true;
  }
}

bool LockstepGate::AwaitUntil(const std::function<bool()>& done,
                              const std::function<std::string()>& missing) {
  using Clock = std::chrono::steady_clock;
  auto warn_at = Clock::now() + warn_after_;
  while (true) {
    Poll();
    if (done()) return true;
    if (ShutdownRequested()) return false;
    if (Clock::now() >= warn_at) {
      spdlog::warn("lockstep: {}", missing());
      warn_at = Clock::now() + warn_after_;
    }
    Heartbeat();
    wakeup_.WaitFor(std::chrono::milliseconds(200));
  }
}

bool LockstepGate::Await(std::uint32_t robot, std::uint64_t seq) {
  return AwaitUntil([&] { return book_.AllAcknowledged(robot, seq); },
                    [&] {
                      return fmt::format("robot {} viewpoint {} still waits for: {}",
                                         robot,
                                         seq,
                                         fmt::join(book_.Missing(robot, seq), ", "));
                    });
}

bool LockstepGate::AwaitReady() {
  return AwaitUntil([&] { return book_.AllReady(); },
                    [&] {
                      return fmt::format("viewpoint 0 still waits for: {}",
                                         fmt::join(book_.MissingReady(), ", "));
                    });
}

}  // namespace reloc::dds
