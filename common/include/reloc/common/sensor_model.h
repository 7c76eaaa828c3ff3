#pragma once
// What the scenario's laser section says a scan sees: its field of view and the probability
// that a landmark or object in view is detected at a range (the simulator draws its scans with
// it; `dataset-player --sensor-model` measures both on real data). No DDS.

#include "scenario.pb.h"

namespace reloc {

// laser.detection_probability at `range_m` (per metre of range, the last entry beyond; 1 when
// the list is empty).
double DetectionProbability(const config::Laser& laser, double range_m);

// Whether a bearing (radians, from the robot's heading) is inside laser.field_of_view_deg,
// `margin_rad` inside its edges (a view all around has none).
bool InFieldOfView(const config::Laser& laser, double bearing_rad, double margin_rad = 0.0);

}  // namespace reloc
