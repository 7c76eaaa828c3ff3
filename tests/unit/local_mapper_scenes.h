#pragma once
// Scripted scenes for the local mapper's unit tests (local_mapper_test.cpp,
// seif_rigidity_test.cpp). Pure core code: no DDS, no network.

#include <Eigen/Core>
#include <cmath>
#include <cstdint>
#include <vector>

#include "reloc/common/se2.h"
#include "reloc/common/types.h"
#include "scenario.pb.h"

namespace reloc::seif {

// Scripted scenes: a precise sensor, viewpoint t stamped t x dt_s, odometry `step` per viewpoint
// with small sigmas, and features from points in the robot's frame.
inline config::Laser PreciseLaser() {
  config::Laser laser;
  laser.set_range_sigma_m(0.05);
  laser.set_bearing_sigma_deg(0.5);
  return laser;
}
inline StampedSeq StampAt(int t, double dt_s) {
  return StampedSeq{1, static_cast<std::uint64_t>(t), std::llround(t * dt_s * 1e9), 1};
}
inline OdometryStep PreciseStep(const StampedSeq& stamp, const Pose2& step) {
  OdometryStep odometry;
  odometry.stamp = stamp;
  odometry.prev_from_current = step;
  odometry.sigma_forward_m = odometry.sigma_lateral_m = 0.001;
  odometry.sigma_theta_rad = 0.0005;
  return odometry;
}
inline Features FeaturesAt(const StampedSeq& stamp, const std::vector<Eigen::Vector2d>& in_robot) {
  Features f;
  f.stamp = stamp;
  f.max_range_m = 10.0;
  for (const Eigen::Vector2d& p : in_robot) {
    f.returns.push_back(RangeBearing{p.norm(), std::atan2(p.y(), p.x())});
    f.scan_indices.push_back(static_cast<std::uint32_t>(f.scan_indices.size()));
  }
  return f;
}

}  // namespace reloc::seif
