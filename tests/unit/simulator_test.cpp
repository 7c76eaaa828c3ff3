#include "reloc/simulator/simulator.h"

#include <gtest/gtest.h>

#include <cmath>

#include "reloc/testing/test_support.h"

namespace reloc::sim {
namespace {

struct Moments {
  double sum = 0.0, sum_sq = 0.0;
  int n = 0;
  void Add(double x) {
    sum += x;
    sum_sq += x * x;
    ++n;
  }
  double Mean() const { return sum / n; }
  double Stddev() const { return std::sqrt(sum_sq / n - Mean() * Mean()); }
};

TEST(Simulator, PublishesEveryViewpointOfThePathOnce) {
  Simulator simulator(testing::PaperScenario(), 9);
  EXPECT_EQ(simulator.viewpoint_count(), 400u);
  std::uint64_t expected = 1;
  while (!simulator.done()) {
    const Viewpoint v = simulator.Next();
    EXPECT_EQ(v.odometry.stamp.seq, expected);
    EXPECT_EQ(v.scan.stamp.seq, expected);
    EXPECT_EQ(v.truth.stamp.seq, expected);
    EXPECT_EQ(v.scan.stamp.run_id, 9u);
    EXPECT_EQ(v.scan.returns.size(), v.truth.returns.size());
    ++expected;
  }
  EXPECT_EQ(expected, 401u);
}

TEST(Simulator, RangeAndBearingResidualsMatchTheScenarioSigmas) {
  const config::Scenario scenario = testing::PaperScenario();
  Simulator simulator(scenario, 1);
  std::vector<Eigen::Vector2d> position_by_id(simulator.world().original_count);
  for (const auto& l : simulator.world().landmarks) position_by_id.at(l.id) = l.position_m;
  Moments range, bearing;
  while (!simulator.done()) {
    const Viewpoint v = simulator.Next();
    for (std::size_t i = 0; i < v.scan.returns.size(); ++i) {
      const auto& truth = v.truth.returns[i];
      if (truth.landmark_id < 0) continue;
      const Eigen::Vector2d delta =
          position_by_id.at(truth.landmark_id) - v.truth.robot_in_world.translation();
      range.Add(v.scan.returns[i].range_m - delta.norm());
      bearing.Add(NormalizeAngle(v.scan.returns[i].bearing_rad - (std::atan2(delta.y(), delta.x()) -
                                                                  v.truth.robot_in_world.theta())));
    }
  }
  ASSERT_GT(range.n, 10000);
  EXPECT_NEAR(
      range.Stddev(), scenario.laser().range_sigma_m(), 0.1 * scenario.laser().range_sigma_m());
  const double bearing_sigma = scenario.laser().bearing_sigma_deg() * M_PI / 180.0;
  EXPECT_NEAR(bearing.Stddev(), bearing_sigma, 0.1 * bearing_sigma);
  EXPECT_NEAR(range.Mean(), 0.0, 0.001);
}

TEST(Simulator, ScansSeeEveryLandmarkAndObjectInRangeAndNothingBeyond) {
  const config::Scenario scenario = testing::SmallScenario();
  Simulator simulator(scenario, 1);
  for (int step = 0; step < 20; ++step) {
    const Viewpoint v = simulator.Next();
    const Eigen::Vector2d robot = v.truth.robot_in_world.translation();
    std::size_t expected = 0;
    for (const auto& l : simulator.world().landmarks) {
      expected += (l.position_m - robot).norm() <= scenario.laser().max_range_m() ? 1 : 0;
    }
    for (const auto& o : simulator.objects()) {
      expected += (o.position_m - robot).norm() <= scenario.laser().max_range_m() ? 1 : 0;
    }
    // Returns within a few noise sigmas of the range limit may fall either side of it.
    EXPECT_NEAR(static_cast<double>(v.scan.returns.size()), static_cast<double>(expected), 1.0);
    for (const auto& r : v.scan.returns)
      EXPECT_LE(r.range_m, scenario.laser().max_range_m() + 0.05);
  }
}

TEST(Simulator, AFieldOfViewAndADetectionProbabilityThinTheScans) {
  config::Scenario scenario = testing::SmallScenario();
  scenario.mutable_laser()->set_field_of_view_deg(90.0);
  config::Scenario thinned = scenario;
  thinned.mutable_laser()->add_detection_probability(1.0);  // below 1 m
  thinned.mutable_laser()->add_detection_probability(0.5);  // every range beyond
  Simulator simulator(scenario, 1), sparse(thinned, 1);
  double in_view = 0.0, detected = 0.0;
  while (!simulator.done()) {
    const Viewpoint v = simulator.Next();
    const Viewpoint w = sparse.Next();
    const Pose2& robot = v.truth.robot_in_world;
    std::size_t expected = 0;
    for (const auto& l : simulator.world().landmarks) {
      const Eigen::Vector2d d = l.position_m - robot.translation();
      const double bearing = NormalizeAngle(std::atan2(d.y(), d.x()) - robot.theta());
      expected += d.norm() <= scenario.laser().max_range_m() && std::abs(bearing) <= M_PI / 4;
    }
    std::size_t landmark_returns = 0;
    for (std::size_t i = 0; i < v.scan.returns.size(); ++i) {
      // Bearing noise may carry a return just past the edge (0.5 deg sigma here).
      EXPECT_LE(std::abs(v.scan.returns[i].bearing_rad), M_PI / 4 + 0.05);
      landmark_returns += v.truth.returns[i].landmark_id >= 0 ? 1 : 0;
    }
    EXPECT_NEAR(static_cast<double>(landmark_returns), static_cast<double>(expected), 1.0);
    in_view += static_cast<double>(v.scan.returns.size());
    detected += static_cast<double>(w.scan.returns.size());
  }
  ASSERT_GT(in_view, 500.0);
  // Each return survives with probability 0.5 (nearly all are beyond 1 m): 5 binomial sigmas.
  EXPECT_NEAR(detected, 0.5 * in_view, 5.0 * std::sqrt(0.25 * in_view));
}

TEST(Simulator, MovingObjectsAppearInScansAndStayInTheWorld) {
  const config::Scenario scenario = testing::PaperScenario();
  Simulator simulator(scenario, 1);
  int moving_returns = 0;
  while (!simulator.done()) {
    const Viewpoint v = simulator.Next();
    for (const auto& r : v.truth.returns) moving_returns += r.object_id >= 0 ? 1 : 0;
  }
  for (const auto& o : simulator.objects()) {
    EXPECT_TRUE(simulator.world().bounds.Contains(o.position_m));
    EXPECT_GE(o.speed_mps, scenario.moving_objects().min_speed_mps());
    EXPECT_LE(o.speed_mps, scenario.moving_objects().max_speed_mps());
  }
  // 1000 objects in 160000 m^2, a 314 m^2 scan (half of it outside the world at the ends):
  // about 2 objects per scan, so hundreds over the run.
  EXPECT_GT(moving_returns, 400);
  EXPECT_LT(moving_returns, 1200);
}

TEST(Simulator, FastObjectsBounceOffTheBoundsAndStayInTheWorld) {
  config::Scenario scenario = testing::SmallScenario();
  scenario.mutable_moving_objects()->set_min_speed_mps(90);
  scenario.mutable_moving_objects()->set_max_speed_mps(100);  // 50 m a viewpoint, 100 m world
  Simulator simulator(scenario, 1);
  while (!simulator.done()) {
    simulator.Next();
    for (const auto& o : simulator.objects()) {
      ASSERT_TRUE(simulator.world().bounds.Contains(o.position_m));
    }
  }
}

TEST(Simulator, OdometryNoiseMatchesTheScenario) {
  const config::Scenario scenario = testing::PaperScenario();
  Simulator simulator(scenario, 1);
  Moments scale, heading;
  const auto& poses = simulator.true_poses();
  while (!simulator.done()) {
    const Viewpoint v = simulator.Next();
    const auto k = v.odometry.stamp.seq;
    const Pose2 truth = poses[k - 1].Inverse() * poses[k];
    scale.Add(v.odometry.prev_from_current.translation().norm() / truth.translation().norm() - 1.0);
    heading.Add(NormalizeAngle(v.odometry.prev_from_current.theta() - truth.theta()));
  }
  // 400 samples: the sample standard deviation is within 10 % with ~95 % confidence; 15 % here.
  EXPECT_NEAR(scale.Stddev(), 0.01, 0.0015);
  const double heading_sigma = scenario.odometry().heading_sigma_rad_per_sqrt_m() * std::sqrt(0.5);
  EXPECT_NEAR(heading.Stddev(), heading_sigma, 0.15 * heading_sigma);
}

TEST(Simulator, DeadReckoningDriftsVisiblyOverThePapersPath) {
  // Composing the measured odometry alone: the heading random walk must leave a visible drift at
  // the goal (averaged over seeds), else the local mapper would have nothing to correct. Lateral
  // drift after L metres has standard deviation sigma sqrt(L^3 / 3): 0.82 m for the default
  // 0.0005 rad/sqrt(m) over 200 m (mean |error| about 0.65 m).
  double total_error = 0.0;
  for (std::uint64_t seed = 1; seed <= 5; ++seed) {
    config::Scenario scenario = testing::PaperScenario();
    scenario.set_seed(seed);
    scenario.mutable_moving_objects()->set_count(0);
    Simulator simulator(scenario, 1);
    Pose2 estimate = simulator.true_poses().front();
    while (!simulator.done()) estimate = estimate * simulator.Next().odometry.prev_from_current;
    total_error += (estimate.translation() - simulator.true_poses().back().translation()).norm();
  }
  EXPECT_GT(total_error / 5, 0.3);
  EXPECT_LT(total_error / 5, 5.0);
}

TEST(Simulator, IsDeterministicForTheSameScenario) {
  const config::Scenario scenario = testing::SmallScenario();
  Simulator a(scenario, 1);
  Simulator b(scenario, 2);
  while (!a.done()) {
    const Viewpoint va = a.Next();
    const Viewpoint vb = b.Next();
    ASSERT_EQ(va.scan.returns.size(), vb.scan.returns.size());
    for (std::size_t i = 0; i < va.scan.returns.size(); ++i) {
      EXPECT_EQ(va.scan.returns[i].range_m, vb.scan.returns[i].range_m);
      EXPECT_EQ(va.scan.returns[i].bearing_rad, vb.scan.returns[i].bearing_rad);
    }
    EXPECT_EQ(va.odometry.prev_from_current.theta(), vb.odometry.prev_from_current.theta());
  }
}

TEST(Simulator, TheGlobalMapCarriesTheRunIdAndTheMappedArea) {
  Simulator simulator(testing::PaperScenario(), 77);
  const GlobalMap map = simulator.global_map();
  EXPECT_EQ(map.stamp.run_id, 77u);
  EXPECT_EQ(map.stamp.seq, 0u);
  EXPECT_DOUBLE_EQ(map.mapped_area.min_y_m, -20.0);
  EXPECT_EQ(map.landmarks.size(), simulator.world().global_map.landmarks.size());
}

}  // namespace
}  // namespace reloc::sim
