#include "reloc/seif/joint_compatibility.h"

#include <gtest/gtest.h>

#include <Eigen/Dense>

#include "reloc/common/range_bearing.h"

namespace reloc::seif {
namespace {

// The candidate pair of a return z against a landmark at m, seen from `robot` (x, y, theta),
// with measurement noise q and a landmark covariance p_m, under robot covariance p_x.
PairCandidate Candidate(int landmark,
                        const Eigen::Vector3d& robot,
                        const Eigen::Vector2d& m,
                        const RangeBearing& z,
                        const Eigen::Matrix3d& p_x,
                        const Eigen::Matrix2d& q) {
  RangeBearingModel model{};
  PairCandidate c;
  if (!LinearizeRangeBearing(robot, m, &model)) {
    ADD_FAILURE() << "a landmark on the robot";
    return c;
  }
  c.landmark = landmark;
  c.innovation = RangeBearingInnovation(z, model);
  c.h_robot = model.h_robot;
  c.own_covariance = model.h_landmark * (0.0001 * Eigen::Matrix2d::Identity()) *
                         model.h_landmark.transpose() +
                     q;
  const Eigen::Matrix2d s = c.h_robot * p_x * c.h_robot.transpose() + c.own_covariance;
  c.d2 = c.innovation.dot(s.inverse() * c.innovation);
  return c;
}

RangeBearing Measure(const Eigen::Vector3d& robot, const Eigen::Vector2d& m) {
  const Eigen::Vector2d d = m - robot.head<2>();
  return RangeBearing{d.norm(), NormalizeAngle(std::atan2(d.y(), d.x()) - robot.z())};
}

TEST(ChiSquareQuantile, MatchesTheTables) {
  // Tabulated: chi2(2, 0.99) = 9.210, chi2(6, 0.99) = 16.812, chi2(20, 0.95) = 31.410.
  EXPECT_NEAR(ChiSquareQuantile(2, 0.99), 9.210, 0.1);
  EXPECT_NEAR(ChiSquareQuantile(6, 0.99), 16.812, 0.1);
  EXPECT_NEAR(ChiSquareQuantile(20, 0.95), 31.410, 0.1);
}

TEST(AssociateJointly, TwoReturnsOfOneViewpointAreNeverOneLandmark) {
  // Both returns are nearest to landmark 0; the second also fits landmark 1. Greedy nearest-first
  // would give 0 to both (or leave one out); mutual exclusion pairs them 0 and 1.
  const Eigen::Vector3d robot(0, 0, 0);
  const Eigen::Matrix3d p_x = 1e-6 * Eigen::Matrix3d::Identity();
  const Eigen::Matrix2d q = Eigen::Vector2d(0.15 * 0.15, 0.02 * 0.02).asDiagonal();
  const Eigen::Vector2d a(3.0, 0.0), b(3.25, 0.0);
  const RangeBearing z0 = Measure(robot, {3.02, 0.0});
  const RangeBearing z1 = Measure(robot, {3.12, 0.0});
  std::vector<std::vector<PairCandidate>> candidates(2);
  for (int i = 0; i < 2; ++i) {
    const RangeBearing& z = i == 0 ? z0 : z1;
    candidates[i].push_back(Candidate(0, robot, a, z, p_x, q));
    candidates[i].push_back(Candidate(1, robot, b, z, p_x, q));
  }
  const JointAssociation joint = AssociateJointly(candidates, p_x, 0.99, 1000);
  EXPECT_EQ(joint.pairs, 2);
  EXPECT_EQ(joint.landmark_of_return, (std::vector<int>{0, 1}));
  EXPECT_FALSE(joint.exhausted);
}

TEST(AssociateJointly, PairsThatOneRobotErrorCannotExplainTogetherAreNotMadeTogether) {
  // The heading is uncertain (0.1 rad): each return alone, 0.08 rad off in bearing, passes its
  // test. Together they need the heading off by +0.08 and -0.08 rad at once: jointly
  // incompatible, so only one of the two is paired (greedy nearest-first would pair both).
  const Eigen::Vector3d robot(0, 0, 0);
  const Eigen::Matrix3d p_x = Eigen::Vector3d(1e-4, 1e-4, 0.1 * 0.1).asDiagonal();
  const Eigen::Matrix2d q = Eigen::Vector2d(0.01 * 0.01, 0.005 * 0.005).asDiagonal();
  const Eigen::Vector2d a(5.0, 0.0), b(5.0, 2.0);
  RangeBearing za = Measure(robot, a), zb = Measure(robot, b);
  za.bearing_rad += 0.08;
  zb.bearing_rad -= 0.08;
  std::vector<std::vector<PairCandidate>> candidates(2);
  candidates[0].push_back(Candidate(0, robot, a, za, p_x, q));
  candidates[1].push_back(Candidate(1, robot, b, zb, p_x, q));
  ASSERT_LE(candidates[0][0].d2, 9.21);
  ASSERT_LE(candidates[1][0].d2, 9.21);
  const JointAssociation joint = AssociateJointly(candidates, p_x, 0.99, 1000);
  EXPECT_EQ(joint.pairs, 1);
  // Shifted the same way, one heading error explains both: both are paired.
  zb.bearing_rad += 0.16;
  candidates[1][0] = Candidate(1, robot, b, zb, p_x, q);
  EXPECT_EQ(AssociateJointly(candidates, p_x, 0.99, 1000).pairs, 2);
}

TEST(AssociateJointly, ANodeBudgetBoundsTheSearchAndSaysSo) {
  const Eigen::Vector3d robot(0, 0, 0);
  const Eigen::Matrix3d p_x = 1e-2 * Eigen::Matrix3d::Identity();
  const Eigen::Matrix2d q = Eigen::Vector2d(0.3 * 0.3, 0.05 * 0.05).asDiagonal();
  std::vector<std::vector<PairCandidate>> candidates(6);
  for (int i = 0; i < 6; ++i) {
    for (int j = 0; j < 6; ++j) {
      candidates[i].push_back(
          Candidate(j, robot, {4.0, 0.05 * j}, Measure(robot, {4.0, 0.05 * i}), p_x, q));
    }
  }
  const JointAssociation bounded = AssociateJointly(candidates, p_x, 0.99, 5);
  EXPECT_TRUE(bounded.exhausted);
  EXPECT_LE(bounded.nodes, 6u);
  const JointAssociation full = AssociateJointly(candidates, p_x, 0.99, 1000000);
  EXPECT_FALSE(full.exhausted);
  EXPECT_EQ(full.pairs, 6);
}

TEST(AssociateJointly, ReturnsWithoutCandidatesStayUnpaired) {
  const Eigen::Vector3d robot(0, 0, 0);
  const Eigen::Matrix3d p_x = 1e-6 * Eigen::Matrix3d::Identity();
  const Eigen::Matrix2d q = Eigen::Vector2d(0.01, 0.0001).asDiagonal();
  std::vector<std::vector<PairCandidate>> candidates(3);
  candidates[1].push_back(Candidate(7, robot, {2.0, 1.0}, Measure(robot, {2.0, 1.0}), p_x, q));
  const JointAssociation joint = AssociateJointly(candidates, p_x, 0.99, 100);
  EXPECT_EQ(joint.landmark_of_return, (std::vector<int>{-1, 7, -1}));
  EXPECT_EQ(joint.pairs, 1);
}

}  // namespace
}  // namespace reloc::seif
