// ransac-relocator: incremental RANSAC relocation of the local map in the global map, on DDS.
#include <iostream>

#include "reloc/app/logging.h"
#include "reloc/common/config_error.h"
#include "reloc/node/shutdown.h"
#include "reloc/relocator/relocator_node.h"

int main(int argc, char** argv) {
  reloc::InstallShutdownHandler();
  CLI::App app{
      "ransac-relocator: finds the local map's place in the global map (incremental RANSAC)"};
  reloc::relocator::RelocatorCli cli;
  reloc::relocator::AddRelocatorOptions(app, cli);
  return reloc::RunMain("ransac-relocator", app, argc, argv, [&] {
    reloc::relocator::ApplyRelocatorOptions(cli);
    reloc::SetupCommon("ransac-relocator/" + cli.node.stage.name, cli.node.stage.common);
    return reloc::relocator::RunRelocatorNode(cli.node);
  });
}
