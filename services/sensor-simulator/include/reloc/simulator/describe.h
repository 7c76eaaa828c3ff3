#pragma once
// `sensor-simulator --describe`: the world a scenario makes, as one JSON object, without DDS.
// Tests and scripts use it to know what a run must deliver (viewpoints, map size).

#include <ostream>
#include <string>

#include "scenario.pb.h"

namespace reloc::sim {

// Writes {"scenario", "seed", "change_ratio", "landmarks", "changed", "global_map_landmarks",
// "moving_objects", "viewpoints", "path_length_m", "mean_returns_per_scan",
// "dead_reckoning_goal_error_m", "dead_reckoning_goal_heading_error_rad", "mapped_area"}: the
// dead-reckoning values from simulating the whole run in-process, so they are the real run's.
// With `map_csv`, also writes the global map there (x_m,y_m,changed: 1 when that landmark has
// since moved or gone). Ground-truth side only: no algorithm stage may read it. Returns the exit
// status (1 when the file cannot be written).
int PrintDescription(const config::Scenario& scenario,
                     std::ostream& out,
                     const std::string& map_csv = "");

}  // namespace reloc::sim
