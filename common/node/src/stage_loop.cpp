#include "reloc/node/stage_loop.h"

#include <spdlog/spdlog.h>

#include <chrono>

#include "reloc/node/health.h"
#include "reloc/node/shutdown.h"

namespace reloc::dds {

int RunStageLoop(Wakeup& wakeup, bool exit_when_done, const StageLoop& loop) {
  while (!ShutdownRequested()) {
    loop.poll();
    if (exit_when_done && loop.done()) {
      loop.stop("done");
      loop.flush();
      return 0;
    }
    Heartbeat();
    wakeup.WaitFor(std::chrono::milliseconds(100));
  }
  loop.stop("stopped");
  return 0;
}

bool RunUntilDone(Wakeup& wakeup,
                  double timeout_s,
                  const std::function<void()>& poll,
                  const std::function<bool()>& done,
                  const std::function<std::string()>& progress) {
  const auto start = std::chrono::steady_clock::now();
  while (!ShutdownRequested()) {
    poll();
    if (done()) return true;
    if (timeout_s > 0 &&
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() >
            timeout_s) {
      spdlog::error("timed out after {:.0f} s{}", timeout_s, progress());
      return false;
    }
    Heartbeat();
    wakeup.WaitFor(std::chrono::milliseconds(100));
  }
  return done();
}

}  // namespace reloc::dds
