#include "reloc/seif/local_mapper.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "reloc/common/range_bearing.h"
#include "reloc/seif/joint_compatibility.h"

namespace reloc::seif {

namespace {
PairRigidity::Options RigidityOptions(const config::Seif& options) {
  PairRigidity::Options o;
  o.min_span_s = options.localize_confirm_s();
  o.speed_mps = options.rigidity_speed_mps();
  o.z = options.rigidity_z();
  o.gap_s = options.rigidity_gap_s();
  return o;
}
}  // namespace

LocalMapper::LocalMapper(const config::Seif& options, const config::Laser& laser)
    : options_(options),
      seif_(options),
      resolution_m_(options.resolution_range_sigmas() * laser.range_sigma_m()),
      rigidity_(RigidityOptions(options)) {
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
  AccrueOdometry(odometry);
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
  AccrueOdometry(guess);
}

void LocalMapper::AccrueOdometry(const OdometryStep& step) {
  travelled_m_ += step.prev_from_current.translation().norm();
  odometry_variance_ += Eigen::Vector2d(
      step.sigma_forward_m * step.sigma_forward_m + step.sigma_lateral_m * step.sigma_lateral_m,
      step.sigma_theta_rad * step.sigma_theta_rad);
}

std::vector<int> LocalMapper::RecentAndActive() const {
  std::vector<int> landmarks = seif_.ActiveLandmarks();
  for (const auto& viewpoint : recent_)
    landmarks.insert(landmarks.end(), viewpoint.begin(), viewpoint.end());
  std::sort(landmarks.begin(), landmarks.end());
  landmarks.erase(std::unique(landmarks.begin(), landmarks.end()), landmarks.end());
  return landmarks;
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
  return Associate(odometry, features, nullptr);
}

LocalMapUpdate LocalMapper::ProcessWithPoseFreeReturns(const OdometryStep& odometry,
                                                       const Features& features,
                                                       const std::vector<bool>& pose_free) {
  if (pose_free.size() != features.returns.size()) {
    throw std::invalid_argument("ProcessWithPoseFreeReturns: one flag per return");
  }
  return Associate(odometry, features, nullptr, false, &pose_free);
}

LocalMapUpdate LocalMapper::ProcessWithKnownCorrespondences(
    const OdometryStep& odometry,
    const Features& features,
    const std::vector<std::int64_t>& labels) {
  if (labels.size() != features.returns.size()) {
    throw std::invalid_argument("ProcessWithKnownCorrespondences: one label per return");
  }
  return Associate(odometry, features, &labels);
}

LocalMapUpdate LocalMapper::ProcessWithKnownClosures(const OdometryStep& odometry,
                                                     const Features& features,
                                                     const std::vector<std::int64_t>& labels) {
  if (labels.size() != features.returns.size()) {
    throw std::invalid_argument("ProcessWithKnownClosures: one label per return");
  }
  return Associate(odometry, features, &labels, true);
}

LocalMapUpdate LocalMapper::Associate(const OdometryStep& odometry,
                                      const Features& features,
                                      const std::vector<std::int64_t>* given,
                                      bool closures_only,
                                      const std::vector<bool>* pose_free) {
  // The known correspondences; with closures_only the labels only close loops below.
  const std::vector<std::int64_t>* labels = closures_only ? nullptr : given;
  const std::vector<std::int64_t>* closure_labels = closures_only ? given : nullptr;
  ++stats_.viewpoints;
  const std::uint64_t seq = features.stamp.seq;
  const double t_s = static_cast<double>(features.stamp.stamp_ns) * 1e-9;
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

  std::vector<double> reach_m;
  const std::vector<int> candidates = Candidates(robot, robot_cov, features, &reach_m);

  // The individual test of return z against landmark k; false when k is no candidate.
  auto test = [&](const RangeBearing& z, int k, PairCandidate* out) {
    const Eigen::Vector2d m = seif_.landmark(k);
    RangeBearingModel model;
    if (!LinearizeRangeBearing(robot_state, m, &model)) return false;
    const auto& row = seif_.information().row(k + 1);
    const auto self = row.find(k + 1);
    if (self == row.end()) return false;  // no information yet
    // The dead-reckoning variance accrued since k was last observed, isotropic at its range.
    const Eigen::Vector2d accrued =
        options_.inflate_unseen()
            ? Eigen::Vector2d(odometry_variance_ - landmarks_[k].odometry_variance_at_last)
            : Eigen::Vector2d::Zero();
    const double range = (m - robot_state.head<2>()).norm();
    const Eigen::Matrix2d landmark_cov =
        self->second.topLeftCorner<2, 2>().inverse() +
        (accrued(0) + accrued(1) * range * range) * Eigen::Matrix2d::Identity();
    out->landmark = k;
    out->innovation = RangeBearingInnovation(z, model);
    out->h_robot = model.h_robot;
    out->own_covariance = model.h_landmark * landmark_cov * model.h_landmark.transpose() + q_;
    const Eigen::Matrix2d s =
        model.h_robot * robot_cov * model.h_robot.transpose() + out->own_covariance;
    out->d2 = out->innovation.dot(s.inverse() * out->innovation);
    return out->d2 <= options_.association_chi2();
  };

  const std::size_t n = features.returns.size();
  std::vector<bool> valid(n, false);
  std::vector<Eigen::Vector2d> points(n, Eigen::Vector2d::Zero());
  std::vector<std::vector<PairCandidate>> compatible(n);
  for (std::size_t i = 0; i < n; ++i) {
    const RangeBearing& z = features.returns[i];
    // Below a millimetre a return has no usable bearing (and a landmark there no Jacobian).
    if (!std::isfinite(z.range_m) || !std::isfinite(z.bearing_rad) || !(z.range_m > 1e-3)) {
      ++stats_.rejected_returns;
      continue;
    }
    valid[i] = true;
    points[i] = ReturnToPoint(robot, z);
    if (labels != nullptr) {
      const auto known = landmark_of_label_.find((*labels)[i]);
      if (known == landmark_of_label_.end()) continue;
      PairCandidate c;
      if (test(z, known->second, &c)) {
        update.return_landmarks[i] = known->second;
      } else {
        valid[i] = false;  // an outlier against its own landmark: not used
        ++stats_.outlier_returns;
      }
      continue;
    }
    for (const int k : candidates) {
      if ((seif_.landmark(k) - points[i]).squaredNorm() > reach_m[i] * reach_m[i]) {
        continue;
      }
      PairCandidate c;
      if (test(z, k, &c)) compatible[i].push_back(c);
    }
  }

  if (labels == nullptr) {
    if (options_.joint_compatibility()) {
      const JointAssociation joint = AssociateJointly(
          compatible, robot_cov, options_.joint_probability(), options_.joint_node_budget());
      if (joint.exhausted) ++stats_.joint_budget_exhausted;
      for (std::size_t i = 0; i < n; ++i) update.return_landmarks[i] = joint.landmark_of_return[i];
    } else {
      update.return_landmarks = AssociateNearestFirst(compatible);
    }
    // Ambiguity: a pairing that another landmark explains about as well is not made.
    if (options_.ambiguity_margin_chi2() > 0.0) {
      for (std::size_t i = 0; i < n; ++i) {
        const int k = update.return_landmarks[i];
        if (k < 0) continue;
        double chosen = 0.0;
        for (const auto& c : compatible[i]) {
          if (c.landmark == k) chosen = c.d2;
        }
        const bool ambiguous =
            std::any_of(compatible[i].begin(), compatible[i].end(), [&](const PairCandidate& c) {
              return c.landmark != k && c.d2 - chosen < options_.ambiguity_margin_chi2();
            });
        if (ambiguous) {
          update.return_landmarks[i] = -1;
          valid[i] = false;
          ++stats_.ambiguous_returns;
        }
      }
    }
  }

  // Within the resolution radius of a live landmark (in the viewpoint's candidates): the sensor
  // cannot tell this return from that landmark, so it must not start another.
  auto unresolved = [&](const Eigen::Vector2d& point) {
    if (resolution_m_ <= 0.0) return false;
    return std::any_of(candidates.begin(), candidates.end(), [&](int k) {
      return (seif_.landmark(k) - point).squaredNorm() < resolution_m_ * resolution_m_;
    });
  };

  // Matched returns update their landmarks; the others go through the provisional list.
  std::vector<int> observed;
  std::vector<std::pair<int, Eigen::Vector2d>> observed_points;  // for the rigidity test
  for (std::size_t i = 0; i < n; ++i) {
    if (!valid[i]) continue;
    const RangeBearing& z = features.returns[i];
    const Eigen::Vector2d& point = points[i];
    int k = update.return_landmarks[i];
    if (k < 0 && closure_labels != nullptr) {
      k = KnownClosure((*closure_labels)[i], update.return_landmarks);
      update.return_landmarks[i] = k;
    }
    if (k >= 0) {
      ++stats_.associations;
    } else if (labels != nullptr) {
      k = seif_.AddLandmark(point);
      landmark_of_label_[(*labels)[i]] = k;
      AddLandmarkRecord(seq, t_s);
      ++stats_.landmarks_created;
      update.return_landmarks[i] = k;
    } else if (unresolved(point)) {
      ++stats_.absorbed_returns;
      continue;
    } else {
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
      if (closure_labels != nullptr && (*closure_labels)[i] >= 0) {
        landmark_of_label_.emplace((*closure_labels)[i], k);
      }
      match->last_seq = 0;  // promoted: dropped below without counting
      match->sightings = 0;
      AddLandmarkRecord(seq, t_s);
      ++stats_.landmarks_created;
      update.return_landmarks[i] = k;
    }
    const bool localizes = Localizes(k) && !(pose_free != nullptr && (*pose_free)[i]);
    if (!localizes) ++stats_.unconfirmed_returns;
    if (localizes ? seif_.Observe(k, z, q_) : seif_.ObserveLandmarkOnly(k, z, q_, robot_cov)) {
      observed.push_back(k);
      if (options_.localize_confirm_s() > 0.0) observed_points.emplace_back(k, point);
      Record(k, point, t_s);
    }
  }
  if (options_.localize_confirm_s() > 0.0) rigidity_.Observe(observed_points, t_s);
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
  if (labels == nullptr) MergeUnresolved(observed);
  recent_.push_back(observed);
  if (recent_.size() > options_.association_window_viewpoints()) recent_.erase(recent_.begin());

  LocalMapUpdate out = Snapshot(features.stamp);
  for (const int k : observed) {
    if (Published(k)) out.observed_ids.push_back(static_cast<std::uint32_t>(k));
  }
  std::sort(out.observed_ids.begin(), out.observed_ids.end());
  out.return_landmarks = std::move(update.return_landmarks);
  return out;
}

}  // namespace reloc::seif
