// ransac-relocator: incremental RANSAC relocation of the local map in the global map, on DDS.
#include <iostream>

#include "reloc/common/config_error.h"
#include "reloc/node/logging.h"
#include "reloc/node/shutdown.h"
#include "reloc/relocator/relocator_node.h"

int main(int argc, char** argv) {
  reloc::InstallShutdownHandler();
  CLI::App app{
      "ransac-relocator: finds the local map's place in the global map (incremental RANSAC)"};
  reloc::relocator::RelocatorCli cli;
  reloc::relocator::AddRelocatorOptions(app, cli);
  if (const int status = reloc::ParseCommandLine(app, argc, argv); status >= 0) return status;
  try {
    reloc::relocator::ApplyRelocatorOptions(cli);
    reloc::SetupCommon("ransac-relocator/" + cli.node.name, cli.node.common);
    return reloc::relocator::RunRelocatorNode(cli.node);
  } catch (const reloc::ConfigError& e) {
    std::cerr << "ransac-relocator: " << e.what() << "\n";
    return reloc::kConfigErrorExit;
  } catch (const std::exception& e) {
    std::cerr << "ransac-relocator: " << e.what() << "\n";
    return 1;
  }
}
