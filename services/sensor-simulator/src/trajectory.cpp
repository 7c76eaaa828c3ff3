#include "reloc/simulator/trajectory.h"

#include <cmath>

#include "reloc/common/scenario.h"

namespace reloc::sim {

std::vector<Pose2> TruePoses(const config::Path& path) {
  std::vector<Eigen::Vector2d> corners;
  corners.emplace_back(path.start().x_m(), path.start().y_m());
  for (const auto& w : path.waypoints()) corners.emplace_back(w.x_m(), w.y_m());
  corners.emplace_back(path.goal().x_m(), path.goal().y_m());

  const std::uint32_t n = ViewpointCount(path);
  std::vector<Pose2> poses;
  poses.reserve(n + 1);
  std::size_t segment = 0;
  double segment_start_s = 0.0;  // arc length at corners[segment]
  // The start heading is that of the first segment with a length (waypoints may repeat).
  double heading = 0.0;
  for (std::size_t i = 0; i + 1 < corners.size(); ++i) {
    const Eigen::Vector2d d = corners[i + 1] - corners[i];
    if (d.norm() > 0.0) {
      heading = std::atan2(d.y(), d.x());
      break;
    }
  }
  for (std::uint32_t k = 0; k <= n; ++k) {
    const double s = k * path.step_m();
    // Advance to the segment containing s; zero-length segments are skipped.
    while (segment + 1 < corners.size()) {
      const double length = (corners[segment + 1] - corners[segment]).norm();
      if (length > 0.0) {
        heading = std::atan2(corners[segment + 1].y() - corners[segment].y(),
                             corners[segment + 1].x() - corners[segment].x());
      }
      if (s <= segment_start_s + length + 1e-9 || segment + 2 == corners.size()) break;
      segment_start_s += length;
      ++segment;
    }
    const Eigen::Vector2d a = corners[segment];
    const Eigen::Vector2d b = corners[std::min(segment + 1, corners.size() - 1)];
    const double length = (b - a).norm();
    const double along = length > 0.0 ? std::min(s - segment_start_s, length) : 0.0;
    const Eigen::Vector2d position =
        length > 0.0 ? Eigen::Vector2d(a + (b - a) * (along / length)) : a;
    poses.emplace_back(position, heading);
  }
  return poses;
}

}  // namespace reloc::sim
