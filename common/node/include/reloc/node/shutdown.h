#pragma once
// SIGINT / SIGTERM handling for every service. InstallShutdownHandler() must run first in main,
// before any thread exists: it blocks both signals in the calling thread (so in every thread
// created later, the middleware's included) and starts one thread that waits for them with
// sigwait and then runs the stop callbacks. No work happens in a signal handler.

#include <cstdint>
#include <functional>

namespace reloc {

void InstallShutdownHandler();

// Runs a callback (on the signal thread) when SIGINT or SIGTERM arrives, for as long as this
// object lives. The callback must be cheap and idempotent (typically: wake a waiting thread).
class ShutdownCallback {
 public:
  explicit ShutdownCallback(std::function<void()> callback);
  ~ShutdownCallback();
  ShutdownCallback(const ShutdownCallback&) = delete;
  ShutdownCallback& operator=(const ShutdownCallback&) = delete;

 private:
  std::uint64_t id_;
};

bool ShutdownRequested();

// Requests shutdown from inside the program, as a signal would.
void RequestShutdown();

}  // namespace reloc
