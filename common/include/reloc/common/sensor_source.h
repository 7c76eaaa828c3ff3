#pragma once
// What publishes a run on the sensor topics: the simulator, or a dataset player. A source is a
// sequence of viewpoints (odometry since the previous one, the id-free scan, the ground truth only
// the evaluator may read) over one global map; the source node (reloc/node/source_node.h) and the
// in-process pipeline drive any of them the same way. No DDS.

#include <Eigen/Core>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "reloc/common/types.h"

namespace reloc {

struct SensorViewpoint {
  OdometryStep odometry;
  Scan scan;
  GroundTruth truth;
};

class SensorSource {
 public:
  virtual ~SensorSource() = default;

  virtual std::uint64_t run_id() const = 0;
  // The robot whose viewpoints it plays (1, 2, ...; the samples' header.robot).
  virtual std::uint32_t robot() const = 0;
  // The global map with this run's header (seq 0).
  virtual GlobalMap global_map() const = 0;
  virtual RunInfo run_info(bool finished) const = 0;
  virtual std::uint32_t viewpoint_count() const = 0;
  // Seq of the viewpoint Next() returns (1-based); > viewpoint_count() when done.
  virtual std::uint64_t next_seq() const = 0;
  bool done() const { return next_seq() > viewpoint_count(); }
  // The next viewpoint. Requires !done().
  virtual SensorViewpoint Next() = 0;
  // Evaluation only (like ground truth): the true robot poses, the start then one per viewpoint,
  // and the world's landmarks by the landmark_id ground truth gives their returns.
  virtual const std::vector<Pose2>& true_poses() const = 0;
  virtual std::map<int, Eigen::Vector2d> world_landmarks() const = 0;
  // One line about what is played (for the log).
  virtual std::string Describe() const = 0;
};

}  // namespace reloc
