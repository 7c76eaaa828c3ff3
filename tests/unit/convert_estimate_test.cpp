// The estimate topic's conversion (common/node/src/convert.cpp): every field of
// reloc::msg::Estimate round-trips with a value of its own, none a default.
#include <gtest/gtest.h>

#include "reloc/node/convert.h"

namespace reloc {
namespace {

void ExpectSamePose(const Pose2& a, const Pose2& b) {
  EXPECT_EQ(a.x(), b.x());
  EXPECT_EQ(a.y(), b.y());
  EXPECT_EQ(a.theta(), b.theta());
}

TEST(EstimateConvert, EveryFieldRoundTrips) {
  Estimate in;
  in.stamp = StampedSeq{0x0123456789abcdefull, 321, 160500000000ll, 2};
  in.state = RelocationState::kCandidate;
  in.valid = true;
  in.global_from_local = Pose2(10.5, -3.25, 0.75);
  in.raw_global_from_local = Pose2(10.25, -3.5, 0.5);
  in.robot_in_global = Pose2(12.0, 4.0, -1.5);
  in.best_ratio = 0.625;
  in.best_preference = 3.5;
  in.false_alarms = 0.0125;
  in.best_inliers = 17;
  in.best_scorings = 29;
  in.refined_inliers = 23;
  in.best_id = 4242;
  in.hypotheses = 12345;
  in.features = 321;
  in.new_features = 3;
  in.queued_features = 5;
  in.new_hypotheses = 77;
  in.pairs_scored = 1000;
  in.generation_ms = 0.375;
  in.compute_ms = 1.125;
  in.group_sizes = {5, 9, 13};
  in.group_draws = {2, 4, 6};
  const msg::Estimate wire = ToIdl(in, "hybrid");
  EXPECT_EQ(wire.scheme(), "hybrid");
  const Estimate out = FromIdl(wire);
  EXPECT_EQ(out.stamp.run_id, in.stamp.run_id);
  EXPECT_EQ(out.stamp.seq, in.stamp.seq);
  EXPECT_EQ(out.stamp.stamp_ns, in.stamp.stamp_ns);
  EXPECT_EQ(out.state, in.state);
  EXPECT_EQ(out.valid, in.valid);
  ExpectSamePose(out.global_from_local, in.global_from_local);
  ExpectSamePose(out.raw_global_from_local, in.raw_global_from_local);
  ExpectSamePose(out.robot_in_global, in.robot_in_global);
  EXPECT_EQ(out.best_ratio, in.best_ratio);
  EXPECT_EQ(out.best_preference, in.best_preference);
  EXPECT_EQ(out.false_alarms, in.false_alarms);
  EXPECT_EQ(out.best_inliers, in.best_inliers);
  EXPECT_EQ(out.best_scorings, in.best_scorings);
  EXPECT_EQ(out.refined_inliers, in.refined_inliers);
  EXPECT_EQ(out.best_id, in.best_id);
  EXPECT_EQ(out.hypotheses, in.hypotheses);
  EXPECT_EQ(out.features, in.features);
  EXPECT_EQ(out.new_features, in.new_features);
  EXPECT_EQ(out.queued_features, in.queued_features);
  EXPECT_EQ(out.new_hypotheses, in.new_hypotheses);
  EXPECT_EQ(out.pairs_scored, in.pairs_scored);
  EXPECT_EQ(out.generation_ms, in.generation_ms);
  EXPECT_EQ(out.compute_ms, in.compute_ms);
  EXPECT_EQ(out.group_sizes, in.group_sizes);
  EXPECT_EQ(out.group_draws, in.group_draws);
}

TEST(EstimateConvert, EveryStateRoundTrips) {
  for (const RelocationState state : {RelocationState::kWaitingForMap,
                                      RelocationState::kNoHypothesis,
                                      RelocationState::kCandidate,
                                      RelocationState::kRelocated}) {
    Estimate in;
    in.state = state;
    EXPECT_EQ(FromIdl(ToIdl(in, "x")).state, state);
  }
}

}  // namespace
}  // namespace reloc
