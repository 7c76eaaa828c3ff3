#include "reloc/node/shutdown.h"

#include <pthread.h>
#include <signal.h>

#include <atomic>
#include <map>
#include <mutex>
#include <thread>

namespace reloc {
namespace {

std::atomic<bool> g_requested{false};

// Never destroyed: the detached signal thread may use it while static destruction runs.
struct Registry {
  std::mutex mutex;
  std::map<std::uint64_t, std::function<void()>> callbacks;
  std::uint64_t next_id = 0;
};
Registry& registry() {
  static Registry* const instance = new Registry();
  return *instance;
}

void RunCallbacks() {
  g_requested = true;
  // Under the lock, so that a ShutdownCallback cannot be destroyed while its callback runs (so a
  // callback must not create or destroy a ShutdownCallback, nor call RequestShutdown).
  Registry& r = registry();
  std::lock_guard<std::mutex> lock(r.mutex);
  for (const auto& [id, callback] : r.callbacks) callback();
}

}  // namespace

void InstallShutdownHandler() {
  static std::once_flag once;
  std::call_once(once, [] {
    sigset_t set;
    sigemptyset(&set);
    sigaddset(&set, SIGINT);
    sigaddset(&set, SIGTERM);
    pthread_sigmask(SIG_BLOCK, &set, nullptr);
    std::thread([set] {
      int signal_number = 0;
      // Every later signal re-runs the callbacks; they must be idempotent.
      while (sigwait(&set, &signal_number) == 0) RunCallbacks();
    }).detach();
  });
}

ShutdownCallback::ShutdownCallback(std::function<void()> callback) {
  Registry& r = registry();
  std::lock_guard<std::mutex> lock(r.mutex);
  id_ = r.next_id++;
  r.callbacks.emplace(id_, std::move(callback));
}

ShutdownCallback::~ShutdownCallback() {
  Registry& r = registry();
  std::lock_guard<std::mutex> lock(r.mutex);
  r.callbacks.erase(id_);
}

bool ShutdownRequested() { return g_requested; }

void RequestShutdown() { RunCallbacks(); }

}  // namespace reloc
