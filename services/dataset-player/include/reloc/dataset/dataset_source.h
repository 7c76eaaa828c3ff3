#pragma once
// A recorded dataset as a SensorSource: the robot's own data, cut into viewpoints, on the same
// topics as the simulator. No DDS.
//
// Viewpoints (the rule; scenario.proto's Dataset gives the numbers): one per camera frame, the
// measurements of one time stamp (within frame_tolerance_s), in the part played (start_s,
// duration_s, inside the span every file of the robot covers). A frame less than min_period_s
// after the previous viewpoint, or with less than min_travel_m travelled since it, is skipped
// (counted). Per viewpoint:
//   odometry  the robot's velocity commands integrated exactly from the previous viewpoint's time
//             (the first: from the start of the part played) to the frame's; sigmas from the
//             scenario's odometry model (forward and lateral: translation_sigma_ratio * d;
//             heading: as the simulator's), since the data has none of its own;
//   scan      the frame's returns (range, bearing), sorted by bearing, without identities;
//             returns beyond laser.max_range_m and unknown barcodes are dropped (counted);
//   truth     the motion-capture pose at the frame's time (interpolated), and per return the
//             landmark (subject 6-20) or robot (1-5: a moving object) it came from.
// The global map is the landmark ground truth, altered by change.ratio (MOVED: a share of the
// map's landmarks placed uniformly in the mapped area; ADDED: that share left out of the map;
// REMOVED: as many map points that nothing in the world is at), seeded by the scenario's seed.

#include <cstdint>
#include <map>
#include <ostream>
#include <set>
#include <string>
#include <vector>

#include "reloc/common/sensor_source.h"
#include "reloc/dataset/mrclam.h"
#include "scenario.pb.h"

namespace reloc::dataset {

struct DatasetCounts {
  std::uint64_t frames = 0;            // camera frames in the part played
  std::uint64_t skipped_frames = 0;    // by min_period_s / min_travel_m
  std::uint64_t returns = 0;           // in the viewpoints' scans
  std::uint64_t robot_returns = 0;     // of those, from another robot
  std::uint64_t beyond_range = 0;      // dropped: range > laser.max_range_m
  std::uint64_t unknown_barcodes = 0;  // dropped: a barcode Barcodes.dat does not list
  std::uint64_t removed_returns = 0;   // dropped: a landmark change.kind REMOVED took away
};

// The dataset folder the scenario names: `override_dir` when set, else dataset.directory as an
// absolute path, under $RELOC_DATA_DIR, or under the shared data folder beside the project.
// Throws ConfigError listing where it looked.
std::string ResolveDatasetDirectory(const config::Scenario& scenario,
                                    const std::string& override_dir = "");

class DatasetSource;
// The sources of a run: one per robot of dataset.robots (a fleet), or dataset.robot's alone; run
// id 0. They share the global map (the landmarks and the change are the dataset's and the seed's,
// not a robot's); a robot's source is the one a run of that robot alone plays. Throws ConfigError
// as DatasetSource does.
std::vector<DatasetSource> ReadFleet(const config::Scenario& scenario,
                                     const std::string& directory);

class DatasetSource : public SensorSource {
 public:
  // Reads and cuts the whole part played (throws ConfigError on a malformed file, naming file
  // and line, or when the part played holds no frame). `scenario` must be valid, with a dataset.
  DatasetSource(const config::Scenario& scenario,
                const std::string& directory,
                std::uint64_t run_id);

  std::uint64_t run_id() const override { return run_id_; }
  std::uint32_t robot() const override {
    return static_cast<std::uint32_t>(scenario_.dataset().robot());
  }
  GlobalMap global_map() const override;
  RunInfo run_info(bool finished) const override;
  std::uint32_t viewpoint_count() const override {
    return static_cast<std::uint32_t>(viewpoints_.size());
  }
  std::uint64_t next_seq() const override { return next_; }
  SensorViewpoint Next() override;
  const std::vector<Pose2>& true_poses() const override { return poses_; }
  std::map<int, Eigen::Vector2d> world_landmarks() const override { return world_; }
  std::string Describe() const override;

  // A copy for another run (a resume takes a run id over): the same viewpoints, from the first.
  void set_run_id(std::uint64_t run_id) {
    run_id_ = run_id;
    next_ = 1;
  }
  const DatasetCounts& counts() const { return counts_; }
  // Per global-map landmark: whether it was altered by the change (moved, or a map point nothing
  // is at), for pictures and evaluation.
  const std::vector<bool>& map_changed() const { return map_changed_; }
  // Viewpoint times in the dataset's clock (s).
  const std::vector<double>& times() const { return times_; }

 private:
  void BuildMap(const MrclamRobotData& data);
  void Cut(const MrclamRobotData& data);

  config::Scenario scenario_;
  std::string directory_;
  std::uint64_t run_id_;
  GlobalMap map_;
  std::vector<bool> map_changed_;
  std::map<int, int> map_index_of_subject_;  // unchanged landmarks only
  std::map<int, bool> changed_subject_;      // landmarks moved or left out of the map
  std::set<int> removed_;                    // REMOVED: their returns are dropped
  std::map<int, Eigen::Vector2d> world_;     // subject -> position, removed ones left out
  std::vector<SensorViewpoint> viewpoints_;
  std::vector<Pose2> poses_;
  std::vector<double> times_;
  DatasetCounts counts_;
  double start_t_ = 0.0;
  std::uint64_t next_ = 1;
};

// The sensor-simulator's --describe for a dataset: one JSON line (the same keys: scenario, seed,
// change_ratio, landmarks, changed, global_map_landmarks, moving_objects, viewpoints,
// path_length_m, mean_returns_per_scan, dead_reckoning_goal_error_m and _heading_error_rad,
// mapped_area) and, when `map_csv` is set, the global map as CSV (x_m,y_m,changed). Returns the
// exit status.
int PrintDescription(const config::Scenario& scenario,
                     const std::string& directory,
                     std::ostream& out,
                     const std::string& map_csv);

}  // namespace reloc::dataset
