#include "reloc/pipeline/pipeline.h"

#include <algorithm>
#include <chrono>
#include <stdexcept>

#include "reloc/common/point_index.h"
#include "reloc/dataset/dataset_source.h"
#include "reloc/detector/detector.h"
#include "reloc/seif/local_mapper.h"
#include "reloc/simulator/simulator.h"

namespace reloc::pipeline {

struct InProcessPipeline::Impl {
  Impl(const config::Scenario& s, std::vector<config::Relocator> schemes, const Oracles& o)
      : scenario(s),
        oracles(o),
        source(MakeSensorSource(s, 1)),
        detector(s.detector(), s.laser()),
        mapper(s.seif(), s.laser()),
        map(source->global_map()) {
    if (o.closure && o.by_cluster) {
      clusters = LandmarkClusters(source->world_landmarks(), 2.0 * s.laser().range_sigma_m());
    }
    for (const auto& options : schemes) {
      relocators.emplace_back(options, s.seed());
      std::string why;
      relocators.back().SetGlobalMap(map, &why);  // a valid scenario always has a usable map
    }
  }
  config::Scenario scenario;
  Oracles oracles;
  std::unique_ptr<SensorSource> source;
  detector::LandmarkDetector detector;
  seif::LocalMapper mapper;
  GlobalMap map;
  std::vector<relocator::IncrementalRansac> relocators;
  std::map<int, int> clusters;  // oracles.by_cluster
  MoverOwners mover_owners;     // oracles.movers_hidden
};

InProcessPipeline::InProcessPipeline(const config::Scenario& scenario,
                                     std::vector<config::Relocator> schemes,
                                     const Oracles& oracles)
    : impl_(std::make_unique<Impl>(scenario, std::move(schemes), oracles)) {}

InProcessPipeline::~InProcessPipeline() = default;

bool InProcessPipeline::done() const { return impl_->source->done(); }

std::uint32_t InProcessPipeline::viewpoint_count() const {
  return impl_->source->viewpoint_count();
}

const GlobalMap& InProcessPipeline::global_map() const { return impl_->map; }

const relocator::IncrementalRansac& InProcessPipeline::relocator(std::size_t k) const {
  return impl_->relocators[k];
}

const std::vector<Pose2>& InProcessPipeline::true_poses() const {
  return impl_->source->true_poses();
}

namespace {
double MsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
      .count();
}
}  // namespace

ViewpointResult InProcessPipeline::Next() {
  const auto sim_start = std::chrono::steady_clock::now();
  const SensorViewpoint v = impl_->source->Next();
  const double simulator_ms = MsSince(sim_start);
  const auto detector_start = std::chrono::steady_clock::now();
  const auto detection = impl_->detector.Process(v.odometry, v.scan);
  const double detector_ms = MsSince(detector_start);
  const Features features = FeaturesOf(v, detection.static_indices, impl_->oracles);
  ViewpointResult result;
  result.simulator_ms = simulator_ms;
  result.detector_ms = detector_ms;
  result.seq = v.scan.stamp.seq;
  result.true_robot_in_world = v.truth.robot_in_world;
  const auto start = std::chrono::steady_clock::now();
  const seif::LocalMapUpdate update =
      MapViewpoint(impl_->mapper, v, features, impl_->oracles, &impl_->clusters);
  result.local_map = seif::ToLocalMap(update);
  if (impl_->oracles.movers_hidden) {
    impl_->mover_owners.Count(v, features, update);
    impl_->mover_owners.Hide(&result.local_map);
  }
  result.seif_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  for (auto& relocator : impl_->relocators) {
    result.estimates.push_back(*relocator.Process(result.local_map));
  }
  return result;
}

std::string OraclesName(const Oracles& oracles) {
  if (oracles.movers_pose_free) return "movers-pose-free";
  if (oracles.movers_hidden) return "movers-hidden";
  if (oracles.closure) return oracles.by_cluster ? "closure-cluster" : "closure";
  if (oracles.detector && oracles.association) return "both";
  if (oracles.detector) return "detector";
  if (oracles.association) return "association";
  return "none";
}

namespace {
// Every ablation the tools offer (OraclesName names each).
constexpr Oracles kOracleChoices[] = {{false, false, false},
                                      {true, false, false},
                                      {false, true, false},
                                      {true, true, false},
                                      {false, false, true},
                                      {false, false, true, true},
                                      {false, false, false, false, true},
                                      {false, false, false, false, false, true}};
}  // namespace

const std::vector<std::string>& OracleNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> out;
    for (const Oracles& o : kOracleChoices) out.push_back(OraclesName(o));
    return out;
  }();
  return names;
}

bool ParseOracles(const std::string& name, Oracles* oracles) {
  for (const Oracles& o : kOracleChoices) {
    if (name == OraclesName(o)) {
      *oracles = o;
      return true;
    }
  }
  return false;
}

Features FeaturesOf(const SensorViewpoint& v,
                    const std::vector<std::size_t>& static_indices,
                    const Oracles& oracles) {
  Features features;
  features.stamp = v.scan.stamp;
  features.max_range_m = v.scan.max_range_m;
  auto add = [&](std::size_t i) {
    features.returns.push_back(v.scan.returns[i]);
    features.scan_indices.push_back(static_cast<std::uint32_t>(i));
  };
  if (oracles.detector) {
    for (std::size_t i = 0; i < v.truth.returns.size() && i < v.scan.returns.size(); ++i) {
      if (v.truth.returns[i].landmark_id >= 0) add(i);
    }
  } else {
    for (const auto i : static_indices) add(i);
  }
  return features;
}

std::vector<std::int64_t> TrueLabels(const SensorViewpoint& v, const Features& features) {
  // Moving objects' ids past every landmark id (both are int32 in the ground truth).
  constexpr std::int64_t kObjectOffset = std::int64_t{1} << 32;
  std::vector<std::int64_t> labels;
  labels.reserve(features.scan_indices.size());
  for (const auto i : features.scan_indices) {
    const TrueReturn& t = v.truth.returns.at(i);
    labels.push_back(t.landmark_id >= 0 ? t.landmark_id : kObjectOffset + t.object_id);
  }
  return labels;
}

std::map<int, int> LandmarkClusters(const std::map<int, Eigen::Vector2d>& landmarks,
                                    double within_m) {
  std::vector<int> ids;
  std::vector<Eigen::Vector2d> points;
  std::map<int, int> parent;
  for (const auto& [id, p] : landmarks) {
    ids.push_back(id);
    points.push_back(p);
    parent[id] = id;
  }
  const auto root = [&](int id) {
    while (parent.at(id) != id) id = parent.at(id);
    return id;
  };
  const PointIndex2d index(points);
  std::vector<std::size_t> near;
  for (std::size_t a = 0; a < ids.size(); ++a) {
    index.RadiusSearch(points[a], within_m, &near);
    for (const std::size_t b : near) {
      const int ra = root(ids[a]), rb = root(ids[b]);
      if (ra != rb) parent[std::max(ra, rb)] = std::min(ra, rb);
    }
  }
  std::map<int, int> cluster;
  for (const int id : ids) cluster[id] = root(id);
  return cluster;
}

seif::LocalMapUpdate MapViewpoint(seif::LocalMapper& mapper,
                                  const SensorViewpoint& v,
                                  const Features& features,
                                  const Oracles& oracles,
                                  const std::map<int, int>* clusters) {
  if (oracles.association) {
    return mapper.ProcessWithKnownCorrespondences(v.odometry, features, TrueLabels(v, features));
  }
  if (oracles.closure) {
    std::vector<std::int64_t> landmarks;  // the true landmark of each return, -1 for a mover
    landmarks.reserve(features.scan_indices.size());
    for (const auto i : features.scan_indices) {
      const int landmark = v.truth.returns.at(i).landmark_id;
      if (landmark >= 0 && oracles.by_cluster) {
        if (clusters == nullptr)
          throw std::logic_error("MapViewpoint: by_cluster without clusters");
        landmarks.push_back(clusters->at(landmark));
      } else {
        landmarks.push_back(landmark);
      }
    }
    return mapper.ProcessWithKnownClosures(v.odometry, features, landmarks);
  }
  if (oracles.movers_pose_free) {
    std::vector<bool> movers;
    movers.reserve(features.scan_indices.size());
    for (const auto i : features.scan_indices) {
      movers.push_back(v.truth.returns.at(i).landmark_id < 0);
    }
    return mapper.ProcessWithPoseFreeReturns(v.odometry, features, movers);
  }
  return mapper.Process(v.odometry, features);
}

void MoverOwners::Count(const SensorViewpoint& v,
                        const Features& features,
                        const seif::LocalMapUpdate& update) {
  for (std::size_t r = 0; r < update.return_landmarks.size(); ++r) {
    const int k = update.return_landmarks[r];
    if (k < 0) continue;
    auto& [mover, landmark] = returns_[static_cast<std::uint32_t>(k)];
    ++(v.truth.returns.at(features.scan_indices.at(r)).landmark_id < 0 ? mover : landmark);
  }
}

bool MoverOwners::MoverOwned(std::uint32_t id) const {
  const auto it = returns_.find(id);
  return it != returns_.end() && it->second.first > it->second.second;
}

void MoverOwners::Hide(LocalMap* local) const {
  auto& features = local->features;
  features.erase(std::remove_if(features.begin(),
                                features.end(),
                                [&](const LocalMapFeature& f) { return MoverOwned(f.id); }),
                 features.end());
  auto& observed = local->observed_ids;
  observed.erase(
      std::remove_if(
          observed.begin(), observed.end(), [&](std::uint32_t id) { return MoverOwned(id); }),
      observed.end());
}

std::unique_ptr<SensorSource> MakeSensorSource(const config::Scenario& scenario,
                                               std::uint64_t run_id) {
  if (scenario.has_dataset()) {
    return std::make_unique<dataset::DatasetSource>(
        scenario, dataset::ResolveDatasetDirectory(scenario), run_id);
  }
  return std::make_unique<sim::Simulator>(scenario, run_id);
}

const SensorSource& InProcessPipeline::source() const { return *impl_->source; }

config::Relocator SchemeOptions(const config::Scenario& scenario,
                                config::Relocator::Scheme scheme) {
  config::Relocator options = scenario.relocator();
  options.set_scheme(scheme);
  return options;
}

}  // namespace reloc::pipeline
