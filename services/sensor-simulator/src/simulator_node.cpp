#include "reloc/simulator/simulator_node.h"

#include "reloc/simulator/simulator.h"
#include "reloc/common/scenario.h"
#include "reloc/simulator/simulator_cli.h"

namespace reloc::sim {

int RunSimulatorNode(const SimulatorNodeOptions& options) {
  // A fleet plays every robot; a run of one robot plays fleet.robot.
  return RunSourceNode(options, [&options](std::uint64_t run_id) {
    Fleet fleet;
    const std::uint32_t robots = options.scenario.fleet().robots();
    if (robots == 1) {
      fleet.push_back(std::make_unique<Simulator>(options.scenario, run_id));
    }
    for (std::uint32_t r = 1; robots > 1 && r <= robots; ++r) {
      fleet.push_back(std::make_unique<Simulator>(options.scenario, run_id, r));
    }
    return fleet;
  });
}

void AddSimulatorOptions(CLI::App& app, SimulatorCli& cli) {
  AddSourceOptions(app, cli);
  app.add_flag("--describe", cli.describe, "Print the world the scenario makes as JSON and exit");
  app.add_option("--robots",
                 cli.robots,
                 "A fleet: this many robots in the world, one run (overrides fleet.robots)")
      ->check(CLI::Range(1, 1024));
  app.add_option("--map-csv",
                 cli.map_csv,
                 "With --describe: write the global map as CSV (x_m,y_m,changed), for pictures");
}

void ApplySimulatorOptions(SimulatorCli& cli) {
  ApplySourceOptions(cli, !cli.describe);
  if (cli.robots) {
    cli.node.scenario.mutable_fleet()->set_robots(*cli.robots);
    CheckScenario(cli.node.scenario, "--robots");
  }
}

}  // namespace reloc::sim
