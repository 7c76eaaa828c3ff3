#include "reloc/node/event_watchdog.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>

namespace reloc::dds {

EventWatchdog::EventWatchdog(std::string participant,
                             double stall_s,
                             std::function<void(double)> on_stall)
    : participant_(std::move(participant)), stall_s_(stall_s), on_stall_(std::move(on_stall)) {
  if (!on_stall_) {
    on_stall_ = [name = participant_](double seconds) {
      spdlog::critical(
          "DDS participant '{}' stalled: its event thread gave no sign of life for {:.0f} s "
          "(no writer wrote or missed its deadline). Fast DDS 2.9 deadlocks that thread under "
          "DDS Security when one peer leaves while another's lease expires "
          "(eProsima/Fast-DDS#6502); exiting with status {} so that the stage is restarted",
          name,
          seconds,
          kExitDdsStalled);
      spdlog::default_logger()->flush();
      std::fflush(nullptr);
      std::_Exit(kExitDdsStalled);  // destructors would wait for the deadlocked thread
    };
  }
  if (stall_s_ > 0.0) thread_ = std::thread([this] { Run(); });
}

EventWatchdog::~EventWatchdog() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  stop_cv_.notify_all();
  if (thread_.joinable()) thread_.join();
}

double EventWatchdog::StallSFromEnvironment() {
  if (const char* env = std::getenv("RELOC_DDS_WATCHDOG_S")) {
    char* end = nullptr;
    const double value = std::strtod(env, &end);
    if (end != env && *end == '\0' && value >= 0.0) return value;
    spdlog::warn(
        "RELOC_DDS_WATCHDOG_S={} is not a number of seconds >= 0: using {} s", env, kDefaultStallS);
  }
  return kDefaultStallS;
}

void EventWatchdog::Run() {
  const auto check = std::chrono::duration_cast<Clock::duration>(
      std::chrono::duration<double>(std::min(1.0, stall_s_ / 4.0)));
  std::unique_lock<std::mutex> lock(mutex_);
  Clock::time_point checked = Clock::now();
  while (!stop_cv_.wait_for(lock, check, [this] { return stop_; })) {
    // Woken far later than asked: the whole process was stopped (SIGSTOP, a debugger), not its
    // event thread alone. The silence is the pause's: start counting again.
    const Clock::time_point now = Clock::now();
    const bool paused = now - checked > 3 * check + std::chrono::seconds(1);
    checked = now;
    const Clock::rep last = last_ns_.load(std::memory_order_relaxed);
    if (last == 0) continue;  // not armed: nothing written yet
    if (paused) {
      Pulse();
      continue;
    }
    const double silent_s =
        std::chrono::duration<double>(now.time_since_epoch() - Clock::duration(last)).count();
    if (silent_s > stall_s_) {
      fired_ = true;
      on_stall_(silent_s);
      return;
    }
  }
}

}  // namespace reloc::dds
