#pragma once
// The sensor-simulator node: the source node (reloc/node/source_node.h) publishing a Simulator.

#include "reloc/node/source_node.h"

namespace reloc::sim {

using SimulatorNodeOptions = SourceNodeOptions;

// Runs the whole simulation; returns the process exit status (RunSourceNode).
int RunSimulatorNode(const SimulatorNodeOptions& options);

}  // namespace reloc::sim
