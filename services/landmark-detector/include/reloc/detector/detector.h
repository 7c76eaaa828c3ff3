#pragma once
// The landmark detector core (the paper's section III-C): tracks every laser return across
// viewpoints and passes on those that are likely static landmarks, rejecting moving objects by
// their speed relative to the static surroundings. No DDS, no ground truth, deterministic.
//
// Per viewpoint (odometry t, scan t):
//  1. invalid returns (NaN or infinite range or bearing, range <= 0 or beyond max range) are
//     rejected and counted;
//  2. the robot's pose in the detector's odometry frame advances by the measured odometry, and
//     every track is predicted over the time since the last viewpoint; non-finite odometry, a
//     skipped viewpoint (seq not the last + 1) or a time step <= 0 or > 10 s resets the tracks;
//  3. each return becomes a point in the odometry frame with the covariance of its range and
//     bearing noise (plus a floor for odometry error); returns and tracks are matched greedily,
//     nearest first, one to one, within gating_distance_m and gate_chi2 of the prediction;
//  4. matched tracks are updated, unmatched returns start tracks, tracks missed more than
//     track_lifetime_viewpoints in a row (or unseen longer than track_lifetime_s) are deleted;
//  5. a return is judged static when its track has at least min_sightings sightings, its
//     sightings span at least confirm_span_s, and it is not moving (track.h). Returns of tracks
//     short of either are held back.

#include <cstdint>
#include <vector>

#include "reloc/common/types.h"
#include "reloc/detector/track.h"
#include "scenario.pb.h"

namespace reloc::detector {

// Counters over the detector's life (or since the last Reset for the per-run ones).
struct DetectorStats {
  std::uint64_t viewpoints = 0;
  std::uint64_t returns = 0;  // valid returns seen
  std::uint64_t emitted = 0;  // judged static
  std::uint64_t moving = 0;   // rejected as moving
  std::uint64_t held = 0;     // first sightings held back
  std::uint64_t rejected_nonfinite = 0;
  std::uint64_t rejected_range = 0;  // range <= 0 or beyond max range
  std::uint64_t empty_scans = 0;
  std::uint64_t rejected_odometry = 0;  // non-finite odometry: tracks reset
  std::uint64_t resets = 0;  // tracks forgotten: odometry missing, skipped or bad, time jump
  std::uint64_t ego_corrections = 0;  // viewpoints whose pose the static tracks corrected
};

struct Detection {
  std::vector<std::size_t> static_indices;  // indices into the scan's returns, ascending
  std::size_t moving = 0;
  std::size_t held = 0;
  std::size_t rejected = 0;
};

class LandmarkDetector {
 public:
  // `laser` gives the sensor noise model; `options` the detector's parameters (both validated).
  LandmarkDetector(const config::Detector& options, const config::Laser& laser);

  // One viewpoint: the odometry from the previous viewpoint's pose, and this viewpoint's scan.
  Detection Process(const OdometryStep& odometry, const Scan& scan);

  // A viewpoint whose scan is missing: the robot moved, the tracks are predicted, nothing seen.
  void Coast(const OdometryStep& odometry);

  // Forgets every track, e.g. when odometry is missing and the motion chain is broken.
  void Reset();

  const std::vector<Track>& tracks() const { return tracks_; }
  const DetectorStats& stats() const { return stats_; }
  const Pose2& odom_from_robot() const { return odom_from_robot_; }

 private:
  void Advance(const OdometryStep& odometry);
  void DropStaleTracks();
  // A track's returns: held (seen too few times or too briefly), moving, or static (emitted).
  enum class Verdict : std::uint8_t { kHeld, kMoving, kStatic };
  Verdict Judge(const Track& track) const;
  // Moves odom_from_robot_ by the least-squares correction that puts the returns (`points` and
  // `covariances` in the odometry frame, before the correction) of tracks judged static, seen at
  // least 3 times, onto them, weighed against the step's odometry noise; true if it moved.
  bool CorrectEgoMotion(const OdometryStep& odometry,
                        const std::vector<Eigen::Vector2d>& points,
                        const std::vector<Eigen::Matrix2d>& covariances,
                        const std::vector<std::size_t>& track_of_return);
  Eigen::Matrix2d ReturnCovariance(const RangeBearing& r) const;

  config::Detector options_;
  double range_sigma_m_;
  double bearing_sigma_rad_;
  Pose2 odom_from_robot_;
  std::int64_t last_stamp_ns_ = 0;
  std::uint64_t last_seq_ = 0;
  bool has_last_ = false;  // a previous viewpoint to predict from
  std::vector<Track> tracks_;
  std::uint32_t next_track_id_ = 0;
  DetectorStats stats_;
};

}  // namespace reloc::detector
