#pragma once
// Core data types that flow between stages. They mirror the IDL topic types (idl/*.idl) without
// any DDS dependency; reloc/node/convert.h converts between the two.

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "reloc/common/se2.h"

namespace reloc {

// Identifies one viewpoint of one robot of one run. seq counts each robot's viewpoints from 1; 0
// means "before the first viewpoint". robot 0 is every robot's (the global map, the run info).
struct StampedSeq {
  std::uint64_t run_id = 0;
  std::uint64_t seq = 0;
  std::int64_t stamp_ns = 0;
  std::uint32_t robot = 0;
};

struct RangeBearing {
  double range_m = 0.0;
  double bearing_rad = 0.0;
};

// Measured motion between two consecutive viewpoints, in the earlier robot frame.
struct OdometryStep {
  StampedSeq stamp;
  Pose2 prev_from_current;
  double sigma_forward_m = 0.0;
  double sigma_lateral_m = 0.0;
  double sigma_theta_rad = 0.0;
};

struct Scan {
  StampedSeq stamp;
  double max_range_m = 0.0;
  std::vector<RangeBearing> returns;
};

// The returns of one viewpoint judged static by the landmark detector, with their scan indices.
struct Features {
  StampedSeq stamp;
  double max_range_m = 0.0;
  std::vector<RangeBearing> returns;
  std::vector<std::uint32_t> scan_indices;
};

// SEIF's output at one viewpoint: the robot and the whole local map in the start frame.
struct LocalMapFeature {
  std::uint32_t id = 0;
  Eigen::Vector2d position_m = Eigen::Vector2d::Zero();
  std::uint64_t first_seq = 0;
};

struct LocalMap {
  StampedSeq stamp;
  std::uint64_t map_id = 0;  // changes when the mapper starts over (restart, new run)
  Pose2 robot_in_local;
  std::vector<LocalMapFeature> features;
  std::vector<std::uint32_t> observed_ids;  // covisibility: observed at this viewpoint
};

struct TrueReturn {
  std::int32_t landmark_id = -1;
  std::int32_t map_index = -1;
  std::int32_t object_id = -1;
  bool changed = false;
};

struct GroundTruth {
  StampedSeq stamp;
  Pose2 robot_in_world;
  std::vector<TrueReturn> returns;
};

struct GlobalMap {
  StampedSeq stamp;
  Box2 mapped_area;
  std::vector<Eigen::Vector2d> landmarks;
};

// One robot of a run: its samples have seq 1 .. viewpoint_count.
struct RobotRun {
  std::uint32_t robot = 0;
  std::uint32_t viewpoint_count = 0;
};

struct RunInfo {
  StampedSeq stamp;
  std::string scenario_name;
  std::uint64_t seed = 0;
  double change_ratio = 0.0;
  std::uint32_t viewpoint_count = 0;  // all robots' together
  std::vector<RobotRun> robots;       // in robot order, each once
  std::string mode;
  bool finished = false;
};

// Converts a range-bearing return seen from `robot` to a point in the robot's parent frame.
inline Eigen::Vector2d ReturnToPoint(const Pose2& robot, const RangeBearing& r) {
  const double a = robot.theta() + r.bearing_rad;
  return robot.translation() + r.range_m * Eigen::Vector2d(std::cos(a), std::sin(a));
}

// The inverse: the return a point of the robot's parent frame would give from `robot`.
inline RangeBearing PointToReturn(const Pose2& robot, const Eigen::Vector2d& point) {
  const Eigen::Vector2d d = point - robot.translation();
  return RangeBearing{d.norm(), NormalizeAngle(std::atan2(d.y(), d.x()) - robot.theta())};
}

// d ReturnToPoint / d (range, bearing) for a robot heading `theta`: maps a return's noise to the
// point's covariance, J Q J^T.
inline Eigen::Matrix2d ReturnJacobian(double theta, const RangeBearing& r) {
  const double a = theta + r.bearing_rad;
  Eigen::Matrix2d j;
  j << std::cos(a), -r.range_m * std::sin(a), std::sin(a), r.range_m * std::cos(a);
  return j;
}

}  // namespace reloc
