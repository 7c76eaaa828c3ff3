// landmark-detector: passes on the scan returns that are likely static landmarks.
#include <iostream>

#include "reloc/app/logging.h"
#include "reloc/common/scenario.h"
#include "reloc/detector/detector_cli.h"
#include "reloc/node/shutdown.h"

int main(int argc, char** argv) {
  reloc::InstallShutdownHandler();
  CLI::App app{"landmark-detector: rejects moving objects by tracking returns across viewpoints"};
  reloc::detector::DetectorCli cli;
  reloc::detector::AddDetectorOptions(app, cli);
  return reloc::RunMain("landmark-detector", app, argc, argv, [&] {
    reloc::SetupCommon("landmark-detector", cli.node.common);
    reloc::detector::ApplyDetectorOptions(cli);
    return reloc::detector::RunDetectorNode(cli.node);
  });
}
