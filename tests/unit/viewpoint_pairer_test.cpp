#include "reloc/common/viewpoint_pairer.h"

#include <gtest/gtest.h>

namespace reloc {
namespace {

using Pairer = ViewpointPairer<Scan>;
using Verdict = Pairer::Verdict;

OdometryStep Odo(std::uint64_t seq) {
  OdometryStep o;
  o.stamp.seq = seq;
  return o;
}

Scan ScanOf(std::uint64_t seq) {
  Scan s;
  s.stamp.seq = seq;
  return s;
}

TEST(ViewpointPairer, ReleasesAViewpointOnceBothPartsArrived) {
  Pairer pairer(1.0);
  EXPECT_EQ(pairer.AddOdometry(Odo(1), 0.0), Verdict::kAccepted);
  EXPECT_TRUE(pairer.Release(0.0).empty());
  EXPECT_EQ(pairer.AddObservation(ScanOf(1), 0.0), Verdict::kAccepted);
  const auto released = pairer.Release(0.0);
  ASSERT_EQ(released.size(), 1u);
  EXPECT_TRUE(released[0].complete());
  EXPECT_EQ(pairer.last_released(), 1u);
}

TEST(ViewpointPairer, RejectsDuplicatesAndStaleParts) {
  Pairer pairer(1.0);
  pairer.AddOdometry(Odo(1), 0.0);
  EXPECT_EQ(pairer.AddOdometry(Odo(1), 0.0), Verdict::kDuplicate);
  pairer.AddObservation(ScanOf(1), 0.0);
  pairer.Release(0.0);
  EXPECT_EQ(pairer.AddObservation(ScanOf(1), 0.0), Verdict::kStale);
  EXPECT_EQ(pairer.AddOdometry(Odo(1), 0.0), Verdict::kStale);
}

TEST(ViewpointPairer, PutsOutOfOrderPartsBackInOrder) {
  Pairer pairer(1.0);
  pairer.AddOdometry(Odo(2), 0.0);
  pairer.AddObservation(ScanOf(2), 0.0);
  EXPECT_EQ(pairer.AddOdometry(Odo(1), 0.0), Verdict::kReordered);
  EXPECT_EQ(pairer.AddObservation(ScanOf(1), 0.0), Verdict::kReordered);
  const auto released = pairer.Release(0.0);
  ASSERT_EQ(released.size(), 2u);
  EXPECT_EQ(released[0].seq, 1u);
  EXPECT_EQ(released[1].seq, 2u);
}

TEST(ViewpointPairer, HoldsAViewpointAfterAGapSoThatALateOneIsNotLost) {
  Pairer pairer(2.0);
  pairer.AddOdometry(Odo(1), 0.0);
  pairer.AddObservation(ScanOf(1), 0.0);
  ASSERT_EQ(pairer.Release(0.0).size(), 1u);
  pairer.AddOdometry(Odo(3), 0.5);
  pairer.AddObservation(ScanOf(3), 0.5);
  EXPECT_TRUE(pairer.Release(0.6).empty()) << "2 may still come";
  EXPECT_EQ(pairer.AddObservation(ScanOf(2), 0.7), Verdict::kReordered);
  EXPECT_EQ(pairer.AddOdometry(Odo(2), 0.8), Verdict::kReordered);
  const auto released = pairer.Release(0.8);
  ASSERT_EQ(released.size(), 2u);
  EXPECT_EQ(released[0].seq, 2u);
  EXPECT_EQ(released[1].seq, 3u);
}

TEST(ViewpointPairer, GivesUpOnAGapAfterTheTimeout) {
  Pairer pairer(2.0);
  pairer.AddOdometry(Odo(1), 0.0);
  pairer.AddObservation(ScanOf(1), 0.0);
  pairer.Release(0.0);
  pairer.AddOdometry(Odo(3), 1.0);
  pairer.AddObservation(ScanOf(3), 1.0);
  EXPECT_TRUE(pairer.Release(2.9).empty());
  const auto released = pairer.Release(3.0);
  ASSERT_EQ(released.size(), 1u);
  EXPECT_EQ(released[0].seq, 3u);
}

TEST(ViewpointPairer, ALateViewpointOneIsNotLostBehindAnEarlyViewpointTwo) {
  Pairer pairer(2.0);
  pairer.AddOdometry(Odo(2), 0.0);
  pairer.AddObservation(ScanOf(2), 0.0);
  EXPECT_TRUE(pairer.Release(0.1).empty());
  pairer.AddOdometry(Odo(1), 0.2);
  pairer.AddObservation(ScanOf(1), 0.2);
  const auto released = pairer.Release(0.2);
  ASSERT_EQ(released.size(), 2u);
  EXPECT_EQ(released[0].seq, 1u);
}

TEST(ViewpointPairer, AConsumerJoiningMidRunWaitsTheTimeoutOnce) {
  Pairer pairer(2.0);
  pairer.AddOdometry(Odo(500), 0.0);
  pairer.AddObservation(ScanOf(500), 0.0);
  EXPECT_TRUE(pairer.Release(1.0).empty());
  EXPECT_EQ(pairer.Release(2.0).size(), 1u);
  pairer.AddOdometry(Odo(501), 2.1);
  pairer.AddObservation(ScanOf(501), 2.1);
  EXPECT_EQ(pairer.Release(2.1).size(), 1u);
}

TEST(ViewpointPairer, HoldsLaterViewpointsBehindAnIncompleteOneUntilItsTimeout) {
  Pairer pairer(2.0);
  pairer.AddObservation(ScanOf(1), 0.0);  // its odometry never comes
  pairer.AddOdometry(Odo(2), 0.5);
  pairer.AddObservation(ScanOf(2), 0.5);
  EXPECT_TRUE(pairer.Release(1.0).empty());
  const auto released = pairer.Release(2.0);
  ASSERT_EQ(released.size(), 2u);
  EXPECT_FALSE(released[0].odometry.has_value());
  EXPECT_TRUE(released[0].observation.has_value());
  EXPECT_TRUE(released[1].complete());
}

TEST(ViewpointPairer, ALatePartCompletesItsViewpointEvenAfterALaterOneCompleted) {
  Pairer pairer(2.0);
  pairer.AddOdometry(Odo(1), 0.0);
  pairer.AddOdometry(Odo(2), 0.0);
  pairer.AddObservation(ScanOf(2), 0.0);
  EXPECT_TRUE(pairer.Release(0.1).empty());
  EXPECT_EQ(pairer.AddObservation(ScanOf(1), 0.2), Verdict::kReordered);
  const auto released = pairer.Release(0.2);
  ASSERT_EQ(released.size(), 2u);
  EXPECT_TRUE(released[0].complete());
  EXPECT_TRUE(released[1].complete());
}

TEST(ViewpointPairer, ReleasesAnIncompleteViewpointAfterTheTimeout) {
  Pairer pairer(2.0);
  pairer.AddOdometry(Odo(1), 10.0);
  EXPECT_TRUE(pairer.Release(11.9).empty());
  const auto released = pairer.Release(12.0);
  ASSERT_EQ(released.size(), 1u);
  EXPECT_FALSE(released[0].observation.has_value());
}

TEST(ViewpointPairer, OrderIsJudgedWithinAStreamNotAcrossTheTwo) {
  Pairer pairer(2.0);
  EXPECT_EQ(pairer.AddOdometry(Odo(7), 0.0), Verdict::kAccepted);
  EXPECT_EQ(pairer.AddObservation(ScanOf(6), 0.0), Verdict::kAccepted);
  EXPECT_EQ(pairer.AddObservation(ScanOf(7), 0.0), Verdict::kAccepted);
}

TEST(ViewpointPairer, ResetForgetsTheRun) {
  Pairer pairer(1.0);
  pairer.AddOdometry(Odo(5), 0.0);
  pairer.AddObservation(ScanOf(5), 0.0);
  pairer.Release(0.0);
  pairer.Reset();
  EXPECT_EQ(pairer.AddOdometry(Odo(1), 0.0), Verdict::kAccepted);
}

}  // namespace
}  // namespace reloc
