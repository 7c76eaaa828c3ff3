#include "reloc/seif/local_mapper.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "reloc/common/range_bearing.h"

namespace reloc::seif {
namespace {

// Before the Mahalanobis test, a landmark farther than this from a return's point is no candidate.
constexpr double kCandidateRadiusM = 2.0;

struct Pair {
  double d2;
  std::size_t return_index;
  int landmark;
};

}  // namespace

LocalMap ToLocalMap(const LocalMapUpdate& update) {
  LocalMap map;
  map.stamp = update.stamp;
  map.robot_in_local = update.robot_in_local;
  map.features.reserve(update.features.size());
  for (const auto& f : update.features) {
    map.features.push_back(LocalMapFeature{f.id, f.position_m, f.first_seq});
  }
  map.observed_ids = update.observed_ids;
  return map;
}

LocalMapper::LocalMapper(const config::Seif& options, const config::Laser& laser)
    : options_(options), seif_(options) {
  const double sb = laser.bearing_sigma_deg() * kDegToRad;
  q_ << laser.range_sigma_m() * laser.range_sigma_m(), 0.0, 0.0, sb * sb;
}

bool LocalMapper::Move(const OdometryStep& odometry) {
  const bool finite =
      odometry.prev_from_current.IsFinite() && std::isfinite(odometry.sigma_forward_m) &&
      std::isfinite(odometry.sigma_lateral_m) && std::isfinite(odometry.sigma_theta_rad);
  if (!finite) {
    ++stats_.rejected_odometry;
    PredictLostStep();
    return false;
  }
  seif_.Predict(odometry);
  last_step_ = odometry;
  return true;
}

void LocalMapper::PredictLostStep() {
  ++stats_.lost_steps;
  OdometryStep guess = last_step_;
  const double length = last_step_.prev_from_current.translation().norm();
  guess.sigma_forward_m =
      std::max(guess.sigma_forward_m, options_.lost_step_translation_sigma_ratio() * length);
  guess.sigma_lateral_m =
      std::max(guess.sigma_lateral_m, options_.lost_step_translation_sigma_ratio() * length);
  guess.sigma_theta_rad = std::max(guess.sigma_theta_rad, options_.lost_step_rotation_sigma_rad());
  seif_.Predict(guess);
}

LocalMapUpdate LocalMapper::Coast(const OdometryStep& odometry) {
  ++stats_.viewpoints;
  Move(odometry);
  seif_.Recover();
  return Snapshot(odometry.stamp);
}

LocalMapUpdate LocalMapper::LoseStep(const StampedSeq& stamp) {
  ++stats_.viewpoints;
  PredictLostStep();
  seif_.Recover();
  return Snapshot(stamp);
}

LocalMapUpdate LocalMapper::Process(const OdometryStep& odometry, const Features& features) {
  ++stats_.viewpoints;
  const std::uint64_t seq = features.stamp.seq;
  LocalMapUpdate update;
  update.return_landmarks.assign(features.returns.size(), -1);
  if (!Move(odometry)) {
    // The robot moved by an unknown step (predicted with lost-step noise): too uncertain to
    // place these returns. Skip them; the next viewpoint's measurements correct the pose.
    seif_.Recover();
    LocalMapUpdate skipped = Snapshot(features.stamp);
    skipped.return_landmarks = std::move(update.return_landmarks);
    return skipped;
  }
  const Pose2 robot = seif_.robot();
  const Eigen::Vector3d robot_state = seif_.mean().head<3>();
  const Eigen::Matrix3d robot_cov = seif_.information().row(0).at(0).inverse();

  // Candidates: landmarks observed in the last viewpoints, and the active ones.
  std::vector<int> candidates = seif_.ActiveLandmarks();
  for (const auto& viewpoint : recent_)
    candidates.insert(candidates.end(), viewpoint.begin(), viewpoint.end());
  std::sort(candidates.begin(), candidates.end());
  candidates.erase(std::unique(candidates.begin(), candidates.end()), candidates.end());

  std::vector<Pair> pairs;
  std::vector<bool> valid(features.returns.size(), false);
  for (std::size_t i = 0; i < features.returns.size(); ++i) {
    const RangeBearing& z = features.returns[i];
    // Below a millimetre a return has no usable bearing (and a landmark there no Jacobian).
    if (!std::isfinite(z.range_m) || !std::isfinite(z.bearing_rad) || !(z.range_m > 1e-3)) {
      ++stats_.rejected_returns;
      continue;
    }
    valid[i] = true;
    const Eigen::Vector2d point = ReturnToPoint(robot, z);
    for (const int k : candidates) {
      const Eigen::Vector2d m = seif_.landmark(k);
      if ((m - point).squaredNorm() > kCandidateRadiusM * kCandidateRadiusM) continue;
      RangeBearingModel model;
      if (!LinearizeRangeBearing(robot_state, m, &model)) continue;
      const auto& hx = model.h_robot;
      const auto& hm = model.h_landmark;
      const auto& row = seif_.information().row(k + 1);
      const auto self = row.find(k + 1);
      if (self == row.end()) continue;  // no information yet
      const Eigen::Matrix2d landmark_cov = self->second.topLeftCorner<2, 2>().inverse();
      const Eigen::Matrix2d s =
          hx * robot_cov * hx.transpose() + hm * landmark_cov * hm.transpose() + q_;
      const Eigen::Vector2d innovation = RangeBearingInnovation(z, model);
      const double d2 = innovation.dot(s.inverse() * innovation);
      if (d2 <= options_.association_chi2()) pairs.push_back(Pair{d2, i, k});
    }
  }
  std::sort(pairs.begin(), pairs.end(), [](const Pair& a, const Pair& b) {
    return a.d2 < b.d2 ||
           (a.d2 == b.d2 && (a.return_index < b.return_index ||
                             (a.return_index == b.return_index && a.landmark < b.landmark)));
  });
  std::vector<int> observed;
  std::vector<bool> landmark_taken(candidates.size(), false);  // by slot in `candidates`
  for (const Pair& p : pairs) {
    const auto slot = static_cast<std::size_t>(
        std::lower_bound(candidates.begin(), candidates.end(), p.landmark) - candidates.begin());
    if (update.return_landmarks[p.return_index] >= 0 || landmark_taken[slot]) continue;
    update.return_landmarks[p.return_index] = p.landmark;
    landmark_taken[slot] = true;
  }

  // Matched returns update their landmarks; the others go through the provisional list.
  for (std::size_t i = 0; i < features.returns.size(); ++i) {
    if (!valid[i]) continue;
    const RangeBearing& z = features.returns[i];
    int k = update.return_landmarks[i];
    if (k >= 0) {
      ++stats_.associations;
    } else {
      const Eigen::Vector2d point = ReturnToPoint(robot, z);
      Provisional* match = nullptr;
      double best = options_.provisional_distance_m() * options_.provisional_distance_m();
      for (auto& candidate : provisional_) {
        const double d2 = (candidate.position_m - point).squaredNorm();
        if (candidate.last_seq + 1 == seq && d2 <= best) {
          best = d2;
          match = &candidate;
        }
      }
      if (match == nullptr) {
        provisional_.push_back(Provisional{point, 1, seq});
        match = &provisional_.back();
      } else {
        // Checked against the first position (kept): a drifting chain never gets promoted.
        ++match->sightings;
        match->last_seq = seq;
      }
      if (match->sightings < options_.provisional_sightings()) continue;
      k = seif_.AddLandmark(point);
      match->last_seq = 0;  // promoted: dropped below without counting
      match->sightings = 0;
      first_seq_.push_back(seq);
      ++stats_.landmarks_created;
      update.return_landmarks[i] = k;
    }
    if (seif_.Observe(k, z, q_)) observed.push_back(k);
  }
  // Provisional entries not seen now are dropped (a landmark must be seen in consecutive views).
  provisional_.erase(std::remove_if(provisional_.begin(),
                                    provisional_.end(),
                                    [&](const Provisional& p) {
                                      if (p.last_seq == seq) return false;
                                      if (p.sightings > 0) ++stats_.provisional_dropped;
                                      return true;
                                    }),
                     provisional_.end());

  seif_.Sparsify(observed);
  seif_.Recover();
  recent_.push_back(observed);
  if (recent_.size() > options_.association_window_viewpoints()) recent_.erase(recent_.begin());

  LocalMapUpdate out = Snapshot(features.stamp);
  out.observed_ids.assign(observed.begin(), observed.end());
  std::sort(out.observed_ids.begin(), out.observed_ids.end());
  out.return_landmarks = std::move(update.return_landmarks);
  return out;
}

LocalMapUpdate LocalMapper::Snapshot(const StampedSeq& stamp) const {
  LocalMapUpdate out;
  out.stamp = stamp;
  out.robot_in_local = seif_.robot();
  out.features.reserve(static_cast<std::size_t>(seif_.landmark_count()));
  for (int k = 0; k < seif_.landmark_count(); ++k) {
    out.features.push_back(
        MappedFeature{static_cast<std::uint32_t>(k), seif_.landmark(k), first_seq_[k]});
  }
  return out;
}

}  // namespace reloc::seif
