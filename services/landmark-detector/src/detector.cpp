#include "reloc/detector/detector.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

namespace reloc::detector {
namespace {

// Longer than this between viewpoints, or backwards in time, and predictions mean nothing.
constexpr double kMaxPredictionGapS = 10.0;

struct Candidate {
  double distance_m;
  std::size_t return_index;
  std::size_t track_index;
};

}  // namespace

LandmarkDetector::LandmarkDetector(const config::Detector& options, const config::Laser& laser)
    : options_(options),
      range_sigma_m_(laser.range_sigma_m()),
      bearing_sigma_rad_(laser.bearing_sigma_deg() * kDegToRad) {}

void LandmarkDetector::Reset() {
  tracks_.clear();
  odom_from_robot_ = Pose2();
  has_last_ = false;
  ++stats_.resets;
}

void LandmarkDetector::Advance(const OdometryStep& odometry) {
  const Pose2& step = odometry.prev_from_current;
  if (!step.IsFinite()) {
    // The motion is unknown: predicting through it would poison every track.
    ++stats_.rejected_odometry;
    Reset();
    return;
  }
  const std::int64_t stamp_ns = odometry.stamp.stamp_ns;
  const std::uint64_t seq = odometry.stamp.seq;
  if (has_last_) {
    const double dt_s = static_cast<double>(stamp_ns - last_stamp_ns_) * 1e-9;
    // A skipped viewpoint means this odometry is relative to a pose the tracks never saw.
    if (seq != last_seq_ + 1 || !(dt_s > 0.0 && dt_s <= kMaxPredictionGapS)) {
      Reset();
    } else {
      for (auto& track : tracks_) track.Predict(dt_s, options_.accel_sigma_mps2());
    }
  }
  odom_from_robot_ = odom_from_robot_ * step;
  last_stamp_ns_ = stamp_ns;
  last_seq_ = seq;
  has_last_ = true;
}

void LandmarkDetector::Coast(const OdometryStep& odometry) {
  Advance(odometry);
  for (auto& track : tracks_) track.Miss();
  DropStaleTracks();
}

void LandmarkDetector::DropStaleTracks() {
  const double lifetime_s = options_.track_lifetime_s();
  tracks_.erase(std::remove_if(tracks_.begin(),
                               tracks_.end(),
                               [&](const Track& t) {
                                 const double unseen_s =
                                     static_cast<double>(last_stamp_ns_ - t.last_seen_ns()) * 1e-9;
                                 return t.misses() > options_.track_lifetime_viewpoints() ||
                                        (lifetime_s > 0.0 && unseen_s > lifetime_s);
                               }),
                tracks_.end());
}

LandmarkDetector::Verdict LandmarkDetector::Judge(const Track& track) const {
  if (track.sightings() < options_.min_sightings() || track.span_s() < options_.confirm_span_s()) {
    return Verdict::kHeld;
  }
  if (track.IsMoving(options_.speed_threshold_mps(), options_.moving_chi2())) {
    return Verdict::kMoving;
  }
  return Verdict::kStatic;
}

bool LandmarkDetector::CorrectEgoMotion(const OdometryStep& odometry,
                                        const std::vector<Eigen::Vector2d>& points,
                                        const std::vector<Eigen::Matrix2d>& covariances,
                                        const std::vector<std::size_t>& track_of_return) {
  // The step's noise, rotated into the odometry frame: the prior on the pose correction.
  const double sf = odometry.sigma_forward_m, sl = odometry.sigma_lateral_m;
  const double st = odometry.sigma_theta_rad;
  if (!(sf > 0.0 && sl > 0.0 && st > 0.0)) return false;  // no noise model: nothing to weigh
  const double heading = odom_from_robot_.theta();
  Eigen::Matrix2d rot;
  rot << std::cos(heading), -std::sin(heading), std::sin(heading), std::cos(heading);
  Eigen::Matrix3d prior_cov = Eigen::Matrix3d::Zero();
  prior_cov.topLeftCorner<2, 2>() =
      rot * Eigen::Vector2d(sf * sf, sl * sl).asDiagonal() * rot.transpose();
  prior_cov(2, 2) = st * st;
  // Gauss-Newton on delta = (dx, dy, dtheta), the robot's pose moved by delta: the returns of
  // tracks judged static (and seen often enough to be) pull their points onto the tracks.
  Eigen::Matrix3d information = prior_cov.inverse();
  Eigen::Vector3d gradient = Eigen::Vector3d::Zero();
  int used = 0;
  const Eigen::Vector2d robot = odom_from_robot_.translation();
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (track_of_return[i] >= tracks_.size()) continue;
    const Track& track = tracks_[track_of_return[i]];
    if (track.sightings() < 3 || Judge(track) != Verdict::kStatic) continue;
    const Eigen::Vector2d& point = points[i];
    Eigen::Matrix<double, 2, 3> j;
    j << 1.0, 0.0, -(point.y() - robot.y()), 0.0, 1.0, point.x() - robot.x();
    const Eigen::Matrix2d w = (track.static_covariance() + covariances[i]).inverse();
    information += j.transpose() * w * j;
    gradient += j.transpose() * w * (track.static_position() - point);
    ++used;
  }
  if (used == 0) return false;
  const Eigen::Vector3d delta = information.ldlt().solve(gradient);
  if (!delta.allFinite()) return false;
  // Rotation about the robot's position, then the translation.
  odom_from_robot_ = Pose2(robot + delta.head<2>(), NormalizeAngle(heading + delta.z()));
  ++stats_.ego_corrections;
  return true;
}

Eigen::Matrix2d LandmarkDetector::ReturnCovariance(const RangeBearing& r) const {
  // Range-bearing noise mapped to the odometry frame: J diag(sr^2, sb^2) J^T.
  const Eigen::Matrix2d j = ReturnJacobian(odom_from_robot_.theta(), r);
  const Eigen::Vector2d variances(range_sigma_m_ * range_sigma_m_,
                                  bearing_sigma_rad_ * bearing_sigma_rad_);
  const double floor = options_.position_floor_sigma_m() * options_.position_floor_sigma_m();
  return j * variances.asDiagonal() * j.transpose() + floor * Eigen::Matrix2d::Identity();
}

Detection LandmarkDetector::Process(const OdometryStep& odometry, const Scan& scan) {
  Advance(odometry);
  ++stats_.viewpoints;
  Detection detection;

  // 1. Valid returns as points in the odometry frame.
  std::vector<std::size_t> valid;
  std::vector<Eigen::Vector2d> points;
  std::vector<Eigen::Matrix2d> covariances;
  for (std::size_t i = 0; i < scan.returns.size(); ++i) {
    const RangeBearing& r = scan.returns[i];
    if (!std::isfinite(r.range_m) || !std::isfinite(r.bearing_rad)) {
      ++stats_.rejected_nonfinite;
      ++detection.rejected;
      continue;
    }
    if (r.range_m <= 0.0 || (scan.max_range_m > 0.0 && r.range_m > scan.max_range_m * 1.01)) {
      ++stats_.rejected_range;
      ++detection.rejected;
      continue;
    }
    valid.push_back(i);
    points.push_back(ReturnToPoint(odom_from_robot_, r));
    covariances.push_back(ReturnCovariance(r));
  }
  if (scan.returns.empty()) ++stats_.empty_scans;
  stats_.returns += valid.size();

  // 2. Greedy one-to-one association, nearest first, inside both gates.
  std::vector<Candidate> candidates;
  const double gate = options_.gating_distance_m();
  for (std::size_t i = 0; i < points.size(); ++i) {
    for (std::size_t j = 0; j < tracks_.size(); ++j) {
      // Written as !(inside) so that a NaN distance is outside, never inside.
      const Eigen::Vector2d delta = points[i] - tracks_[j].position();
      if (!(std::abs(delta.x()) <= gate && std::abs(delta.y()) <= gate)) continue;
      const double distance = delta.norm();
      if (!(distance <= gate)) continue;
      if (!(tracks_[j].MahalanobisSquared(points[i], covariances[i]) <= options_.gate_chi2())) {
        continue;
      }
      candidates.push_back(Candidate{distance, i, j});
    }
  }
  std::sort(candidates.begin(), candidates.end(), [](const Candidate& a, const Candidate& b) {
    return a.distance_m < b.distance_m ||
           (a.distance_m == b.distance_m &&
            (a.return_index < b.return_index ||
             (a.return_index == b.return_index && a.track_index < b.track_index)));
  });
  constexpr std::size_t kNone = static_cast<std::size_t>(-1);
  std::vector<std::size_t> track_of_return(points.size(), kNone);
  std::vector<bool> track_taken(tracks_.size(), false);
  for (const auto& c : candidates) {
    if (track_of_return[c.return_index] != kNone || track_taken[c.track_index]) continue;
    track_of_return[c.return_index] = c.track_index;
    track_taken[c.track_index] = true;
  }

  // 2b. Ego-motion: the step's pose corrected by the returns of confirmed static tracks.
  if (options_.ego_motion_correction() &&
      CorrectEgoMotion(odometry, points, covariances, track_of_return)) {
    for (std::size_t i = 0; i < points.size(); ++i) {
      points[i] = ReturnToPoint(odom_from_robot_, scan.returns[valid[i]]);
      covariances[i] = ReturnCovariance(scan.returns[valid[i]]);
    }
  }

  // 3. Update, miss, create; then judge each return by its track.
  for (std::size_t j = 0; j < tracks_.size(); ++j) {
    if (!track_taken[j]) tracks_[j].Miss();
  }
  std::vector<std::size_t> track_index(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    if (track_of_return[i] != kNone) {
      tracks_[track_of_return[i]].Update(points[i], covariances[i], last_stamp_ns_);
      track_index[i] = track_of_return[i];
    } else {
      track_index[i] = tracks_.size();
      tracks_.emplace_back(next_track_id_++,
                           points[i],
                           covariances[i],
                           options_.initial_speed_sigma_mps(),
                           last_stamp_ns_);
    }
  }
  for (std::size_t i = 0; i < points.size(); ++i) {
    switch (Judge(tracks_[track_index[i]])) {
      case Verdict::kHeld:
        ++detection.held;
        break;
      case Verdict::kMoving:
        ++detection.moving;
        break;
      case Verdict::kStatic:
        detection.static_indices.push_back(valid[i]);
        break;
    }
  }
  DropStaleTracks();

  stats_.emitted += detection.static_indices.size();
  stats_.moving += detection.moving;
  stats_.held += detection.held;
  return detection;
}

}  // namespace reloc::detector
