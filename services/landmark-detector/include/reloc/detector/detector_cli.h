#pragma once
// The landmark-detector's command line: the scenario's detector and laser sections, with
// overrides of the detector's main parameters.

#include <optional>
#include <string>

#include "reloc/detector/detector_node.h"

namespace reloc::detector {

struct DetectorCli {
  DetectorNodeOptions node;
  ScenarioOptions scenario;  // --scenario, --set
  std::optional<double> speed_threshold_mps;
  std::optional<double> gating_distance_m;
  std::optional<std::uint32_t> track_lifetime;
  std::optional<std::uint32_t> min_sightings;
};

void AddDetectorOptions(CLI::App& app, DetectorCli& cli);

// Loads the scenario, applies the overrides and validates. Throws ConfigError.
void ApplyDetectorOptions(DetectorCli& cli);

}  // namespace reloc::detector
