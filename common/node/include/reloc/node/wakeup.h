#pragma once
// A wake-up call shared by several readers and the shutdown signal: middleware threads only
// Notify(); the node's own thread Wait()s and then does the work, off the middleware threads.

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <mutex>

namespace reloc::dds {

class Wakeup {
 public:
  void Notify() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      ++generation_;
    }
    cv_.notify_all();
  }

  // Returns once Notify() was called after the previous Wait returned, or after `timeout`.
  template <class Rep, class Period>
  void WaitFor(std::chrono::duration<Rep, Period> timeout) {
    std::unique_lock<std::mutex> lock(mutex_);
    cv_.wait_for(lock, timeout, [this] { return generation_ != seen_; });
    seen_ = generation_;
  }

 private:
  std::mutex mutex_;
  std::condition_variable cv_;
  std::uint64_t generation_ = 0;
  std::uint64_t seen_ = 0;
};

}  // namespace reloc::dds
