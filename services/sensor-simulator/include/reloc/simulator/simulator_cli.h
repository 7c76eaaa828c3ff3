#pragma once
// The sensor-simulator's command line: a scenario file plus overrides of its run parameters.

#include <optional>
#include <string>
#include <vector>

#include "reloc/simulator/simulator_node.h"

namespace reloc::sim {

struct SimulatorCli {
  SimulatorNodeOptions node;
  std::string scenario_path;  // empty: scenarios/paper.textproto
  std::optional<double> change_ratio;
  std::optional<std::uint64_t> seed;
  std::optional<std::string> mode;
  std::optional<double> rate_hz;
  std::vector<std::string> expect;
  bool describe = false;
  std::string map_csv;  // with --describe: the global map's landmarks and whether each changed
};

void AddSimulatorOptions(CLI::App& app, SimulatorCli& cli);

// Loads the scenario, applies the overrides and validates the result into cli.node.
// Throws ConfigError naming the file, the field or the flag.
void ApplySimulatorOptions(SimulatorCli& cli);

}  // namespace reloc::sim
