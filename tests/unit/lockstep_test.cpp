#include "reloc/common/lockstep.h"

#include <gtest/gtest.h>

namespace reloc {
namespace {

TEST(ResumeAcks, AConsumerNotHeardIsBookedAtThePointSoThatTheRunGoesOn) {
  // SEIF was killed with the source: not heard. The point's viewpoint went out with the killed
  // source, so the restarted SEIF can only start on the next one; waiting for its
  // acknowledgement of 1634 would stall the run for good.
  const std::vector<std::string> expected{"evaluator", "landmark-detector", "seif"};
  const std::vector<HeardAck> heard{{7, "landmark-detector", 1634, 3},
                                    {7, "evaluator", 1634, 3},
                                    {9, "seif", 12, 3}};  // another run's
  const auto point = FindResumePoint(expected, heard);
  ASSERT_TRUE(point.has_value());
  EXPECT_EQ(point->last_done.at(3), 1634u);
  AckBook book(expected);
  book.set_robots({{3, 2421}});
  for (const auto& ack : ResumeAcks(expected, heard, *point)) {
    book.Record(ack.consumer, ack.robot, ack.seq);
  }
  EXPECT_TRUE(book.AllAcknowledged(3, 1634)) << ::testing::PrintToString(book.Missing(3, 1634));
  EXPECT_FALSE(book.AllAcknowledged(3, 1635));
}

TEST(ResumeAcks, HeardConsumersKeepWhatTheyAcknowledged) {
  const std::vector<std::string> expected{"a", "b"};
  const std::vector<HeardAck> heard{{7, "a", 40, 1}, {7, "b", 38, 1}};
  const auto point = FindResumePoint(expected, heard);
  ASSERT_TRUE(point.has_value());
  const auto acks = ResumeAcks(expected, heard, *point);
  ASSERT_EQ(acks.size(), 2u);  // nothing added: both were heard
  AckBook book(expected);
  book.set_robots({{1, 400}});
  for (const auto& ack : acks) book.Record(ack.consumer, ack.robot, ack.seq);
  EXPECT_TRUE(book.AllAcknowledged(1, 38));
  EXPECT_FALSE(book.AllAcknowledged(1, 39));  // b has not done 39: the source waits for it
}

TEST(FindResumePoint, NothingHeardIsANewRun) {
  EXPECT_FALSE(FindResumePoint({"seif"}, {}).has_value());
  EXPECT_FALSE(FindResumePoint({"seif"}, {{7, "someone-else", 40}}).has_value());
}

TEST(FindResumePoint, TheRunOfMostConsumersFromTheSlowestOfThem) {
  const std::vector<std::string> expected = {"detector", "seif", "hybrid"};
  // The latest of each consumer counts, whatever order the history arrives in.
  const auto point = FindResumePoint(expected,
                                     {{7, "detector", 41},
                                      {7, "detector", 42},
                                      {7, "seif", 40},
                                      {7, "seif", 39},
                                      {7, "hybrid", 42},
                                      {3, "hybrid", 400}});  // an older run's last ack
  ASSERT_TRUE(point.has_value());
  EXPECT_EQ(point->run_id, 7u);
  EXPECT_EQ(point->last_done.at(1), 40u);
}

TEST(FindResumePoint, AConsumerNotHeardDoesNotHoldTheOthersBack) {
  const auto point = FindResumePoint({"detector", "seif"}, {{9, "detector", 120}});
  ASSERT_TRUE(point.has_value());
  EXPECT_EQ(point->run_id, 9u);
  EXPECT_EQ(point->last_done.at(1), 120u);
}

TEST(FindResumePoint, ATieBetweenRunsGoesToTheOneAcknowledgedFurthest) {
  const auto point = FindResumePoint({"a", "b"}, {{1, "a", 5}, {2, "b", 9}});
  ASSERT_TRUE(point.has_value());
  EXPECT_EQ(point->run_id, 2u);
  EXPECT_EQ(point->last_done.at(1), 9u);
}

TEST(AckBook, WaitsForEveryExpectedConsumer) {
  AckBook book({"seif", "detector"});
  EXPECT_FALSE(book.AllAcknowledged(1, 0));
  book.Record("detector", 1, 0);
  EXPECT_FALSE(book.AllAcknowledged(1, 0));
  EXPECT_EQ(book.Missing(1, 0), std::vector<std::string>{"seif"});
  book.Record("seif", 1, 0);
  EXPECT_TRUE(book.AllAcknowledged(1, 0));
  EXPECT_FALSE(book.AllAcknowledged(1, 1));
}

TEST(AckBook, ALaterAckCoversEarlierViewpointsAndAnOlderOneNeverLowersIt) {
  AckBook book({"a"});
  book.Record("a", 1, 7);
  book.Record("a", 1, 3);
  EXPECT_TRUE(book.AllAcknowledged(1, 7));
  EXPECT_FALSE(book.AllAcknowledged(1, 8));
}

TEST(AckBook, IgnoresAndCountsUnexpectedConsumers) {
  AckBook book({"a"});
  book.Record("intruder", 1, 100);
  EXPECT_EQ(book.unexpected_acks(), 1u);
  EXPECT_FALSE(book.AllAcknowledged(1, 0));
}

TEST(AckBook, IgnoresAndCountsAcksBeyondTheRunsLastViewpoint) {
  AckBook book({"a"});
  book.Record("a", 1, UINT64_MAX);  // no bound set yet, but beyond any seq a book can hold
  EXPECT_EQ(book.acks_beyond_run(), 1u);
  EXPECT_FALSE(book.AllAcknowledged(1, 0));
  book.set_last_viewpoint(1, 5);
  book.Record("a", 1, 6);
  book.Record("a", 1, 1u << 30);
  EXPECT_EQ(book.acks_beyond_run(), 3u);
  EXPECT_FALSE(book.AllAcknowledged(1, 0));
  book.Record("a", 1, 5);  // ahead of what a restarted source published, but in the run: taken
  EXPECT_TRUE(book.AllAcknowledged(1, 5));
  EXPECT_EQ(book.acks_beyond_run(), 3u);
}

TEST(FindResumePoint, EachRobotFromTheSlowestOfItsConsumers) {
  const auto point = FindResumePoint({"seif", "hybrid"},
                                     {{4, "seif", 0, 0},  // ready
                                      {4, "hybrid", 0, 0},
                                      {4, "seif", 30, 1},
                                      {4, "hybrid", 28, 1},
                                      {4, "seif", 12, 2},
                                      {4, "hybrid", 15, 2},
                                      {4, "seif", 7, 3}});  // hybrid has done none of robot 3
  ASSERT_TRUE(point.has_value());
  EXPECT_EQ(point->last_done.at(1), 28u);
  EXPECT_EQ(point->last_done.at(2), 12u);
  EXPECT_EQ(point->last_done.at(3), 0u);
  EXPECT_EQ(point->last_done.count(4), 0u);  // not heard of: from its first viewpoint
}

TEST(AckBook, EachRobotGoesAtItsOwnPace) {
  AckBook book({"a", "b"});
  book.set_robots({{1, 10}, {2, 20}});
  EXPECT_FALSE(book.AllReady());
  book.Record("a", 0, 0);  // ready for every robot
  book.Record("b", 0, 0);
  EXPECT_TRUE(book.AllReady());
  book.Record("a", 2, 5);
  book.Record("b", 2, 4);
  EXPECT_TRUE(book.AllAcknowledged(2, 4));
  EXPECT_FALSE(book.AllAcknowledged(2, 5));
  EXPECT_FALSE(book.AllAcknowledged(1, 1));
  EXPECT_EQ(book.Missing(2, 5), std::vector<std::string>{"b"});
  book.Record("a", 1, 11);  // beyond robot 1's last, though within robot 2's
  EXPECT_EQ(book.acks_beyond_run(), 1u);
  book.Record("a", 7, 1);  // a robot the run does not have
  EXPECT_EQ(book.unknown_robot_acks(), 1u);
  EXPECT_FALSE(book.AllAcknowledged(7, 0));
}

TEST(AckBook, ListsMissingConsumersInNameOrderOnce) {
  AckBook book({"c", "a", "b", "a"});
  EXPECT_EQ(book.Missing(1, 0), (std::vector<std::string>{"a", "b", "c"}));
}

}  // namespace
}  // namespace reloc
