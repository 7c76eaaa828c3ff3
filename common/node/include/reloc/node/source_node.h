#pragma once
// The sensor-source node: publishes a SensorSource's run (the simulator's, a dataset player's) on
// the pipeline's topics, and the command line every source shares.
//
// A run has one robot or several (a fleet: one SensorSource per robot, over one global map). It
// publishes run_info and global_map (latched; the map in parts, map_parts.h), then per robot and
// viewpoint odometry, scan and ground_truth (streams). Subscribes to ack. In lockstep it first
// waits for a ready acknowledgement (seq 0) from every expected consumer, then publishes a robot's
// viewpoint t+1 only once all of them acknowledged that robot's t (each robot at its own pace),
// logging the missing ones every timing.lockstep_warn_after_s. Realtime publishes every robot's
// next viewpoint at rate_hz; free as fast as the readers take them.

#include <CLI/CLI.hpp>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "reloc/common/sensor_source.h"
#include "reloc/node/cli.h"
#include "reloc/node/map_parts.h"
#include "scenario.pb.h"

namespace reloc {

struct SourceNodeOptions {
  CommonOptions common;
  std::string participant_name = "sensor-simulator";
  config::Scenario scenario;
  std::vector<std::string> lockstep_consumers;  // from the scenario, or --expect
  // Realtime and free modes: before the first viewpoint, wait until odometry and scan have at
  // least wait_readers matched readers and ground_truth wait_truth_readers (lockstep needs no
  // such wait: the acks gate it). Only evaluators read ground truth, so the counts differ.
  int wait_readers = 0;
  int wait_truth_readers = 0;
  // Lockstep: before starting, listen this long for the consumers' acknowledgements; if they are
  // on a run, continue that run after the last viewpoint they finished (FindResumePoint) instead
  // of starting a new one. For a supervisor that restarts a killed source with the same command
  // line: the scenario and seed must be the ones the run was started with.
  bool resume = false;
  double resume_wait_s = 3.0;
  // Landmarks per part of the global map on the wire (map_parts.h).
  std::size_t map_part_landmarks = dds::kDefaultPartLandmarks;
};

// The sources of a run, one per robot (each robot once), over one global map.
using Fleet = std::vector<std::unique_ptr<SensorSource>>;
// Makes the sources of a run with this id (a new run, or the one a resume takes over).
using SourceFactory = std::function<Fleet(std::uint64_t run_id)>;

// The run's description: the first source's, with every robot of the fleet.
RunInfo FleetRunInfo(const Fleet& fleet, bool finished);

// Runs the whole run; returns the process exit status (0: every viewpoint published, and in
// lockstep acknowledged; 1: stopped early by a signal). Throws on DDS set-up failure.
int RunSourceNode(const SourceNodeOptions& options, SourceFactory factory);

// The command line of a source: a scenario file plus overrides of its run parameters.
struct SourceCli {
  SourceNodeOptions node;
  ScenarioOptions scenario;  // --scenario, --set
  std::optional<double> change_ratio;
  std::optional<std::uint64_t> seed;
  std::optional<std::string> mode;
  std::optional<double> rate_hz;
  std::vector<std::string> expect;
};

void AddSourceOptions(CLI::App& app, SourceCli& cli);
// Loads the scenario, applies the overrides and validates the result into cli.node; lockstep
// then needs the consumers to wait for (when `needs_consumers`). Throws ConfigError naming the
// file, the field or the flag.
void ApplySourceOptions(SourceCli& cli, bool needs_consumers = true);

}  // namespace reloc
