#pragma once
// The sensor simulator core: steps a robot along the scenario's path and produces, per viewpoint,
// the noisy odometry, the id-free laser scan (landmarks and moving objects alike) and the ground
// truth that only the evaluator may read. No DDS; deterministic given the scenario and the robot.
// A fleet (scenario.fleet) is one Simulator per robot over the same world and moving objects;
// each robot's laser also sees the others at their poses of the same viewpoint (returns of
// moving objects numbered after the scenario's objects: object id count + r - 1 for robot r).
//
// Sensor models (scenario.proto gives the parameters):
//   odometry  t_meas = (1 + e_t) t,  e_t ~ N(0, translation_sigma_ratio^2)
//             dtheta_meas = dtheta + bias * d + e_r,
//             e_r ~ N(0, (rotation_sigma_ratio * |dtheta|)^2 + heading_sigma^2 * d),  d = |t|
//   laser     every landmark and object within max_range_m of the true pose, with
//             range + N(0, range_sigma^2) and bearing + N(0, bearing_sigma^2), sorted by bearing.

#include <cstdint>
#include <memory>
#include <vector>

#include "reloc/common/point_index.h"
#include "reloc/common/rng.h"
#include "reloc/common/sensor_source.h"
#include "reloc/common/types.h"
#include "reloc/simulator/world.h"
#include "scenario.pb.h"

namespace reloc::sim {

struct MovingObject {
  Eigen::Vector2d position_m;
  double heading_rad = 0.0;
  double speed_mps = 0.0;
};

using Viewpoint = SensorViewpoint;

class Simulator : public SensorSource {
 public:
  // The scenario must be valid (reloc::CheckScenario). `run_id` goes into every header; `robot`
  // (1 .. fleet.robots, 0: fleet.robot) is the robot of the fleet this one plays.
  Simulator(const config::Scenario& scenario, std::uint64_t run_id, std::uint32_t robot = 0);

  const World& world() const { return world_; }
  std::uint64_t run_id() const override { return run_id_; }
  std::uint32_t robot() const override { return robot_; }
  GlobalMap global_map() const override;
  RunInfo run_info(bool finished) const override;
  std::uint32_t viewpoint_count() const override {
    return static_cast<std::uint32_t>(poses_.size() - 1);
  }
  std::uint64_t next_seq() const override { return next_; }
  // Advances the robot and the moving objects to the next viewpoint and senses. Requires !done().
  Viewpoint Next() override;
  std::string Describe() const override;

  // The scan part alone at an arbitrary pose with the objects' current positions (benchmarks).
  void SenseAt(const Pose2& robot_in_world, Scan* scan, GroundTruth* truth);

  const std::vector<Pose2>& true_poses() const override { return poses_; }
  std::map<int, Eigen::Vector2d> world_landmarks() const override;
  const std::vector<MovingObject>& objects() const { return objects_; }

 private:
  OdometryStep MeasureOdometry(const Pose2& from, const Pose2& to);
  void MoveObjects(double dt_s);

  config::Scenario scenario_;
  std::uint64_t run_id_;
  std::uint32_t robot_;
  World world_;
  std::unique_ptr<PointIndex2d> landmark_index_;
  std::vector<Pose2> poses_;
  std::vector<std::vector<Pose2>> others_;  // the fleet's other robots' poses, by robot - 1
  std::uint64_t sensing_ = 0;               // the viewpoint being sensed (0: none, SenseAt alone)
  std::vector<MovingObject> objects_;
  RandomStream odometry_rng_;
  RandomStream laser_rng_;
  RandomStream object_rng_;
  double dt_s_;
  std::uint64_t next_ = 1;
  std::vector<std::size_t> scratch_indices_;
};

}  // namespace reloc::sim
