#include "reloc/node/convert.h"

#include <gtest/gtest.h>

namespace reloc {
namespace {

const StampedSeq kStamp{0x1234567890abcdefull, 42, 21000000000ll, 3};

void ExpectSameStamp(const StampedSeq& a, const StampedSeq& b) {
  EXPECT_EQ(a.run_id, b.run_id);
  EXPECT_EQ(a.robot, b.robot);
  EXPECT_EQ(a.seq, b.seq);
  EXPECT_EQ(a.stamp_ns, b.stamp_ns);
}

void ExpectSameReturns(const std::vector<RangeBearing>& a, const std::vector<RangeBearing>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].range_m, b[i].range_m) << "return " << i;
    EXPECT_EQ(a[i].bearing_rad, b[i].bearing_rad) << "return " << i;
  }
}

// Every field of every topic round-trips with a value of its own, none a default: a field the
// conversion dropped or swapped with another would come back wrong.
TEST(Convert, OdometryRoundTrips) {
  OdometryStep in;
  in.stamp = kStamp;
  in.prev_from_current = Pose2(0.49, -0.01, 0.002);
  in.sigma_forward_m = 0.005;
  in.sigma_lateral_m = 0.0031;
  in.sigma_theta_rad = 0.0014;
  const OdometryStep out = FromIdl(ToIdl(in));
  ExpectSameStamp(out.stamp, in.stamp);
  EXPECT_EQ(out.prev_from_current.x(), in.prev_from_current.x());
  EXPECT_EQ(out.prev_from_current.y(), in.prev_from_current.y());
  EXPECT_EQ(out.prev_from_current.theta(), in.prev_from_current.theta());
  EXPECT_EQ(out.sigma_forward_m, in.sigma_forward_m);
  EXPECT_EQ(out.sigma_lateral_m, in.sigma_lateral_m);
  EXPECT_EQ(out.sigma_theta_rad, in.sigma_theta_rad);
}

TEST(Convert, ScanRoundTrips) {
  Scan in{kStamp, 10.0, {{1.5, 0.25}, {9.99, -3.0}}};
  const Scan out = FromIdl(ToIdl(in));
  ExpectSameStamp(out.stamp, in.stamp);
  EXPECT_EQ(out.max_range_m, 10.0);
  ASSERT_EQ(out.returns.size(), 2u);
  ExpectSameReturns(out.returns, in.returns);
}

TEST(Convert, FeaturesRoundTrip) {
  Features in{kStamp, 7.5, {{2.25, 0.5}, {4.0, -1.25}, {0.75, 3.0}}, {4, 9, 11}};
  const Features out = FromIdl(ToIdl(in));
  ExpectSameStamp(out.stamp, in.stamp);
  EXPECT_EQ(out.max_range_m, 7.5);
  ASSERT_EQ(out.returns.size(), 3u);
  ExpectSameReturns(out.returns, in.returns);
  EXPECT_EQ(out.scan_indices, in.scan_indices);
}

TEST(Convert, GroundTruthRoundTrips) {
  GroundTruth in;
  in.stamp = kStamp;
  in.robot_in_world = Pose2(3.5, -99.5, 1.25);
  in.returns = {{17, 3, -1, false}, {-1, -1, 5, false}, {20001, 42, 8, true}};
  const GroundTruth out = FromIdl(ToIdl(in));
  ExpectSameStamp(out.stamp, in.stamp);
  EXPECT_EQ(out.robot_in_world.x(), 3.5);
  EXPECT_EQ(out.robot_in_world.y(), -99.5);
  EXPECT_EQ(out.robot_in_world.theta(), in.robot_in_world.theta());
  ASSERT_EQ(out.returns.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(out.returns[i].landmark_id, in.returns[i].landmark_id);
    EXPECT_EQ(out.returns[i].map_index, in.returns[i].map_index);
    EXPECT_EQ(out.returns[i].object_id, in.returns[i].object_id);
    EXPECT_EQ(out.returns[i].changed, in.returns[i].changed);
  }
}

TEST(Convert, GlobalMapRoundTripsWhole) {
  GlobalMap in;
  in.stamp = kStamp;
  in.mapped_area = Box2{-400, -20, 401, 21};
  for (int i = 0; i < 4000; ++i) in.landmarks.emplace_back(i * 0.1, -i * 0.01);
  const GlobalMap out = FromIdl(ToIdl(in));
  ExpectSameStamp(out.stamp, in.stamp);
  EXPECT_EQ(out.landmarks, in.landmarks);
  EXPECT_EQ(out.mapped_area.min_x_m, -400);
  EXPECT_EQ(out.mapped_area.min_y_m, -20);
  EXPECT_EQ(out.mapped_area.max_x_m, 401);
  EXPECT_EQ(out.mapped_area.max_y_m, 21);
}

TEST(Convert, LocalMapRoundTrips) {
  LocalMap in;
  in.stamp = kStamp;
  in.map_id = 0xfeedbeef12345678ull;
  in.robot_in_local = Pose2(12.5, -0.3, 0.01);
  in.features = {{2, Eigen::Vector2d(1.0, 2.0), 3}, {7, Eigen::Vector2d(-4.5, 8.25), 40}};
  in.observed_ids = {7, 2};
  const LocalMap out = FromIdl(ToIdl(in));
  ExpectSameStamp(out.stamp, in.stamp);
  EXPECT_EQ(out.map_id, in.map_id);
  EXPECT_EQ(out.robot_in_local.x(), 12.5);
  EXPECT_EQ(out.robot_in_local.y(), -0.3);
  EXPECT_EQ(out.robot_in_local.theta(), in.robot_in_local.theta());
  ASSERT_EQ(out.features.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_EQ(out.features[i].id, in.features[i].id);
    EXPECT_EQ(out.features[i].position_m, in.features[i].position_m);
    EXPECT_EQ(out.features[i].first_seq, in.features[i].first_seq);
  }
  EXPECT_EQ(out.observed_ids, in.observed_ids);
  const LocalMapDelta whole = DeltaOf(ToIdl(in));
  EXPECT_FALSE(whole.delta);

  LocalMapDelta delta;
  delta.delta = true;
  delta.base_seq = 41;
  delta.removed_ids = {9, 11};
  delta.feature_count = 17;
  const LocalMapDelta back = DeltaOf(ToIdl(in, delta));
  EXPECT_TRUE(back.delta);
  EXPECT_EQ(back.base_seq, 41u);
  EXPECT_EQ(back.removed_ids, delta.removed_ids);
  EXPECT_EQ(back.feature_count, 17u);
  EXPECT_EQ(FromIdl(ToIdl(in, delta)).features.size(), 2u);
}

TEST(Convert, RunInfoRoundTrips) {
  RunInfo in{kStamp, "paper", 7, 0.5, 400, {{1, 150}, {4, 250}}, "lockstep", true};
  const RunInfo out = FromIdl(ToIdl(in));
  ASSERT_EQ(out.robots.size(), 2u);
  EXPECT_EQ(out.robots[1].robot, 4u);
  EXPECT_EQ(out.robots[1].viewpoint_count, 250u);
  ExpectSameStamp(out.stamp, in.stamp);
  EXPECT_EQ(out.scenario_name, "paper");
  EXPECT_EQ(out.seed, 7u);
  EXPECT_EQ(out.change_ratio, 0.5);
  EXPECT_EQ(out.viewpoint_count, 400u);
  EXPECT_EQ(out.mode, "lockstep");
  EXPECT_TRUE(out.finished);
}

}  // namespace
}  // namespace reloc
