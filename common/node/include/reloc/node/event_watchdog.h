#pragma once
// Watches a participant's event thread (Fast DDS's timers: heartbeats, announcements, deadlines).
// Fast DDS 2.9.1 can deadlock that thread under DDS Security: a receive thread removing a remote
// participant that left (holding the SecurityManager's lock, waiting for the event thread to let
// it drop a timer) while the event thread removes another whose lease expired (waiting for that
// lock): eProsima/Fast-DDS#6502 (docs/security.md, "Hostile peers"). A peer can cause it at will
// by joining and leaving. The participant then sends nothing more that a timer sends: no
// heartbeat, so its reliable writers' histories fill and every write blocks; no announcement, so
// the others drop it after its lease. It cannot be repaired from outside the library, and its
// entities cannot even be deleted (deletion waits for the same thread).
//
// Signs of life: a stream writer offers a deadline (kWriterPulsePeriod), so the event thread
// reports every writer idle for that long (on_offered_deadline_missed), and every completed write
// counts too (a stream writer's: a latched one has no deadline, so its write does not arm the
// watchdog). A healthy participant gives one or the other: an idle writer misses its deadline, a
// busy one writes; a write that blocks on a slow or stopped reader still leaves the deadline
// timers running. A deadlocked one gives neither once its histories are full. No sign of life for
// `stall_s` after the first (a pause of the whole process, SIGSTOP or a debugger, does not count):
// the participant is lost, and on_stall runs. By default it logs the reason and exits with
// kExitDdsStalled at once, without the destructors that would wait for the deadlocked thread, so
// that the supervisor restarts the stage (compose's restart policy; the rejoin of
// docs/operations.md).
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <string>
#include <thread>

namespace reloc::dds {

// The exit status of a process whose participant stalled (EX_TEMPFAIL: try again).
inline constexpr int kExitDdsStalled = 75;
// The offered deadline of every stream writer (QosPreset::kStream): how often an idle writer
// reports that the event thread runs.
inline constexpr std::chrono::milliseconds kWriterPulsePeriod{1000};
// The default stall limit; RELOC_DDS_WATCHDOG_S sets another (0: no watchdog).
inline constexpr double kDefaultStallS = 15.0;

class EventWatchdog {
 public:
  using Clock = std::chrono::steady_clock;
  // `stall_s` <= 0: never fires. `on_stall(seconds without a sign of life)` runs once, on the
  // watchdog's thread.
  EventWatchdog(std::string participant, double stall_s, std::function<void(double)> on_stall = {});
  ~EventWatchdog();
  EventWatchdog(const EventWatchdog&) = delete;
  EventWatchdog& operator=(const EventWatchdog&) = delete;

  // A sign of life (any thread; lock-free). The first one arms the watchdog.
  void Pulse() {
    last_ns_.store(Clock::now().time_since_epoch().count(), std::memory_order_relaxed);
  }
  bool fired() const { return fired_.load(); }

  // RELOC_DDS_WATCHDOG_S if set to a number >= 0, else kDefaultStallS.
  static double StallSFromEnvironment();

 private:
  void Run();

  std::string participant_;
  double stall_s_;
  std::function<void(double)> on_stall_;
  std::atomic<Clock::rep> last_ns_{0};  // 0: not armed
  std::atomic<bool> fired_{false};
  std::mutex mutex_;
  std::condition_variable stop_cv_;
  bool stop_ = false;
  std::thread thread_;
};

}  // namespace reloc::dds
