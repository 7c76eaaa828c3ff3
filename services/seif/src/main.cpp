// seif: SEIF SLAM local mapper from odometry and the detector's features, on DDS.
#include <iostream>

#include "reloc/app/logging.h"
#include "reloc/common/config_error.h"
#include "reloc/node/shutdown.h"
#include "reloc/seif/seif_node.h"

int main(int argc, char** argv) {
  reloc::InstallShutdownHandler();
  CLI::App app{"seif: builds the local map (SEIF SLAM) in the robot's start frame"};
  reloc::seif::SeifCli cli;
  reloc::seif::AddSeifOptions(app, cli);
  return reloc::RunMain("seif", app, argc, argv, [&] {
    reloc::SetupCommon("seif", cli.node.common);
    reloc::seif::ApplySeifOptions(cli);
    return reloc::seif::RunSeifNode(cli.node);
  });
}
