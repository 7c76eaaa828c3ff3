#pragma once
// The main loop every stage runs: take what arrived, finish once the run is done (when told to
// exit then), refresh the health file, sleep until a reader or shutdown wakes it (at most 100 ms).

#include <functional>
#include <string>

#include "reloc/node/wakeup.h"

namespace reloc::dds {

struct StageLoop {
  std::function<void()> poll;                  // take and handle what arrived
  std::function<bool()> done;                  // the run's last viewpoint is handled
  std::function<void(const char* when)> stop;  // log the statistics ("done" or "stopped")
  std::function<void()> flush;                 // wait for the writers' acknowledgements
};

// Runs until shutdown, or until done() with exit_when_done (then stop("done") and flush());
// returns the exit status, 0.
int RunStageLoop(Wakeup& wakeup, bool exit_when_done, const StageLoop& loop);

// The loop of a collector (the evaluator, the recorder), which ends with the run: polls until
// done(), shutdown, or timeout_s (> 0) has passed, which is logged as an error followed by
// progress(). True when done.
bool RunUntilDone(Wakeup& wakeup,
                  double timeout_s,
                  const std::function<void()>& poll,
                  const std::function<bool()>& done,
                  const std::function<std::string()>& progress);

}  // namespace reloc::dds
