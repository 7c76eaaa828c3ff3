#include "reloc/common/se2.h"

#include <gtest/gtest.h>

namespace reloc {
namespace {

TEST(NormalizeAngle, WrapsIntoHalfOpenPiInterval) {
  EXPECT_NEAR(NormalizeAngle(3 * M_PI / 2), -M_PI / 2, 1e-12);
  EXPECT_NEAR(NormalizeAngle(-3 * M_PI / 2), M_PI / 2, 1e-12);
  EXPECT_NEAR(NormalizeAngle(M_PI), -M_PI, 1e-12);
  EXPECT_NEAR(NormalizeAngle(0.25), 0.25, 1e-15);
  EXPECT_NEAR(NormalizeAngle(0.25 + 20 * M_PI), 0.25, 1e-9);
}

TEST(Pose2, AppliesRotationThenTranslation) {
  const Pose2 a_from_b(1.0, 2.0, M_PI / 2);
  const Eigen::Vector2d p = a_from_b * Eigen::Vector2d(1.0, 0.0);
  EXPECT_NEAR(p.x(), 1.0, 1e-12);
  EXPECT_NEAR(p.y(), 3.0, 1e-12);
}

TEST(Pose2, ComposesLikeItsFrameNames) {
  const Pose2 a_from_b(1.0, -2.0, 0.3);
  const Pose2 b_from_c(-0.5, 4.0, -1.2);
  const Eigen::Vector2d p_c(0.7, 0.1);
  const Eigen::Vector2d direct = a_from_b * (b_from_c * p_c);
  const Eigen::Vector2d composed = (a_from_b * b_from_c) * p_c;
  EXPECT_NEAR((direct - composed).norm(), 0.0, 1e-12);
}

TEST(Pose2, InverseUndoesThePose) {
  const Pose2 a_from_b(3.0, -1.0, 2.5);
  const Pose2 identity = a_from_b * a_from_b.Inverse();
  EXPECT_NEAR(identity.x(), 0.0, 1e-12);
  EXPECT_NEAR(identity.y(), 0.0, 1e-12);
  EXPECT_NEAR(identity.theta(), 0.0, 1e-12);
}

TEST(Box2, ContainsItsBoundaryAndNothingOutside) {
  const Box2 box{-1.0, -2.0, 1.0, 2.0};
  EXPECT_TRUE(box.Contains(Eigen::Vector2d(1.0, 2.0)));
  EXPECT_TRUE(box.Contains(Eigen::Vector2d(0.0, 0.0)));
  EXPECT_FALSE(box.Contains(Eigen::Vector2d(1.0001, 0.0)));
  EXPECT_TRUE(box.Contains(Box2{-0.5, -2.0, 1.0, 1.0}));
  EXPECT_FALSE(box.Contains(Box2{-0.5, -2.5, 1.0, 1.0}));
  EXPECT_DOUBLE_EQ(box.Area(), 8.0);
}

TEST(Pose2, IsFiniteOnlyWhenEveryComponentIs) {
  EXPECT_TRUE(Pose2(1.0, -2.0, 3.0).IsFinite());
  EXPECT_FALSE(Pose2(NAN, 0.0, 0.0).IsFinite());
  EXPECT_FALSE(Pose2(0.0, INFINITY, 0.0).IsFinite());
  EXPECT_FALSE(Pose2(0.0, 0.0, INFINITY).IsFinite());  // wrapped, an infinite heading is NaN
  EXPECT_FALSE(Pose2(0.0, 0.0, NAN).IsFinite());
}

}  // namespace
}  // namespace reloc
