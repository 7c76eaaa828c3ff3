// seif: SEIF SLAM local mapper from odometry and the detector's features, on DDS.
#include <iostream>

#include "reloc/common/config_error.h"
#include "reloc/node/logging.h"
#include "reloc/node/shutdown.h"
#include "reloc/seif/seif_node.h"

int main(int argc, char** argv) {
  reloc::InstallShutdownHandler();
  CLI::App app{"seif: builds the local map (SEIF SLAM) in the robot's start frame"};
  reloc::seif::SeifCli cli;
  reloc::seif::AddSeifOptions(app, cli);
  if (const int status = reloc::ParseCommandLine(app, argc, argv); status >= 0) return status;
  try {
    reloc::SetupCommon("seif", cli.node.common);
    reloc::seif::ApplySeifOptions(cli);
    return reloc::seif::RunSeifNode(cli.node);
  } catch (const reloc::ConfigError& e) {
    std::cerr << "seif: " << e.what() << "\n";
    return reloc::kConfigErrorExit;
  } catch (const std::exception& e) {
    std::cerr << "seif: " << e.what() << "\n";
    return 1;
  }
}
