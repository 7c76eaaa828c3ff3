#pragma once
// The robot's true path: start -> waypoints -> goal as a polyline, one viewpoint every step_m of
// arc length. Pose k (k = 0..n) is at arc length k * step_m, heading along the segment it lies on;
// pose 0 is the start, where the local map's frame is anchored, and viewpoints are 1..n.

#include <vector>

#include "reloc/common/se2.h"
#include "scenario.pb.h"

namespace reloc::sim {

std::vector<Pose2> TruePoses(const config::Path& path);

}  // namespace reloc::sim
