#include "reloc/common/sequence.h"

#include <gtest/gtest.h>

namespace reloc {
namespace {

using Verdict = SequenceTracker::Verdict;

TEST(SequenceTracker, AcceptsAnInOrderStream) {
  SequenceTracker tracker(1);
  for (std::uint64_t seq = 1; seq <= 10; ++seq) EXPECT_EQ(tracker.Observe(seq), Verdict::kNext);
  EXPECT_EQ(tracker.accepted(), 10u);
  EXPECT_EQ(tracker.missing(), 0u);
  EXPECT_EQ(tracker.next_expected(), 11u);
}

TEST(SequenceTracker, CountsTheSamplesAGapSkipped) {
  SequenceTracker tracker(1);
  tracker.Observe(1);
  EXPECT_EQ(tracker.Observe(5), Verdict::kGap);
  EXPECT_EQ(tracker.missing(), 3u);
  EXPECT_EQ(tracker.Observe(6), Verdict::kNext);
}

TEST(SequenceTracker, RejectsDuplicatesAndStaleSamples) {
  SequenceTracker tracker(1);
  tracker.Observe(1);
  tracker.Observe(2);
  tracker.Observe(3);
  EXPECT_EQ(tracker.Observe(3), Verdict::kDuplicate);
  EXPECT_EQ(tracker.Observe(1), Verdict::kStale);
  EXPECT_EQ(tracker.duplicates(), 1u);
  EXPECT_EQ(tracker.stale(), 1u);
  EXPECT_EQ(tracker.accepted(), 3u);
  EXPECT_EQ(tracker.next_expected(), 4u);
}

TEST(SequenceTracker, AFirstSampleBeforeTheExpectedOneIsStale) {
  SequenceTracker tracker(5);
  EXPECT_EQ(tracker.Observe(4), Verdict::kStale);
  EXPECT_EQ(tracker.accepted(), 0u);
}

}  // namespace
}  // namespace reloc
