#pragma once
// The topic monitor: subscribes to run_info, global_map, odometry, scan and ground_truth,
// optionally acknowledges each complete viewpoint under a consumer name (lockstep), prints
// progress, and writes a JSON summary of what arrived: per stream, samples accepted, missing,
// duplicated and out of order; the global map's size; samples of other runs.

#include <optional>
#include <string>
#include <vector>

#include "reloc/node/cli.h"

namespace reloc::monitor {

struct MonitorOptions {
  CommonOptions common;
  std::string name = "topic-monitor";  // consumer name in acknowledgements
  bool ack = false;
  bool map_only = false;  // exit once the global map has arrived
  // Also wait for `features` of every viewpoint and measure the detector's precision and recall
  // against ground truth (viewpoints 2..n).
  bool features = false;
  // Also wait for `local_map` of every viewpoint (SEIF's output) and report the last one.
  bool local_map = false;
  // Also wait for `estimate` of every viewpoint from each of these relocators (by key: the
  // relocator's name) and report each one's last estimate and its error against ground truth.
  std::vector<std::string> estimates;
  std::optional<std::uint32_t> viewpoints;  // default: run_info's viewpoint_count of the robot
  std::optional<std::uint32_t> robot;       // the robot of the run watched; default: the first
  double timeout_s = 600.0;
  std::uint32_t progress_every = 50;
  std::string summary_path;  // JSON summary file; empty: none
};

void AddMonitorOptions(CLI::App& app, MonitorOptions& options);

// Returns 0 when every expected viewpoint arrived complete, in order, with nothing missing;
// 1 otherwise (timeout, signal, loss).
int RunMonitor(const MonitorOptions& options);

}  // namespace reloc::monitor
