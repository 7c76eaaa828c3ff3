#include "reloc/evaluation/run_record.h"

#include <gtest/gtest.h>

namespace reloc::evaluation {
namespace {

Estimate MakeEstimate(std::uint64_t seq, double error_x) {
  Estimate e;
  e.stamp.seq = seq;
  e.stamp.stamp_ns = static_cast<std::int64_t>(seq) * 250'000'000;  // 4 viewpoints a second
  e.valid = error_x >= 0.0;
  e.robot_in_global = Pose2(error_x, 0.0, 0.0);
  e.state = RelocationState::kCandidate;
  return e;
}

TEST(RunRecord, RelocationIsWhenTheErrorStaysUnderTwoMetresAndItsErrorIsSummedUpFromThere) {
  RunRecord record;
  const double errors[] = {-1.0, 3.0, 1.0, 0.5, 0.2};  // -1: no hypothesis yet
  for (std::uint64_t seq = 1; seq <= 5; ++seq) {
    record.AddTruth(seq, Pose2());
    record.AddEstimate("hybrid", MakeEstimate(seq, errors[seq - 1]));
  }
  const auto summaries = record.Summaries(5);
  ASSERT_EQ(summaries.size(), 1u);
  const SchemeSummary& s = summaries[0];
  EXPECT_EQ(s.relocated_at, 3);
  EXPECT_DOUBLE_EQ(s.relocated_at_s, 0.75);
  EXPECT_DOUBLE_EQ(s.error_after_median_m, 0.5);  // of 1.0, 0.5, 0.2
  EXPECT_DOUBLE_EQ(s.error_after_p90_m, 1.0);
  EXPECT_DOUBLE_EQ(s.goal_error_m, 0.2);
  EXPECT_EQ(s.missing, 0u);
}

TEST(RunRecord, NeverRelocatedHasNoErrorAfterIt) {
  RunRecord record;
  for (std::uint64_t seq = 1; seq <= 3; ++seq) {
    record.AddTruth(seq, Pose2());
    record.AddEstimate("hybrid", MakeEstimate(seq, 5.0));
  }
  const SchemeSummary s = record.Summaries(3).at(0);
  EXPECT_EQ(s.relocated_at, -1);
  EXPECT_DOUBLE_EQ(s.relocated_at_s, -1.0);
  EXPECT_DOUBLE_EQ(s.error_after_median_m, -1.0);
  EXPECT_DOUBLE_EQ(s.error_after_p90_m, -1.0);
}

}  // namespace
}  // namespace reloc::evaluation
