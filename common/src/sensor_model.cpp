#include "reloc/common/sensor_model.h"

#include <algorithm>
#include <cmath>

#include "reloc/common/se2.h"

namespace reloc {

double DetectionProbability(const config::Laser& laser, double range_m) {
  const int n = laser.detection_probability_size();
  if (n == 0) return 1.0;
  const double bin = std::floor(std::max(range_m, 0.0));
  const int k = bin < n ? static_cast<int>(bin) : n - 1;
  return laser.detection_probability(k);
}

bool InFieldOfView(const config::Laser& laser, double bearing_rad, double margin_rad) {
  const double half = 0.5 * laser.field_of_view_deg() * kDegToRad;
  if (half >= M_PI) return true;  // all around: no edges
  return std::abs(NormalizeAngle(bearing_rad)) <= half - margin_rad;
}

}  // namespace reloc
