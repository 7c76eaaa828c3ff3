#pragma once
// The ransac-relocator node: follows the run (run_info), indexes the latched global map when it
// arrives, runs IncrementalRansac on every local map and publishes its estimate on `estimate`,
// keyed by the relocator's name (default: its scheme), so several relocators run side by side on
// one local-map stream. Acknowledges every viewpoint for lockstep; seq 0 (ready) once run_info is
// known, the local-map stream is matched and the global map has arrived (or map_wait_s passed:
// then it relocates nothing and says "waiting-for-map" until the map comes). A relocator that
// (re)starts mid-run resumes from the latched run_info and map and the next local map (each
// holds the whole local map). Bad input: earlier-run samples, repeated or stale local maps, gaps
// (counted as missing), an unusable map (refused with the reason), non-finite features (core).

#include <CLI/CLI.hpp>
#include <string>

#include "reloc/node/cli.h"
#include "reloc/node/relocator_stage.h"
#include "scenario.pb.h"

namespace reloc::relocator {

struct RelocatorNodeOptions {
  dds::RelocatorStageOptions stage;  // its name: the estimate key; default: the scheme's name
  config::Scenario scenario;         // the relocator section is used (with the overrides applied)
};

int RunRelocatorNode(const RelocatorNodeOptions& options);

// The command line: --scenario, --scheme, --np, --time-budget-ms, --preference, --feature-choice,
// --name, --map-wait-s, --exit-when-done and the common ones.
struct RelocatorCli {
  RelocatorNodeOptions node;
  ScenarioOptions scenario;  // --scenario, --set
  std::string scheme;
  std::string preference;
  std::string feature_choice;
  std::uint32_t np = 0;
  double time_budget_ms = -1.0;
};
void AddRelocatorOptions(CLI::App& app, RelocatorCli& cli);
void ApplyRelocatorOptions(RelocatorCli& cli);  // loads, applies overrides, validates; ConfigError

}  // namespace reloc::relocator
