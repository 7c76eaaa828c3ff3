// topic-monitor: watches the pipeline's sensor topics and acknowledges viewpoints for lockstep.
#include <iostream>

#include "monitor.h"
#include "reloc/common/config_error.h"
#include "reloc/node/logging.h"
#include "reloc/node/shutdown.h"

int main(int argc, char** argv) {
  reloc::InstallShutdownHandler();
  CLI::App app{"topic-monitor: live progress of a sensor source's run, with lockstep acks"};
  reloc::monitor::MonitorOptions options;
  reloc::monitor::AddMonitorOptions(app, options);
  if (const int status = reloc::ParseCommandLine(app, argc, argv); status >= 0) return status;
  try {
    reloc::SetupCommon("topic-monitor", options.common);
    return reloc::monitor::RunMonitor(options);
  } catch (const reloc::ConfigError& e) {
    std::cerr << "topic-monitor: " << e.what() << "\n";
    return reloc::kConfigErrorExit;
  } catch (const std::exception& e) {
    std::cerr << "topic-monitor: " << e.what() << "\n";
    return 1;
  }
}
