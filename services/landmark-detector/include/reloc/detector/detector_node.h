#pragma once
// The landmark-detector node: pairs odometry and scan by viewpoint, runs LandmarkDetector, and
// publishes the static returns on `features` with the scan's seq, then acknowledges the viewpoint.
// It acknowledges seq 0 (ready) once run_info is known and both its input streams are matched.
//
// Bad input never stops it and never costs a valid viewpoint: samples of an earlier run,
// duplicated or stale seqs are rejected (counted, logged); samples of a run whose run_info has
// not arrived yet are kept (up to 256 per stream) and replayed when it does; out-of-order samples
// are put back in order; a scan whose odometry never arrives within pair_timeout_s is dropped and
// the tracks are reset (the motion between them is unknown); odometry without its scan only moves
// the tracks. Invalid returns inside a scan are dropped by the core.

#include <string>

#include "reloc/node/cli.h"
#include "scenario.pb.h"

namespace reloc::detector {

struct DetectorNodeOptions {
  CommonOptions common;
  config::Scenario scenario;  // detector and laser sections are used
  StageOptions stage{"landmark-detector"};
};

// Returns 0 when stopped by a signal or done (exit_when_done). Throws on DDS set-up failure.
int RunDetectorNode(const DetectorNodeOptions& options);

}  // namespace reloc::detector
