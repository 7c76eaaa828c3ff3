// The local mapper's association candidates: which landmarks a viewpoint's returns are tested
// against (local_mapper.h). No DDS.
#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "reloc/seif/local_mapper.h"

namespace reloc::seif {
namespace {

// Before the Mahalanobis test, a landmark farther from a return's point than the gate can reach
// (the point's covariance under the robot's, plus kLandmarkMarginM for the landmark's own) is no
// candidate; the reach is at least kCandidateRadiusM, and at most kMaxCandidateRadiusM (the cost
// per return stays bounded whatever the map's size).
constexpr double kCandidateRadiusM = 2.0;
constexpr double kMaxCandidateRadiusM = 10.0;
constexpr double kLandmarkMarginM = 0.5;
// The landmark index is rebuilt this often; a query reaches kIndexSlackM farther to cover the
// means' movement since.
constexpr std::uint64_t kIndexRebuildViewpoints = 20;
constexpr double kIndexSlackM = 1.0;

}  // namespace

std::vector<int> LocalMapper::Candidates(const Pose2& robot,
                                         const Eigen::Matrix3d& robot_cov,
                                         const Features& features,
                                         std::vector<double>* reach_m) {
  std::vector<int> candidates = RecentAndActive();
  if (index_ == nullptr || ++viewpoints_since_index_ >= kIndexRebuildViewpoints) {
    std::vector<Eigen::Vector2d> means;
    means.reserve(static_cast<std::size_t>(seif_.landmark_count()));
    for (int k = 0; k < seif_.landmark_count(); ++k) means.push_back(seif_.landmark(k));
    index_ = std::make_shared<const PointIndex2d>(std::move(means));
    indexed_count_ = seif_.landmark_count();
    viewpoints_since_index_ = 0;
  }
  for (int k = indexed_count_; k < seif_.landmark_count(); ++k) candidates.push_back(k);
  // How far from a return's point a landmark can still pass the gate: the gate over the point's
  // covariance from the robot's pose and the return's noise (after a long stretch unobserved the
  // heading alone can move a far return by metres), plus a margin for the landmark's own.
  const auto reach = [&](const RangeBearing& z) {
    // d point / d robot = [I | d point / d bearing]: the heading turns the return like its bearing.
    const Eigen::Matrix2d j_return = ReturnJacobian(robot.theta(), z);
    Eigen::Matrix<double, 2, 3> j_robot;
    j_robot << Eigen::Matrix2d::Identity(), j_return.col(1);
    const Eigen::Matrix2d cov =
        j_robot * robot_cov * j_robot.transpose() + j_return * q_ * j_return.transpose();
    const double largest = Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(cov).eigenvalues()(1);
    const double gate = std::sqrt(options_.association_chi2() * std::max(largest, 0.0));
    return std::clamp(gate + kLandmarkMarginM, kCandidateRadiusM, kMaxCandidateRadiusM);
  };
  reach_m->assign(features.returns.size(), kCandidateRadiusM);
  std::vector<std::size_t> near;
  for (std::size_t i = 0; i < features.returns.size(); ++i) {
    const RangeBearing& z = features.returns[i];
    if (!std::isfinite(z.range_m) || !std::isfinite(z.bearing_rad)) continue;
    (*reach_m)[i] = reach(z);
    index_->RadiusSearch(ReturnToPoint(robot, z), (*reach_m)[i] + kIndexSlackM, &near);
    for (const std::size_t k : near) candidates.push_back(static_cast<int>(k));
  }
  std::sort(candidates.begin(), candidates.end());
  candidates.erase(std::unique(candidates.begin(), candidates.end()), candidates.end());
  candidates.erase(
      std::remove_if(
          candidates.begin(), candidates.end(), [&](int k) { return !landmarks_[k].alive; }),
      candidates.end());
  return candidates;
}

}  // namespace reloc::seif
