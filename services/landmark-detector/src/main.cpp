// landmark-detector: passes on the scan returns that are likely static landmarks.
#include <iostream>

#include "reloc/common/scenario.h"
#include "reloc/detector/detector_cli.h"
#include "reloc/node/logging.h"
#include "reloc/node/shutdown.h"

int main(int argc, char** argv) {
  reloc::InstallShutdownHandler();
  CLI::App app{"landmark-detector: rejects moving objects by tracking returns across viewpoints"};
  reloc::detector::DetectorCli cli;
  reloc::detector::AddDetectorOptions(app, cli);
  if (const int status = reloc::ParseCommandLine(app, argc, argv); status >= 0) return status;
  try {
    reloc::SetupCommon("landmark-detector", cli.node.common);
    reloc::detector::ApplyDetectorOptions(cli);
    return reloc::detector::RunDetectorNode(cli.node);
  } catch (const reloc::ConfigError& e) {
    std::cerr << "landmark-detector: " << e.what() << "\n";
    return reloc::kConfigErrorExit;
  } catch (const std::exception& e) {
    std::cerr << "landmark-detector: " << e.what() << "\n";
    return 1;
  }
}
