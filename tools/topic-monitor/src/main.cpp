// topic-monitor: watches the pipeline's sensor topics and acknowledges viewpoints for lockstep.
#include <iostream>

#include "monitor.h"
#include "reloc/app/logging.h"
#include "reloc/common/config_error.h"
#include "reloc/node/shutdown.h"

int main(int argc, char** argv) {
  reloc::InstallShutdownHandler();
  CLI::App app{"topic-monitor: live progress of a sensor source's run, with lockstep acks"};
  reloc::monitor::MonitorOptions options;
  reloc::monitor::AddMonitorOptions(app, options);
  return reloc::RunMain("topic-monitor", app, argc, argv, [&] {
    reloc::SetupCommon("topic-monitor", options.common);
    return reloc::monitor::RunMonitor(options);
  });
}
