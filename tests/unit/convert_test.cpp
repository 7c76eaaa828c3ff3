#include "reloc/node/convert.h"

#include <gtest/gtest.h>

namespace reloc {
namespace {

const StampedSeq kStamp{0x1234567890abcdefull, 42, 21000000000ll};

void ExpectSameStamp(const StampedSeq& a, const StampedSeq& b) {
  EXPECT_EQ(a.run_id, b.run_id);
  EXPECT_EQ(a.seq, b.seq);
  EXPECT_EQ(a.stamp_ns, b.stamp_ns);
}

TEST(Convert, OdometryRoundTrips) {
  OdometryStep in;
  in.stamp = kStamp;
  in.prev_from_current = Pose2(0.49, -0.01, 0.002);
  in.sigma_forward_m = 0.005;
  in.sigma_lateral_m = 0.0;
  in.sigma_theta_rad = 0.0014;
  const OdometryStep out = FromIdl(ToIdl(in));
  ExpectSameStamp(out.stamp, in.stamp);
  EXPECT_EQ(out.prev_from_current.x(), in.prev_from_current.x());
  EXPECT_EQ(out.prev_from_current.y(), in.prev_from_current.y());
  EXPECT_EQ(out.prev_from_current.theta(), in.prev_from_current.theta());
  EXPECT_EQ(out.sigma_forward_m, in.sigma_forward_m);
  EXPECT_EQ(out.sigma_theta_rad, in.sigma_theta_rad);
}

TEST(Convert, ScanRoundTrips) {
  Scan in{kStamp, 10.0, {{1.5, 0.25}, {9.99, -3.0}}};
  const Scan out = FromIdl(ToIdl(in));
  ExpectSameStamp(out.stamp, in.stamp);
  EXPECT_EQ(out.max_range_m, 10.0);
  ASSERT_EQ(out.returns.size(), 2u);
  EXPECT_EQ(out.returns[1].range_m, 9.99);
  EXPECT_EQ(out.returns[1].bearing_rad, -3.0);
}

TEST(Convert, GroundTruthRoundTrips) {
  GroundTruth in;
  in.stamp = kStamp;
  in.robot_in_world = Pose2(0.0, -99.5, M_PI / 2);
  in.returns = {{17, 3, -1, false}, {-1, -1, 5, false}, {20001, -1, -1, true}};
  const GroundTruth out = FromIdl(ToIdl(in));
  ExpectSameStamp(out.stamp, in.stamp);
  EXPECT_EQ(out.robot_in_world.y(), -99.5);
  ASSERT_EQ(out.returns.size(), 3u);
  EXPECT_EQ(out.returns[0].map_index, 3);
  EXPECT_EQ(out.returns[1].object_id, 5);
  EXPECT_TRUE(out.returns[2].changed);
  EXPECT_EQ(out.returns[2].landmark_id, 20001);
}

TEST(Convert, GlobalMapRoundTripsWhole) {
  GlobalMap in;
  in.stamp = kStamp;
  in.mapped_area = Box2{-400, -20, 400, 20};
  for (int i = 0; i < 4000; ++i) in.landmarks.emplace_back(i * 0.1, -i * 0.01);
  const GlobalMap out = FromIdl(ToIdl(in));
  ASSERT_EQ(out.landmarks.size(), in.landmarks.size());
  EXPECT_EQ(out.landmarks[3999], in.landmarks[3999]);
  EXPECT_EQ(out.mapped_area.min_y_m, -20);
  EXPECT_EQ(out.mapped_area.max_x_m, 400);
}

TEST(Convert, LocalMapRoundTrips) {
  LocalMap in;
  in.stamp = kStamp;
  in.robot_in_local = Pose2(12.5, -0.3, 0.01);
  in.features = {{0, Eigen::Vector2d(1.0, 2.0), 3}, {7, Eigen::Vector2d(-4.5, 8.25), 40}};
  in.observed_ids = {7};
  const LocalMap out = FromIdl(ToIdl(in));
  ExpectSameStamp(out.stamp, in.stamp);
  EXPECT_EQ(out.robot_in_local.x(), 12.5);
  EXPECT_EQ(out.robot_in_local.theta(), in.robot_in_local.theta());
  ASSERT_EQ(out.features.size(), 2u);
  EXPECT_EQ(out.features[1].id, 7u);
  EXPECT_EQ(out.features[1].position_m, in.features[1].position_m);
  EXPECT_EQ(out.features[1].first_seq, 40u);
  EXPECT_EQ(out.observed_ids, in.observed_ids);
}

TEST(Convert, RunInfoRoundTrips) {
  RunInfo in{kStamp, "paper", 7, 0.5, 400, "lockstep", true};
  const RunInfo out = FromIdl(ToIdl(in));
  EXPECT_EQ(out.scenario_name, "paper");
  EXPECT_EQ(out.seed, 7u);
  EXPECT_EQ(out.change_ratio, 0.5);
  EXPECT_EQ(out.viewpoint_count, 400u);
  EXPECT_EQ(out.mode, "lockstep");
  EXPECT_TRUE(out.finished);
}

}  // namespace
}  // namespace reloc
