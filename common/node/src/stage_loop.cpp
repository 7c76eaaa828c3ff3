#include "reloc/node/stage_loop.h"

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

}  // namespace reloc::dds
