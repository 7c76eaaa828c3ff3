// sensor-simulator: publishes a scenario's simulated run on the pipeline's DDS topics.
#include <iostream>

#include "reloc/app/logging.h"
#include "reloc/common/scenario.h"
#include "reloc/node/shutdown.h"
#include "reloc/simulator/describe.h"
#include "reloc/simulator/simulator_cli.h"
#include "reloc/simulator/simulator_node.h"

int main(int argc, char** argv) {
  reloc::InstallShutdownHandler();
  CLI::App app{"sensor-simulator: the paper's world, odometry and laser on DDS topics"};
  reloc::sim::SimulatorCli cli;
  reloc::sim::AddSimulatorOptions(app, cli);
  return reloc::RunMain("sensor-simulator", app, argc, argv, [&] {
    reloc::SetupCommon("sensor-simulator", cli.node.common);
    reloc::sim::ApplySimulatorOptions(cli);
    if (cli.describe) {
      return reloc::sim::PrintDescription(cli.node.scenario, std::cout, cli.map_csv);
    }
    return reloc::sim::RunSimulatorNode(cli.node);
  });
}
