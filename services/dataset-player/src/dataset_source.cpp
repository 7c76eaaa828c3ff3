#include "reloc/dataset/dataset_source.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <numeric>
#include <random>

#include "reloc/common/config_error.h"
#include "reloc/common/rng.h"
#include "reloc/common/scenario.h"

namespace reloc::dataset {
namespace {

bool IsDatasetFolder(const std::filesystem::path& dir) {
  return std::filesystem::exists(dir / "Barcodes.dat");
}

}  // namespace

std::string ResolveDatasetDirectory(const config::Scenario& scenario,
                                    const std::string& override_dir) {
  std::vector<std::filesystem::path> candidates;
  if (!override_dir.empty()) {
    candidates.emplace_back(override_dir);
  } else {
    const std::filesystem::path dir = scenario.dataset().directory();
    if (dir.is_absolute()) {
      candidates.push_back(dir);
    } else {
      if (const char* env = std::getenv("RELOC_DATA_DIR"); env != nullptr && *env != '\0') {
        candidates.push_back(std::filesystem::path(env) / dir);
      }
      candidates.push_back(std::filesystem::path(RELOC_SOURCE_DIR) / ".." / "shared" / "data" /
                           dir);
    }
  }
  std::string looked;
  for (const auto& c : candidates) {
    if (IsDatasetFolder(c)) return std::filesystem::weakly_canonical(c).string();
    looked += "\n  " + c.string();
  }
  throw ConfigError("dataset '" + scenario.dataset().directory() +
                    "' not found (no Barcodes.dat) in:" + looked +
                    "\nset RELOC_DATA_DIR to the folder that holds it, or pass --dataset-dir");
}

std::vector<DatasetSource> ReadFleet(const config::Scenario& scenario,
                                     const std::string& directory) {
  std::vector<DatasetSource> fleet;
  if (scenario.dataset().robots_size() == 0) {
    fleet.emplace_back(scenario, directory, 0);
    return fleet;
  }
  for (const auto robot : scenario.dataset().robots()) {
    config::Scenario one = scenario;
    one.mutable_dataset()->set_robot(robot);
    one.mutable_dataset()->clear_robots();
    fleet.emplace_back(one, directory, 0);
    const GlobalMap first = fleet.front().global_map();
    const GlobalMap mine = fleet.back().global_map();
    if (mine.landmarks != first.landmarks) {
      throw ConfigError("dataset robots " + std::to_string(scenario.dataset().robots(0)) + " and " +
                        std::to_string(robot) +
                        " see different landmark maps: a fleet needs one map");
    }
  }
  return fleet;
}

DatasetSource::DatasetSource(const config::Scenario& scenario,
                             const std::string& directory,
                             std::uint64_t run_id)
    : scenario_(scenario), directory_(directory), run_id_(run_id) {
  const MrclamRobotData data = ReadMrclam(directory, static_cast<int>(scenario.dataset().robot()));
  BuildMap(data);
  Cut(data);
}

void DatasetSource::BuildMap(const MrclamRobotData& data) {
  Box2 area;
  if (scenario_.has_mapped_area()) {
    const auto& b = scenario_.mapped_area();
    area = Box2{b.min_x_m(), b.min_y_m(), b.max_x_m(), b.max_y_m()};
  } else {
    Eigen::Vector2d lo = data.landmarks.begin()->second, hi = lo;
    for (const auto& [subject, p] : data.landmarks) {
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    const double margin = scenario_.dataset().map_margin_m();
    area = Box2{lo.x() - margin, lo.y() - margin, hi.x() + margin, hi.y() + margin};
  }
  map_.mapped_area = area;

  std::vector<int> subjects;
  for (const auto& [subject, p] : data.landmarks) subjects.push_back(subject);
  const auto changed_count = static_cast<std::size_t>(
      std::llround(scenario_.change().ratio() * static_cast<double>(subjects.size())));
  RandomStream rng = MakeRandomStream(scenario_.seed(), "dataset-change");
  std::vector<int> order = subjects;
  std::shuffle(order.begin(), order.end(), rng);
  const std::set<int> changed(order.begin(), order.begin() + changed_count);
  std::uniform_real_distribution<double> ux(area.min_x_m, area.max_x_m);
  std::uniform_real_distribution<double> uy(area.min_y_m, area.max_y_m);
  const auto kind = scenario_.change().kind();
  for (const int subject : subjects) {
    const bool is_changed = changed.count(subject) > 0;
    if (is_changed && kind == config::Change::ADDED) {  // in the world, not in the map
      changed_subject_[subject] = true;
      world_[subject] = data.landmarks.at(subject);
      continue;
    }
    if (is_changed && kind == config::Change::MOVED) {  // the map has it in the wrong place
      changed_subject_[subject] = true;
      world_[subject] = data.landmarks.at(subject);
      map_.landmarks.emplace_back(ux(rng), uy(rng));
      map_changed_.push_back(true);
      continue;
    }
    // Unchanged, or REMOVED: in the map where it was; a removed one's returns are dropped (the
    // world no longer has it), so its map point stands for nothing.
    if (is_changed) removed_.insert(subject);
    if (!is_changed) world_[subject] = data.landmarks.at(subject);
    map_index_of_subject_[subject] = static_cast<int>(map_.landmarks.size());
    map_.landmarks.push_back(data.landmarks.at(subject));
    map_changed_.push_back(is_changed);
  }
}

void DatasetSource::Cut(const MrclamRobotData& data) {
  const auto& d = scenario_.dataset();
  const double lo = std::max(data.odometry.front().t, data.truth.front().t);
  const double hi = std::min(data.odometry.back().t, data.truth.back().t);
  const double start = lo + d.start_s();
  const double end = d.duration_s() > 0.0 ? std::min(hi, start + d.duration_s()) : hi;
  if (!(start < end)) {
    throw ConfigError("dataset robot " + std::to_string(d.robot()) + ": the part played (start_s " +
                      std::to_string(d.start_s()) + ") is past the end of its data");
  }
  start_t_ = start;
  poses_.push_back(InterpolatePose(data.truth, start));
  const auto& odometry_model = scenario_.odometry();
  const double max_range = scenario_.laser().max_range_m();

  double last_t = start;
  std::size_t i = 0;
  const auto& m = data.measurements;
  while (i < m.size() && m[i].t < start) ++i;
  while (i < m.size() && m[i].t <= end) {
    const std::size_t j = FrameEnd(m, i, d.frame_tolerance_s());
    const double t = m[i].t;
    ++counts_.frames;
    const Pose2 motion = IntegrateOdometry(data.odometry, last_t, t);
    if (t - last_t < d.min_period_s() || motion.translation().norm() < d.min_travel_m()) {
      ++counts_.skipped_frames;
      i = j;
      continue;
    }
    const std::uint64_t seq = viewpoints_.size() + 1;
    const StampedSeq stamp{run_id_,
                           seq,
                           static_cast<std::int64_t>(std::llround((t - start) * 1e9)),
                           static_cast<std::uint32_t>(d.robot())};
    SensorViewpoint v;
    v.odometry.stamp = stamp;
    v.odometry.prev_from_current = motion;
    const double dist = motion.translation().norm();
    v.odometry.sigma_forward_m = odometry_model.translation_sigma_ratio() * dist;
    v.odometry.sigma_lateral_m = odometry_model.translation_sigma_ratio() * dist;
    v.odometry.sigma_theta_rad =
        std::sqrt(std::pow(odometry_model.rotation_sigma_ratio() * std::abs(motion.theta()), 2) +
                  std::pow(odometry_model.heading_sigma_rad_per_sqrt_m(), 2) * dist);
    v.scan.stamp = stamp;
    v.scan.max_range_m = max_range;
    v.truth.stamp = stamp;
    v.truth.robot_in_world = InterpolatePose(data.truth, t);
    std::vector<std::pair<RangeBearing, TrueReturn>> returns;
    for (std::size_t k = i; k < j; ++k) {
      const auto subject = data.subject_of_barcode.find(m[k].barcode);
      if (subject == data.subject_of_barcode.end()) {
        ++counts_.unknown_barcodes;
        continue;
      }
      if (removed_.count(subject->second) > 0) {
        ++counts_.removed_returns;
        continue;
      }
      if (m[k].range_m > max_range) {
        ++counts_.beyond_range;
        continue;
      }
      TrueReturn truth;
      if (subject->second <= kMrclamRobots) {
        truth.object_id = subject->second;
        ++counts_.robot_returns;
      } else {
        truth.landmark_id = subject->second;
        const auto index = map_index_of_subject_.find(subject->second);
        truth.map_index = index == map_index_of_subject_.end() ? -1 : index->second;
        truth.changed = changed_subject_.count(subject->second) > 0;
      }
      returns.push_back({RangeBearing{m[k].range_m, NormalizeAngle(m[k].bearing_rad)}, truth});
    }
    std::stable_sort(returns.begin(), returns.end(), [](const auto& a, const auto& b) {
      return a.first.bearing_rad < b.first.bearing_rad;
    });
    for (const auto& [r, truth] : returns) {
      v.scan.returns.push_back(r);
      v.truth.returns.push_back(truth);
    }
    counts_.returns += returns.size();
    poses_.push_back(v.truth.robot_in_world);
    times_.push_back(t);
    viewpoints_.push_back(std::move(v));
    last_t = t;
    i = j;
  }
  if (viewpoints_.empty()) {
    throw ConfigError("dataset robot " + std::to_string(d.robot()) +
                      ": no camera frame in the part played");
  }
}

GlobalMap DatasetSource::global_map() const {
  GlobalMap map = map_;
  map.stamp = StampedSeq{run_id_, 0, 0, 0};
  return map;
}

RunInfo DatasetSource::run_info(bool finished) const {
  return MakeRunInfo(scenario_, run_id_, {RobotRun{robot(), viewpoint_count()}}, finished);
}

SensorViewpoint DatasetSource::Next() {
  SensorViewpoint v = viewpoints_.at(next_++ - 1);
  v.odometry.stamp.run_id = v.scan.stamp.run_id = v.truth.stamp.run_id = run_id_;
  return v;
}

std::string DatasetSource::Describe() const {
  const auto changed = std::count(map_changed_.begin(), map_changed_.end(), true);
  return "dataset " + directory_ + ", robot " + std::to_string(scenario_.dataset().robot()) + ": " +
         std::to_string(viewpoints_.size()) + " viewpoints (" + std::to_string(counts_.frames) +
         " camera frames, " + std::to_string(counts_.skipped_frames) + " skipped), " +
         std::to_string(counts_.returns) + " returns (" + std::to_string(counts_.robot_returns) +
         " from other robots; dropped: " + std::to_string(counts_.beyond_range) +
         " beyond range, " + std::to_string(counts_.unknown_barcodes) + " unknown barcodes, " +
         std::to_string(counts_.removed_returns) +
         " of removed landmarks), global map: " + std::to_string(map_.landmarks.size()) +
         " landmarks (" + std::to_string(changed) + " changed)";
}

int PrintDescription(const config::Scenario& scenario,
                     const std::string& directory,
                     std::ostream& out,
                     const std::string& map_csv) {
  DatasetSource source(scenario, directory, 0);
  Pose2 dead_reckoning = source.true_poses().front();
  double length = 0.0;
  for (std::size_t i = 1; i < source.true_poses().size(); ++i) {
    length +=
        (source.true_poses()[i].translation() - source.true_poses()[i - 1].translation()).norm();
  }
  std::size_t returns = 0;
  while (!source.done()) {
    const SensorViewpoint v = source.Next();
    dead_reckoning = dead_reckoning * v.odometry.prev_from_current;
    returns += v.scan.returns.size();
  }
  const Pose2& goal = source.true_poses().back();
  const GlobalMap map = source.global_map();
  const auto changed = std::count(source.map_changed().begin(), source.map_changed().end(), true);
  out << "{\"scenario\": \"" << scenario.name() << "\", \"seed\": " << scenario.seed()
      << ", \"change_ratio\": " << scenario.change().ratio()
      << ", \"landmarks\": " << source.world_landmarks().size() << ", \"changed\": " << changed
      << ", \"global_map_landmarks\": " << map.landmarks.size()
      << ", \"moving_objects\": " << kMrclamRobots - 1
      << ", \"viewpoints\": " << source.viewpoint_count() << ", \"path_length_m\": " << length
      << ", \"mean_returns_per_scan\": " << static_cast<double>(returns) / source.viewpoint_count()
      << ", \"dead_reckoning_goal_error_m\": "
      << (dead_reckoning.translation() - goal.translation()).norm()
      << ", \"dead_reckoning_goal_heading_error_rad\": "
      << NormalizeAngle(dead_reckoning.theta() - goal.theta()) << ", \"mapped_area\": ["
      << map.mapped_area.min_x_m << ", " << map.mapped_area.min_y_m << ", "
      << map.mapped_area.max_x_m << ", " << map.mapped_area.max_y_m << "]}\n";
  if (map_csv.empty()) return 0;
  std::ofstream csv(map_csv);
  csv << "x_m,y_m,changed\n";
  for (std::size_t i = 0; i < map.landmarks.size(); ++i) {
    csv << map.landmarks[i].x() << ',' << map.landmarks[i].y() << ','
        << (source.map_changed()[i] ? 1 : 0) << '\n';
  }
  if (!csv) {
    std::cerr << "dataset-player: cannot write " << map_csv << "\n";
    return 1;
  }
  return 0;
}

}  // namespace reloc::dataset
