#include "reloc/node/health.h"

#include <spdlog/spdlog.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <mutex>

namespace reloc {
namespace {

struct HealthState {
  std::mutex mutex;
  std::string path;
  std::string program;
  std::chrono::steady_clock::time_point last{};
  bool written = false;
  bool failed = false;
};

HealthState& State() {
  static HealthState state;
  return state;
}

}  // namespace

void ConfigureHealthFile(const std::string& path, const std::string& program_name) {
  auto& state = State();
  std::lock_guard<std::mutex> lock(state.mutex);
  state.path = path;
  if (state.path.empty()) {
    if (const char* env = std::getenv("RELOC_HEALTH_FILE")) state.path = env;
  }
  state.program = program_name;
  state.written = false;
  state.failed = false;
}

const std::string& HealthFilePath() { return State().path; }

void Heartbeat() {
  auto& state = State();
  std::lock_guard<std::mutex> lock(state.mutex);
  if (state.path.empty()) return;
  const auto now = std::chrono::steady_clock::now();
  if (state.written && now - state.last < std::chrono::seconds(1)) return;
  state.last = now;
  state.written = true;
  // Written beside and renamed: a reader never sees half a file.
  const std::string tmp = state.path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::trunc);
    out << state.program << ' '
        << std::chrono::duration_cast<std::chrono::seconds>(
               std::chrono::system_clock::now().time_since_epoch())
               .count()
        << ' ' << ::getpid() << '\n';
    if (!out) {
      if (!state.failed) spdlog::warn("cannot write the health file {}", tmp);
      state.failed = true;
      return;
    }
  }
  if (std::rename(tmp.c_str(), state.path.c_str()) != 0) {
    if (!state.failed) spdlog::warn("cannot write the health file {}", state.path);
    state.failed = true;
  }
}

}  // namespace reloc
