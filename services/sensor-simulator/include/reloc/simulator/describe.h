#pragma once
// `sensor-simulator --describe`: the world a scenario makes, as one JSON object, without DDS.
// Tests and scripts use it to know what a run must deliver (viewpoints, map size).

#include <ostream>

#include "scenario.pb.h"

namespace reloc::sim {

// Writes {"scenario", "seed", "change_ratio", "landmarks", "changed", "global_map_landmarks",
// "moving_objects", "viewpoints", "path_length_m", "mean_returns_per_scan",
// "dead_reckoning_goal_error_m", "dead_reckoning_goal_heading_error_rad"}: the last three from
// simulating the whole run in-process, so they are the real run's values. Returns exit status 0.
int PrintDescription(const config::Scenario& scenario, std::ostream& out);

}  // namespace reloc::sim
