#pragma once
// The sensor-simulator node: publishes a Simulator's run on the pipeline's topics.
//
// Publishes run_info and global_map (latched), then per viewpoint odometry, scan and ground_truth
// (streams). Subscribes to ack. In lockstep it first waits for a ready acknowledgement (seq 0)
// from every expected consumer, then publishes viewpoint t+1 only once all of them acknowledged t,
// logging the missing ones every timing.lockstep_warn_after_s. Realtime publishes at rate_hz;
// free as fast as the readers take it.

#include <cstdint>
#include <string>
#include <vector>

#include "reloc/node/cli.h"
#include "scenario.pb.h"

namespace reloc::sim {

struct SimulatorNodeOptions {
  CommonOptions common;
  config::Scenario scenario;
  std::vector<std::string> lockstep_consumers;  // from the scenario, or --expect
  // Realtime and free modes: before the first viewpoint, wait until odometry and scan have at
  // least wait_readers matched readers and ground_truth wait_truth_readers (lockstep needs no
  // such wait: the acks gate it). Only evaluators read ground truth, so the counts differ.
  int wait_readers = 0;
  int wait_truth_readers = 0;
  // Lockstep: before starting, listen this long for the consumers' acknowledgements; if they are
  // on a run, continue that run after the last viewpoint they finished (FindResumePoint) instead
  // of starting a new one. For a supervisor that restarts a killed simulator with the same
  // command line: the scenario and seed must be the ones the run was started with.
  bool resume = false;
  double resume_wait_s = 3.0;
};

// Runs the whole simulation; returns the process exit status (0: every viewpoint published, and in
// lockstep acknowledged; 1: stopped early by a signal). Throws on DDS set-up failure.
int RunSimulatorNode(const SimulatorNodeOptions& options);

}  // namespace reloc::sim
