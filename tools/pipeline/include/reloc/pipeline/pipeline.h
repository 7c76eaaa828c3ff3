#pragma once
// The in-process pipeline: the same cores as the DDS nodes (simulator or dataset player, landmark
// detector, SEIF local mapper, one incremental RANSAC per scheme), wired by function calls, one
// viewpoint at a time. The evaluation sweep and the tests run it; given one scenario and seed it
// gives the estimates the multi-process pipeline gives in lockstep.

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "reloc/common/sensor_source.h"
#include "reloc/common/types.h"
#include "reloc/relocator/incremental_ransac.h"
#include "reloc/seif/local_mapper.h"
#include "scenario.pb.h"

namespace reloc::pipeline {

struct ViewpointResult {
  std::uint64_t seq = 0;
  Pose2 true_robot_in_world;
  LocalMap local_map;
  double simulator_ms = 0.0;  // this viewpoint's motion, objects and scan
  double detector_ms = 0.0;
  double seif_ms = 0.0;
  std::vector<Estimate> estimates;  // one per scheme, in the given order
};

// Ablations: stages replaced by ground truth, to attribute a failure to a stage. Evaluation
// only: the services never read ground truth; only the in-process tools offer these.
struct Oracles {
  // Only the returns of true landmarks reach SEIF (every one, first sightings too), instead of
  // the detector's choice.
  bool detector = false;
  // SEIF is told which object each return came from (known correspondences), and still
  // estimates the robot and the landmark positions.
  bool association = false;
  // SEIF's own association, with loop closures known: a landmark return it leaves unpaired is
  // paired with the landmark its true landmark created before (LocalMapper::
  // ProcessWithKnownClosures; movers get no such help). Not with the two above.
  bool closure = false;
  // With closure: the closure known only to the cluster (LandmarkClusters at 2 range sigmas):
  // an unpaired return is paired with the landmark its true landmark's cluster created first,
  // whichever member that was. What knowing "which cluster" alone would buy.
  bool by_cluster = false;
  // SEIF's own association, but a mover's return updates its landmark alone, never the robot's
  // pose (LocalMapper::ProcessWithPoseFreeReturns): what the movers' returns do to the filter.
  bool movers_pose_free = false;
  // The published local map without the landmarks most of whose returns so far came from
  // movers: what the movers do to the relocator's matching, the filter unchanged.
  bool movers_hidden = false;
};

// "none", "detector", "association", "both", "closure", "closure-cluster" (the names the
// tools' --oracle takes).
std::string OraclesName(const Oracles& oracles);
bool ParseOracles(const std::string& name, Oracles* oracles);
// Every name ParseOracles takes, "none" first.
const std::vector<std::string>& OracleNames();

// Clusters of landmarks: the connected components under "within within_m of each other"; each
// landmark id mapped to its cluster's smallest id.
std::map<int, int> LandmarkClusters(const std::map<int, Eigen::Vector2d>& landmarks,
                                    double within_m);

class InProcessPipeline {
 public:
  // `scenario` must be valid; `schemes`: the relocator options of each scheme (the scenario's
  // relocator section with the scheme and anything else changed).
  InProcessPipeline(const config::Scenario& scenario,
                    std::vector<config::Relocator> schemes,
                    const Oracles& oracles = {});
  ~InProcessPipeline();

  bool done() const;
  std::uint32_t viewpoint_count() const;
  ViewpointResult Next();

  const GlobalMap& global_map() const;
  const relocator::IncrementalRansac& relocator(std::size_t k) const;
  const std::vector<Pose2>& true_poses() const;  // start, then every viewpoint
  const SensorSource& source() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The features SEIF receives for a viewpoint: the detector's static returns (`static_indices`
// into the scan), or with oracles.detector every true landmark return.
Features FeaturesOf(const SensorViewpoint& v,
                    const std::vector<std::size_t>& static_indices,
                    const Oracles& oracles);
// Per feature return, the object it truly came from (landmark id, or a moving object's id
// offset past every landmark id): the labels of SEIF's known-correspondence ablation.
std::vector<std::int64_t> TrueLabels(const SensorViewpoint& v, const Features& features);
// One viewpoint of the mapper: Process, or with oracles.association the known-correspondence
// update labelled by TrueLabels, or with oracles.closure the known-closure one (each return's
// true landmark, -1 for a mover; with oracles.by_cluster its cluster in `clusters`, which must
// then hold every landmark), or with oracles.movers_pose_free the movers' returns kept from
// updating the pose.
seif::LocalMapUpdate MapViewpoint(seif::LocalMapper& mapper,
                                  const SensorViewpoint& v,
                                  const Features& features,
                                  const Oracles& oracles,
                                  const std::map<int, int>* clusters = nullptr);
// oracles.movers_hidden: per map landmark, how many of its returns came from movers and from
// landmarks, over a run; Hide takes the mover-owned ones out of a local map.
class MoverOwners {
 public:
  void Count(const SensorViewpoint& v,
             const Features& features,
             const seif::LocalMapUpdate& update);
  void Hide(LocalMap* local) const;

 private:
  bool MoverOwned(std::uint32_t id) const;
  std::map<std::uint32_t, std::pair<int, int>> returns_;  // id -> (mover, landmark) returns
};

// The scenario's sensor source: the dataset player when it names a dataset (found as
// ResolveDatasetDirectory finds it), else the simulator. Throws ConfigError.
std::unique_ptr<SensorSource> MakeSensorSource(const config::Scenario& scenario,
                                               std::uint64_t run_id);

// The scenario's relocator options with `scheme` set.
config::Relocator SchemeOptions(const config::Scenario& scenario, config::Relocator::Scheme scheme);

}  // namespace reloc::pipeline
