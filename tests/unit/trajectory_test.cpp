#include "reloc/simulator/trajectory.h"

#include <gtest/gtest.h>

#include "reloc/testing/test_support.h"

namespace reloc::sim {
namespace {

TEST(TruePoses, ThePapersPathIsAStraightLineOf400StepsFromStartToGoal) {
  const auto poses = TruePoses(testing::PaperScenario().path());
  ASSERT_EQ(poses.size(), 401u);
  EXPECT_NEAR(poses.front().x(), 0.0, 1e-12);
  EXPECT_NEAR(poses.front().y(), -100.0, 1e-12);
  EXPECT_NEAR(poses.back().y(), 100.0, 1e-9);
  for (std::size_t k = 1; k < poses.size(); ++k) {
    EXPECT_NEAR((poses[k].translation() - poses[k - 1].translation()).norm(), 0.5, 1e-9);
    EXPECT_NEAR(poses[k].theta(), M_PI / 2, 1e-12);
  }
}

TEST(TruePoses, WaypointsTurnTheRobotAtTheCorner) {
  config::Path path;
  path.mutable_start()->set_x_m(0);
  path.mutable_start()->set_y_m(0);
  auto* corner = path.add_waypoints();
  corner->set_x_m(2);
  corner->set_y_m(0);
  path.mutable_goal()->set_x_m(2);
  path.mutable_goal()->set_y_m(2);
  path.set_step_m(0.5);
  const auto poses = TruePoses(path);
  ASSERT_EQ(poses.size(), 9u);
  EXPECT_NEAR(poses[4].x(), 2.0, 1e-12);  // at the corner, still heading along x
  EXPECT_NEAR(poses[4].theta(), 0.0, 1e-12);
  EXPECT_NEAR(poses[5].x(), 2.0, 1e-12);
  EXPECT_NEAR(poses[5].y(), 0.5, 1e-12);
  EXPECT_NEAR(poses[5].theta(), M_PI / 2, 1e-12);
  EXPECT_NEAR(poses[8].y(), 2.0, 1e-12);
}

TEST(TruePoses, ARepeatedStartPointDoesNotTurnTheStartPose) {
  config::Path path;
  path.mutable_start()->set_x_m(0);
  path.mutable_start()->set_y_m(0);
  auto* same = path.add_waypoints();
  same->set_x_m(0);
  same->set_y_m(0);
  path.mutable_goal()->set_x_m(0);
  path.mutable_goal()->set_y_m(2);
  path.set_step_m(0.5);
  const auto poses = TruePoses(path);
  ASSERT_EQ(poses.size(), 5u);
  for (const auto& pose : poses) EXPECT_NEAR(pose.theta(), M_PI / 2, 1e-12);
}

}  // namespace
}  // namespace reloc::sim
