#include "reloc/simulator/simulator_node.h"

#include "reloc/simulator/simulator.h"
#include "reloc/simulator/simulator_cli.h"

namespace reloc::sim {

int RunSimulatorNode(const SimulatorNodeOptions& options) {
  return RunSourceNode(options, [&options](std::uint64_t run_id) {
    Fleet fleet;
    fleet.push_back(std::make_unique<Simulator>(options.scenario, run_id));
    return fleet;
  });
}

void AddSimulatorOptions(CLI::App& app, SimulatorCli& cli) {
  AddSourceOptions(app, cli);
  app.add_flag("--describe", cli.describe, "Print the world the scenario makes as JSON and exit");
  app.add_option("--map-csv",
                 cli.map_csv,
                 "With --describe: write the global map as CSV (x_m,y_m,changed), for pictures");
}

void ApplySimulatorOptions(SimulatorCli& cli) { ApplySourceOptions(cli, !cli.describe); }

}  // namespace reloc::sim
