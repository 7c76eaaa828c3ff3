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
std::mutex g_mutex;
std::map<std::uint64_t, std::function<void()>> g_callbacks;
std::uint64_t g_next_id = 0;

void RunCallbacks() {
  g_requested = true;
  // Under the lock, so that a ShutdownCallback cannot be destroyed while its callback runs.
  std::lock_guard<std::mutex> lock(g_mutex);
  for (const auto& [id, callback] : g_callbacks) callback();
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
  std::lock_guard<std::mutex> lock(g_mutex);
  id_ = g_next_id++;
  g_callbacks.emplace(id_, std::move(callback));
}

ShutdownCallback::~ShutdownCallback() {
  std::lock_guard<std::mutex> lock(g_mutex);
  g_callbacks.erase(id_);
}

bool ShutdownRequested() { return g_requested; }

void RequestShutdown() { RunCallbacks(); }

}  // namespace reloc
