#include "seif_accuracy.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>

#include "batch_reference.h"
#include "reloc/common/point_index.h"
#include "reloc/detector/detector.h"
#include "reloc/relocator/rigid_fit.h"
#include "reloc/seif/local_mapper.h"

namespace reloc::eval {
namespace {

// The published local maps' composition, viewpoint by viewpoint (SeifAccuracy::published_*).
class PublishedMapTally {
 public:
  template <typename TruePosition>
  void Add(const std::vector<seif::MappedFeature>& features,
           const std::vector<std::map<int, std::uint64_t>>& returns_from,
           const TruePosition& true_position) {
    if (features.empty()) return;
    // Per owner, the published feature with the most returns from it; the others are copies.
    std::map<int, std::pair<std::uint64_t, std::size_t>> best;  // owner -> (returns, feature)
    std::size_t movers = 0, copies = 0;
    for (std::size_t f = 0; f < features.size(); ++f) {
      const std::size_t k = features[f].id;
      int owner = -1;
      std::uint64_t most = 0;
      if (k < returns_from.size()) {
        for (const auto& [truth, count] : returns_from[k]) {
          if (count > most) {
            most = count;
            owner = truth;
          }
        }
      }
      if (owner < 0) {
        ++movers;
        continue;
      }
      const auto [it, added] = best.try_emplace(owner, most, f);
      if (!added) {
        ++copies;
        if (most > it->second.first) it->second = {most, f};
      }
    }
    const double n = static_cast<double>(features.size());
    mover_share_ += static_cast<double>(movers) / n;
    copy_share_ += static_cast<double>(copies) / n;
    ++viewpoints_;
    std::vector<Eigen::Vector2d> mapped, truth;
    for (const auto& [owner, chosen] : best) {
      mapped.push_back(features[chosen.second].position_m);
      truth.push_back(true_position(owner));
    }
    Pose2 fit;
    if (mapped.size() < 3 || !relocator::FitRigid2d(mapped, truth, &fit)) return;
    double sum = 0.0;
    for (std::size_t i = 0; i < mapped.size(); ++i)
      sum += (fit * mapped[i] - truth[i]).squaredNorm();
    shapes_.push_back(std::sqrt(sum / static_cast<double>(mapped.size())));
  }

  void Finish(SeifAccuracy* result) {
    if (viewpoints_ == 0) return;
    result->published_mover_share = mover_share_ / static_cast<double>(viewpoints_);
    result->published_copy_share = copy_share_ / static_cast<double>(viewpoints_);
    if (shapes_.empty()) return;
    std::nth_element(shapes_.begin(), shapes_.begin() + shapes_.size() / 2, shapes_.end());
    result->published_shape_m = shapes_[shapes_.size() / 2];
  }

 private:
  double mover_share_ = 0.0, copy_share_ = 0.0;
  std::uint64_t viewpoints_ = 0;
  std::vector<double> shapes_;
};

}  // namespace

// `until_s` > 0: the run stops at the first viewpoint that far after the start, and the map is
// judged there (what the relocator has to work with by then). `trace`: one CSV line per feature
// return (what SEIF made of it beside the truth), or null.
SeifAccuracy MeasureSeif(const config::Scenario& scenario,
                         bool batch,
                         const pipeline::Oracles& oracles,
                         double until_s,
                         std::FILE* trace) {
  const auto source = pipeline::MakeSensorSource(scenario, 1);
  SensorSource& simulator = *source;
  detector::LandmarkDetector detector(scenario.detector(), scenario.laser());
  seif::LocalMapper mapper(scenario.seif(), scenario.laser());
  std::map<int, Eigen::Vector2d> world;  // landmark id -> world position
  world = simulator.world_landmarks();
  const Pose2 local_from_world = simulator.true_poses().front().Inverse();
  // Clusters: connected components of the true landmarks within 2 range sigmas of each other.
  const std::map<int, int> cluster =
      pipeline::LandmarkClusters(world, 2.0 * scenario.laser().range_sigma_m());
  const auto root = [&](int id) { return cluster.at(id); };
  const auto same_cluster = [&](int a, int b) {
    return a == b || (a >= 0 && b >= 0 && root(a) == root(b));
  };

  // Per SEIF landmark: the true landmark id of the return that created it (-1: a mover), and how
  // many of the returns placed on it came from each true landmark (the creator included). Its
  // owner, judged at the end, is the true landmark most of them came from: the creator alone
  // would misjudge a landmark whose first sightings mixed two neighbours and that then tracked
  // one of them.
  std::vector<int> creator;
  std::vector<std::map<int, std::uint64_t>> returns_from;
  std::vector<Eigen::Vector2d> dead_reckoning_position;
  Pose2 dead_reckoning;
  SeifAccuracy result;
  std::vector<double> costs;
  eval::BatchProblem problem;
  eval::BatchProblem true_problem;
  std::map<int, int> true_index;  // true landmark id -> landmark of true_problem
  problem.range_sigma_m = scenario.laser().range_sigma_m();
  problem.bearing_sigma_rad = scenario.laser().bearing_sigma_deg() * M_PI / 180.0;
  problem.min_translation_sigma_m = scenario.seif().min_translation_sigma_m();
  problem.min_rotation_sigma_rad = scenario.seif().min_rotation_sigma_rad();
  PublishedMapTally published;
  std::int64_t start_ns = -1;
  Pose2 goal_in_world = simulator.true_poses().back();
  while (!simulator.done()) {
    const SensorViewpoint v = simulator.Next();
    if (start_ns < 0) start_ns = v.scan.stamp.stamp_ns;
    const bool last =
        until_s > 0.0 && static_cast<double>(v.scan.stamp.stamp_ns - start_ns) * 1e-9 >= until_s;
    dead_reckoning = dead_reckoning * v.odometry.prev_from_current;
    const auto detection = detector.Process(v.odometry, v.scan);
    const Features features = pipeline::FeaturesOf(v, detection.static_indices, oracles);
    const auto start = std::chrono::steady_clock::now();
    const auto update = pipeline::MapViewpoint(mapper, v, features, oracles, &cluster);
    costs.push_back(
        std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - start)
            .count());
    problem.odometry.push_back(v.odometry);
    if (problem.poses.empty()) problem.poses.push_back(Pose2());  // the start
    problem.poses.push_back(update.robot_in_local);
    for (std::size_t f = 0; f < features.returns.size(); ++f) {
      const int id = v.truth.returns[features.scan_indices[f]].landmark_id;
      if (id < 0) continue;  // a moving object's return
      auto [it, added] = true_index.try_emplace(id, static_cast<int>(true_index.size()));
      if (added) {
        true_problem.landmarks.push_back(ReturnToPoint(update.robot_in_local, features.returns[f]));
      }
      true_problem.observations.push_back(eval::Observation{
          static_cast<std::size_t>(v.scan.stamp.seq), it->second, features.returns[f]});
    }
    const Pose2 true_robot = local_from_world * v.truth.robot_in_world;
    for (std::size_t f = 0; f < features.returns.size() && trace != nullptr; ++f) {
      const int k = update.return_landmarks[f];
      const int truth = v.truth.returns[features.scan_indices[f]].landmark_id;
      const bool created = k >= static_cast<int>(creator.size());
      const Eigen::Vector2d mapped =
          k >= 0 ? mapper.filter().landmark(k) : Eigen::Vector2d::Constant(std::nan(""));
      std::fprintf(trace,
                   "%llu,%.3f,%zu,%.4f,%.5f,%d,%d,%d,%d,%d,%.4f,%.4f,%.4f,%.4f,%.4f,%.5f,%.4f,%.4f,"
                   "%.5f\n",
                   static_cast<unsigned long long>(v.scan.stamp.seq),
                   static_cast<double>(v.scan.stamp.stamp_ns - start_ns) * 1e-9,
                   f,
                   features.returns[f].range_m,
                   features.returns[f].bearing_rad,
                   truth,
                   v.truth.returns[features.scan_indices[f]].object_id,
                   k,
                   created ? truth : (k >= 0 ? creator[k] : -1),
                   created ? 1 : 0,
                   mapped.x(),
                   mapped.y(),
                   update.robot_in_local.x(),
                   update.robot_in_local.y(),
                   update.robot_in_local.theta(),
                   true_robot.x(),
                   true_robot.y(),
                   true_robot.theta(),
                   NormalizeAngle(update.robot_in_local.theta() - true_robot.theta()));
    }
    for (std::size_t f = 0; f < features.returns.size(); ++f) {
      const int k = update.return_landmarks[f];
      if (k < 0) continue;
      problem.observations.push_back(
          eval::Observation{static_cast<std::size_t>(v.scan.stamp.seq), k, features.returns[f]});
      const int truth = v.truth.returns[features.scan_indices[f]].landmark_id;
      if (k >= static_cast<int>(creator.size())) {  // created now
        creator.resize(k + 1, -1);
        returns_from.resize(k + 1);
        dead_reckoning_position.resize(k + 1);
        creator[k] = truth;
        dead_reckoning_position[k] = ReturnToPoint(dead_reckoning, features.returns[f]);
      }
      ++returns_from[k][truth];
    }
    published.Add(
        update.features, returns_from, [&](int id) { return local_from_world * world.at(id); });
    if (last) {
      goal_in_world = v.truth.robot_in_world;
      break;
    }
  }
  const auto& filter = mapper.filter();
  std::vector<int> owner(creator.size(), -1);
  std::map<int, int> copies;  // true landmark -> map landmarks it owns
  for (std::size_t k = 0; k < owner.size(); ++k) {
    std::uint64_t most = 0;
    for (const auto& [truth, count] : returns_from[k]) {
      if (count > most) {
        most = count;
        owner[k] = truth;
      }
    }
    for (const auto& [truth, count] : returns_from[k]) {
      result.associations += count;
      if (truth != owner[k]) result.wrong_associations += count;
      if (!same_cluster(truth, owner[k])) result.wrong_cluster_associations += count;
    }
    if (owner[k] >= 0) ++copies[owner[k]];
  }
  for (const auto& [truth, count] : copies) result.duplicate_landmarks += count - 1;
  double sum = 0.0, dr_sum = 0.0;
  std::vector<Eigen::Vector2d> mapped, true_positions;
  for (int k = 0; k < filter.landmark_count(); ++k) {
    if (owner[k] < 0) {
      ++result.spurious_landmarks;
      continue;
    }
    const Eigen::Vector2d truth = local_from_world * world.at(owner[k]);
    mapped.push_back(filter.landmark(k));
    true_positions.push_back(truth);
    sum += (filter.landmark(k) - truth).squaredNorm();
    dr_sum += (dead_reckoning_position[k] - truth).squaredNorm();
    ++result.landmarks;
  }
  result.map_size = static_cast<std::size_t>(filter.landmark_count());
  const Pose2 goal_in_local = local_from_world * goal_in_world;
  if (Pose2 truth_from_map; relocator::FitRigid2d(mapped, true_positions, &truth_from_map)) {
    double shape = 0.0;
    for (std::size_t i = 0; i < mapped.size(); ++i) {
      shape += (truth_from_map * mapped[i] - true_positions[i]).squaredNorm();
    }
    result.shape_rms_m = std::sqrt(shape / static_cast<double>(mapped.size()));
    result.aligned_goal_error_m =
        ((truth_from_map * filter.robot()).translation() - goal_in_local.translation()).norm();
  }
  result.landmark_rms_m = std::sqrt(sum / std::max<std::uint64_t>(result.landmarks, 1));
  result.dead_reckoning_landmark_rms_m =
      std::sqrt(dr_sum / std::max<std::uint64_t>(result.landmarks, 1));
  const Pose2 goal = local_from_world * goal_in_world;
  result.goal_error_m = (filter.robot().translation() - goal.translation()).norm();
  result.robot_in_local = filter.robot();
  result.goal_error_along_m = filter.robot().x() - goal.x();
  result.goal_error_lateral_m = filter.robot().y() - goal.y();
  result.goal_heading_error_rad = std::abs(NormalizeAngle(filter.robot().theta() - goal.theta()));
  result.dead_reckoning_goal_error_m = (dead_reckoning.translation() - goal.translation()).norm();
  if (batch) {
    for (int k = 0; k < filter.landmark_count(); ++k)
      problem.landmarks.push_back(filter.landmark(k));
    const eval::BatchSolution solution = eval::SolveBatch(problem);
    if (!solution.converged) std::fprintf(stderr, "seif-eval: batch reference did not converge\n");
    double batch_sum = 0.0;
    for (int k = 0; k < filter.landmark_count(); ++k) {
      if (owner[k] < 0) continue;
      batch_sum += (solution.landmarks[k] - local_from_world * world.at(owner[k])).squaredNorm();
    }
    result.batch_landmark_rms_m =
        std::sqrt(batch_sum / std::max<std::uint64_t>(result.landmarks, 1));
    result.batch_goal_error_m = (solution.poses.back().translation() - goal.translation()).norm();

    true_problem.odometry = problem.odometry;
    true_problem.poses = problem.poses;
    true_problem.range_sigma_m = problem.range_sigma_m;
    true_problem.bearing_sigma_rad = problem.bearing_sigma_rad;
    true_problem.min_translation_sigma_m = problem.min_translation_sigma_m;
    true_problem.min_rotation_sigma_rad = problem.min_rotation_sigma_rad;
    const eval::BatchSolution truth_solution = eval::SolveBatch(true_problem);
    if (!truth_solution.converged) {
      std::fprintf(stderr, "seif-eval: true-association batch reference did not converge\n");
    }
    double true_sum = 0.0;
    for (const auto& [id, k] : true_index) {
      true_sum += (truth_solution.landmarks[k] - local_from_world * world.at(id)).squaredNorm();
    }
    result.true_batch_landmark_rms_m =
        std::sqrt(true_sum / std::max<std::size_t>(true_index.size(), 1));
    result.true_batch_goal_error_m =
        (truth_solution.poses.back().translation() - goal.translation()).norm();
  }
  published.Finish(&result);
  std::sort(costs.begin(), costs.end());
  result.median_us = costs[costs.size() / 2];
  result.max_us = costs.back();
  return result;
}

}  // namespace reloc::eval
