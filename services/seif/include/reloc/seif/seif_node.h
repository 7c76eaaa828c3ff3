#pragma once
// The seif node: pairs odometry with the detector's features by viewpoint, runs the LocalMapper,
// publishes `local_map` (the robot and the whole map, so a relocator that starts late can resume
// from any one sample) and acknowledges the viewpoint. It acks seq 0 (ready) once run_info is
// known and both inputs are matched. Bad input is rejected and counted as in the detector: other
// runs, duplicates, stale and reordered samples (pairer), features whose odometry never arrives
// (dropped after pair_timeout_s), non-finite values (mapper).

#include <string>

#include "reloc/node/cli.h"
#include "reloc/node/qos.h"
#include "scenario.pb.h"

namespace reloc::seif {

struct SeifNodeOptions {
  CommonOptions common;
  config::Scenario scenario;  // seif and laser sections are used
  StageOptions stage{"seif"};
  // The local map goes out as what changed (reloc/common/local_map_delta.h), whole at a map's
  // start and when a consumer asks (keyframe_request: one that joined late or restarted), and
  // also every this many viewpoints if not 0 (1: always whole).
  std::uint32_t keyframe_every = 0;
};

int RunSeifNode(const SeifNodeOptions& options);

// The command line: --scenario, --name, --pair-timeout-s, --exit-when-done, --keyframe-every and
// the common ones.
struct SeifCli {
  SeifNodeOptions node;
  ScenarioOptions scenario;  // --scenario, --set
};
void AddSeifOptions(CLI::App& app, SeifCli& cli);
void ApplySeifOptions(SeifCli& cli);  // loads and validates; throws ConfigError

}  // namespace reloc::seif
