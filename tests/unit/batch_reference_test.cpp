#include "batch_reference.h"

#include <gtest/gtest.h>

#include <cmath>

namespace reloc::eval {
namespace {

TEST(BatchReference, RecoversTheTruthFromExactMeasurementsAndPerturbedGuesses) {
  // A robot driving a gentle curve past a grid of landmarks, measured exactly.
  std::vector<Pose2> truth{Pose2()};
  for (int k = 1; k <= 20; ++k) truth.push_back(truth.back() * Pose2(0.5, 0.0, 0.02));
  std::vector<Eigen::Vector2d> landmarks;
  for (double x = -2.0; x <= 12.0; x += 2.5) {
    for (double y = -4.0; y <= 6.0; y += 2.5) landmarks.emplace_back(x, y);
  }
  BatchProblem problem;
  for (int k = 1; k <= 20; ++k) {
    OdometryStep o;
    o.prev_from_current = Pose2(0.5, 0.0, 0.02);
    o.sigma_forward_m = 0.005;
    o.sigma_theta_rad = 0.001;
    problem.odometry.push_back(o);
    for (int j = 0; j < static_cast<int>(landmarks.size()); ++j) {
      const Eigen::Vector2d d = landmarks[j] - truth[k].translation();
      if (d.norm() > 6.0) continue;
      problem.observations.push_back(Observation{
          static_cast<std::size_t>(k),
          j,
          RangeBearing{d.norm(), NormalizeAngle(std::atan2(d.y(), d.x()) - truth[k].theta())}});
    }
  }
  for (const auto& l : landmarks) problem.landmarks.push_back(l + Eigen::Vector2d(0.3, -0.2));
  problem.poses = truth;
  for (std::size_t k = 1; k < problem.poses.size(); ++k) {
    problem.poses[k] = Pose2(truth[k].x() + 0.2, truth[k].y() - 0.1, truth[k].theta() + 0.02);
  }
  const BatchSolution solution = SolveBatch(problem, 30);
  EXPECT_TRUE(solution.converged);
  for (std::size_t k = 0; k < truth.size(); ++k) {
    EXPECT_NEAR(solution.poses[k].x(), truth[k].x(), 1e-6) << "pose " << k;
    EXPECT_NEAR(solution.poses[k].y(), truth[k].y(), 1e-6) << "pose " << k;
    EXPECT_NEAR(NormalizeAngle(solution.poses[k].theta() - truth[k].theta()), 0.0, 1e-6);
  }
  for (std::size_t j = 0; j < landmarks.size(); ++j) {
    bool observed = false;
    for (const auto& o : problem.observations) observed |= o.landmark == static_cast<int>(j);
    if (observed) {
      EXPECT_LT((solution.landmarks[j] - landmarks[j]).norm(), 1e-6) << "landmark " << j;
    }
  }
}

}  // namespace
}  // namespace reloc::eval
