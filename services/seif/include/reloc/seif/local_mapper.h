#pragma once
// The local mapper: SEIF SLAM from odometry and id-free features, in the start frame.
//
// Per viewpoint: the filter's motion update; then data association without ids: each feature's
// return is matched to the landmark of least Mahalanobis distance d^2 = v^T S^-1 v, with
// S = H_x Omega_xx^-1 H_x^T + H_m Omega_mm^-1 H_m^T + Q (conditional covariances: cheap, and the
// SEIF has no marginals), below association_chi2, one return per landmark, nearest first, among
// the landmarks seen within association_window_viewpoints. A return that matches none goes to a
// provisional list and becomes a landmark only when seen again (provisional_sightings times in
// consecutive viewpoints, within provisional_distance_m): a single stray return never enters the
// map. Then the measurement updates, sparsification (the observed landmarks stay active) and
// amortized recovery.

#include <cstdint>
#include <deque>
#include <vector>

#include "reloc/common/types.h"
#include "reloc/seif/seif.h"
#include "scenario.pb.h"

namespace reloc::seif {

struct MappedFeature {
  std::uint32_t id = 0;  // the landmark's index: stable over the run
  Eigen::Vector2d position_m = Eigen::Vector2d::Zero();  // local frame
  std::uint64_t first_seq = 0;
};

struct LocalMapUpdate {
  StampedSeq stamp;
  Pose2 robot_in_local;
  std::vector<MappedFeature> features;      // the whole map
  std::vector<std::uint32_t> observed_ids;  // landmarks observed at this viewpoint
  // Per feature return of this viewpoint: the landmark it was associated with (or created), or
  // -1 (provisional, or rejected). Evaluation reads it; the relocator does not need it.
  std::vector<std::int32_t> return_landmarks;
};

struct MapperStats {
  std::uint64_t viewpoints = 0;
  std::uint64_t associations = 0;       // returns matched to an existing landmark
  std::uint64_t landmarks_created = 0;  // provisional entries promoted
  std::uint64_t provisional_dropped = 0;
  std::uint64_t rejected_returns = 0;   // non-finite or non-positive range
  std::uint64_t rejected_odometry = 0;  // non-finite odometry (replaced by a lost step)
  std::uint64_t lost_steps = 0;         // predicted without odometry (LoseStep or rejected)
};

// The local map a mapper update publishes (the seif node and the in-process pipeline).
LocalMap ToLocalMap(const LocalMapUpdate& update);

class LocalMapper {
 public:
  LocalMapper(const config::Seif& options, const config::Laser& laser);

  // One viewpoint: odometry from the previous viewpoint, and its static features.
  LocalMapUpdate Process(const OdometryStep& odometry, const Features& features);
  // A viewpoint without features: the robot moved. The map observes nothing new.
  LocalMapUpdate Coast(const OdometryStep& odometry);
  // A viewpoint whose odometry never arrived: the robot moved by an unknown step. Predicts the
  // last applied step again with the lost-step noise (config::Seif); its features are not used.
  LocalMapUpdate LoseStep(const StampedSeq& stamp);

  const Seif& filter() const { return seif_; }
  const MapperStats& stats() const { return stats_; }

 private:
  struct Provisional {
    Eigen::Vector2d position_m;
    std::uint32_t sightings = 1;
    std::uint64_t last_seq = 0;
  };
  bool Move(const OdometryStep& odometry);
  void PredictLostStep();
  LocalMapUpdate Snapshot(const StampedSeq& stamp) const;

  config::Seif options_;
  Eigen::Matrix2d q_;
  Seif seif_;
  std::vector<std::uint64_t> first_seq_;  // per landmark
  std::vector<Provisional> provisional_;
  std::vector<std::vector<int>> recent_;  // landmarks observed in each of the last viewpoints
  MapperStats stats_;
  OdometryStep last_step_;  // the last applied odometry: a lost step's prediction
};

}  // namespace reloc::seif
