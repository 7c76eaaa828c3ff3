#include "reloc/pipeline/pipeline.h"

#include <chrono>

#include "reloc/dataset/dataset_source.h"
#include "reloc/detector/detector.h"
#include "reloc/seif/local_mapper.h"
#include "reloc/simulator/simulator.h"

namespace reloc::pipeline {

struct InProcessPipeline::Impl {
  Impl(const config::Scenario& s, std::vector<config::Relocator> schemes)
      : scenario(s),
        source(MakeSensorSource(s, 1)),
        detector(s.detector(), s.laser()),
        mapper(s.seif(), s.laser()),
        map(source->global_map()) {
    for (const auto& options : schemes) {
      relocators.emplace_back(options, s.seed());
      std::string why;
      relocators.back().SetGlobalMap(map, &why);  // a valid scenario always has a usable map
    }
  }
  config::Scenario scenario;
  std::unique_ptr<SensorSource> source;
  detector::LandmarkDetector detector;
  seif::LocalMapper mapper;
  GlobalMap map;
  std::vector<relocator::IncrementalRansac> relocators;
};

InProcessPipeline::InProcessPipeline(const config::Scenario& scenario,
                                     std::vector<config::Relocator> schemes)
    : impl_(std::make_unique<Impl>(scenario, std::move(schemes))) {}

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
  Features features;
  features.stamp = v.scan.stamp;
  features.max_range_m = v.scan.max_range_m;
  for (const auto i : detection.static_indices) {
    features.returns.push_back(v.scan.returns[i]);
    features.scan_indices.push_back(static_cast<std::uint32_t>(i));
  }
  ViewpointResult result;
  result.simulator_ms = simulator_ms;
  result.detector_ms = detector_ms;
  result.seq = v.scan.stamp.seq;
  result.true_robot_in_world = v.truth.robot_in_world;
  const auto start = std::chrono::steady_clock::now();
  result.local_map = seif::ToLocalMap(impl_->mapper.Process(v.odometry, features));
  result.seif_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  for (auto& relocator : impl_->relocators) {
    result.estimates.push_back(*relocator.Process(result.local_map));
  }
  return result;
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
