#pragma once
// The local mapper: SEIF SLAM from odometry and id-free features, in the start frame.
//
// Per viewpoint: the filter's motion update; then data association without ids. Each return's
// candidates are the landmarks seen within association_window_viewpoints (and the active ones)
// whose individual Mahalanobis distance d^2 = v^T S^-1 v passes association_chi2, with
// S = H_x Omega_xx^-1 H_x^T + H_m Omega_mm^-1 H_m^T + Q (conditional covariances: cheap, and the
// SEIF has no marginals). The returns are then associated jointly (joint_compatibility.h: one
// robot pose under all of them, two returns of a viewpoint never one landmark), or each on its own
// nearest first. Landmarks the sensor cannot tell apart (closer than the resolution radius,
// resolution_range_sigmas x the range sigma) are one landmark: a return left unpaired that close
// to a landmark is absorbed, and landmarks that come that close are merged. A return still
// unpaired goes to a provisional list and becomes a landmark only when seen again
// (provisional_sightings times in consecutive viewpoints, within provisional_distance_m): a
// single stray return never enters the map. Then the measurement updates, sparsification (the
// observed landmarks stay active) and amortized recovery.
//
// The published local map holds the confirmed landmarks only: observed over confirm_span_s and
// not drifting (the velocity fitted to a landmark's observed positions against time, see
// scenario.proto). A landmark merged into another or found drifting leaves the map.

#include <cstdint>
#include <deque>
#include <map>
#include <memory>
#include <vector>

#include "reloc/common/point_index.h"
#include "reloc/common/types.h"
#include "reloc/seif/landmark_record.h"
#include "reloc/seif/rigidity.h"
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
  std::uint64_t associations = 0;            // returns matched to an existing landmark
  std::uint64_t absorbed_returns = 0;        // unpaired, within the resolution of a landmark
  std::uint64_t ambiguous_returns = 0;       // compatible with two landmarks alike (margin)
  std::uint64_t outlier_returns = 0;         // known correspondence failing the gate
  std::uint64_t merged_landmarks = 0;        // left the map: within the resolution of another
  std::uint64_t drifting_landmarks = 0;      // left the map: not static
  std::uint64_t joint_budget_exhausted = 0;  // viewpoints whose joint search hit its budget
  std::uint64_t landmarks_created = 0;       // provisional entries promoted
  std::uint64_t provisional_dropped = 0;
  std::uint64_t rejected_returns = 0;   // non-finite or non-positive range
  std::uint64_t rejected_odometry = 0;  // non-finite odometry (replaced by a lost step)
  std::uint64_t lost_steps = 0;         // predicted without odometry (LoseStep or rejected)
  // Returns that updated their landmark alone: not yet confirmed static (localize_confirm_s),
  // or flagged so (ProcessWithPoseFreeReturns).
  std::uint64_t unconfirmed_returns = 0;
};

// The local map a mapper update publishes (the seif node and the in-process pipeline).
LocalMap ToLocalMap(const LocalMapUpdate& update);

class LocalMapper {
 public:
  LocalMapper(const config::Seif& options, const config::Laser& laser);

  // One viewpoint: odometry from the previous viewpoint, and its static features.
  LocalMapUpdate Process(const OdometryStep& odometry, const Features& features);
  // The same with known correspondences (SLAM with known data association, Probabilistic
  // Robotics 10.2): `labels[i]` names the object feature return i came from; the first return of
  // a label creates its landmark, every later one updates it. No gating, no provisional list.
  // For evaluation only (the ablations of the tools, where the labels come from ground truth):
  // no service calls it.
  LocalMapUpdate ProcessWithKnownCorrespondences(const OdometryStep& odometry,
                                                 const Features& features,
                                                 const std::vector<std::int64_t>& labels);
  // Its own association, with loop closures known: a return that its association leaves
  // unpaired, whose label (`labels[i]`, or -1: none) created a landmark before, is paired with
  // that landmark (if alive and not paired this viewpoint), whatever the gate says; a landmark a
  // labelled return creates is that label's. For evaluation only (the tools' closure oracle,
  // labels from ground truth): what closing loops would buy, apart from the rest of association.
  LocalMapUpdate ProcessWithKnownClosures(const OdometryStep& odometry,
                                          const Features& features,
                                          const std::vector<std::int64_t>& labels);
  // Its own association, but a return with `pose_free[i]` updates its landmark alone, never the
  // robot's pose (as a landmark not yet confirmed static does under localize_confirm_s). For
  // evaluation only (the tools' movers-pose-free ablation, flags from ground truth).
  LocalMapUpdate ProcessWithPoseFreeReturns(const OdometryStep& odometry,
                                            const Features& features,
                                            const std::vector<bool>& pose_free);
  // A viewpoint without features: the robot moved. The map observes nothing new.
  LocalMapUpdate Coast(const OdometryStep& odometry);
  // A viewpoint whose odometry never arrived: the robot moved by an unknown step. Predicts the
  // last applied step again with the lost-step noise (config::Seif); its features are not used.
  LocalMapUpdate LoseStep(const StampedSeq& stamp);

  const Seif& filter() const { return seif_; }
  // Whether landmark k (a filter index) is in the published map: alive, confirmed static, and
  // observed within the last publish_travel_m of the robot's path (config::Seif).
  bool Published(int k) const;
  // Whether landmark k's returns update the robot's pose: always, or with localize_confirm_s
  // while it is confirmed static (rigidity()).
  bool Localizes(int k) const;
  const PairRigidity& rigidity() const { return rigidity_; }
  const MapperStats& stats() const { return stats_; }

 private:
  struct Provisional {
    Eigen::Vector2d position_m;
    std::uint32_t sightings = 1;
    std::uint64_t last_seq = 0;
  };
  bool Move(const OdometryStep& odometry);
  // given: known correspondences (every return's object), or with `closures_only` the labels
  // of ProcessWithKnownClosures; nullptr: the mapper's own association.
  LocalMapUpdate Associate(const OdometryStep& odometry,
                           const Features& features,
                           const std::vector<std::int64_t>* given,
                           bool closures_only = false,
                           const std::vector<bool>* pose_free = nullptr);
  // The dead-reckoning variance and path length a (predicted) step adds.
  void AccrueOdometry(const OdometryStep& step);
  // The landmarks observed in the last viewpoints and the active ones, ascending, once each.
  std::vector<int> RecentAndActive() const;
  // The live landmarks a viewpoint's returns are tested against, ascending: the landmarks of the
  // last viewpoints, the active ones, and any within a return's reach (the gate over the
  // return's point covariance under the robot's, plus a margin: `reach_m`, per return) in the
  // landmark index or created since it was built (rebuilt every kIndexRebuildViewpoints).
  std::vector<int> Candidates(const Pose2& robot,
                              const Eigen::Matrix3d& robot_cov,
                              const Features& features,
                              std::vector<double>* reach_m);
  void AddLandmarkRecord(std::uint64_t seq, double t_s);
  // ProcessWithKnownClosures: the landmark `label` created, if alive and not in `paired`; -1.
  int KnownClosure(std::int64_t label, const std::vector<std::int32_t>& paired) const;
  void Record(int k, const Eigen::Vector2d& point, double t_s);
  // Merges the landmarks observed now with any live landmark within the resolution radius.
  void MergeUnresolved(const std::vector<int>& observed);
  void PredictLostStep();
  LocalMapUpdate Snapshot(const StampedSeq& stamp) const;

  config::Seif options_;
  Eigen::Matrix2d q_;
  Seif seif_;
  std::vector<LandmarkRecord> landmarks_;  // per filter landmark
  double resolution_m_ = 0.0;
  // Dead reckoning's variance accumulated over the run: translation (m^2, forward + lateral) and
  // heading (rad^2). What accrued since a landmark was last observed is added to its covariance
  // in the association tests: the robot's error relative to a landmark it has not seen for a
  // while grows with the motion since (the SEIF's conditional covariances do not show it).
  Eigen::Vector2d odometry_variance_ = Eigen::Vector2d::Zero();
  double travelled_m_ = 0.0;  // the odometry's path length so far
  // Landmark means indexed every kIndexRebuildViewpoints (nanoflann, via PointIndex2d): the
  // association's candidates near each return, whatever the map size; landmarks created since
  // the last build are checked one by one.
  std::shared_ptr<const PointIndex2d> index_;  // immutable: copies of the mapper share it
  int indexed_count_ = 0;
  std::uint64_t viewpoints_since_index_ = 0;
  std::vector<Provisional> provisional_;
  std::vector<std::vector<int>> recent_;  // landmarks observed in each of the last viewpoints
  MapperStats stats_;
  OdometryStep last_step_;  // the last applied odometry: a lost step's prediction
  std::map<std::int64_t, int> landmark_of_label_;  // known correspondences or closures only
  PairRigidity rigidity_;                          // used with localize_confirm_s
};

}  // namespace reloc::seif
