#pragma once
// The sensor-simulator's command line: the sources' (a scenario file plus overrides of its run
// parameters) and --describe.

#include <cstdint>
#include <optional>
#include <string>

#include "reloc/node/source_node.h"

namespace reloc::sim {

struct SimulatorCli : SourceCli {
  bool describe = false;
  std::string map_csv;  // with --describe: the global map's landmarks and whether each changed
  std::optional<std::uint32_t> robots;  // --robots: the fleet's size (fleet.robots)
};

void AddSimulatorOptions(CLI::App& app, SimulatorCli& cli);
// Loads the scenario, applies the overrides and validates the result into cli.node.
// Throws ConfigError naming the file, the field or the flag.
void ApplySimulatorOptions(SimulatorCli& cli);

}  // namespace reloc::sim
