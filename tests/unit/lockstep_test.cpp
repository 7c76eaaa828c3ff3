#include "reloc/common/lockstep.h"

#include <gtest/gtest.h>

namespace reloc {
namespace {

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
  EXPECT_EQ(point->last_done, 40u);
}

TEST(FindResumePoint, AConsumerNotHeardDoesNotHoldTheOthersBack) {
  const auto point = FindResumePoint({"detector", "seif"}, {{9, "detector", 120}});
  ASSERT_TRUE(point.has_value());
  EXPECT_EQ(point->run_id, 9u);
  EXPECT_EQ(point->last_done, 120u);
}

TEST(FindResumePoint, ATieBetweenRunsGoesToTheOneAcknowledgedFurthest) {
  const auto point = FindResumePoint({"a", "b"}, {{1, "a", 5}, {2, "b", 9}});
  ASSERT_TRUE(point.has_value());
  EXPECT_EQ(point->run_id, 2u);
  EXPECT_EQ(point->last_done, 9u);
}

TEST(AckBook, WaitsForEveryExpectedConsumer) {
  AckBook book({"seif", "detector"});
  EXPECT_FALSE(book.AllAcknowledged(0));
  book.Record("detector", 0);
  EXPECT_FALSE(book.AllAcknowledged(0));
  EXPECT_EQ(book.Missing(0), std::vector<std::string>{"seif"});
  book.Record("seif", 0);
  EXPECT_TRUE(book.AllAcknowledged(0));
  EXPECT_FALSE(book.AllAcknowledged(1));
}

TEST(AckBook, ALaterAckCoversEarlierViewpointsAndAnOlderOneNeverLowersIt) {
  AckBook book({"a"});
  book.Record("a", 7);
  book.Record("a", 3);
  EXPECT_TRUE(book.AllAcknowledged(7));
  EXPECT_FALSE(book.AllAcknowledged(8));
}

TEST(AckBook, IgnoresAndCountsUnexpectedConsumers) {
  AckBook book({"a"});
  book.Record("intruder", 100);
  EXPECT_EQ(book.unexpected_acks(), 1u);
  EXPECT_FALSE(book.AllAcknowledged(0));
}

TEST(AckBook, IgnoresAndCountsAcksBeyondTheRunsLastViewpoint) {
  AckBook book({"a"});
  book.Record("a", UINT64_MAX);  // no bound set yet, but beyond any seq a book can hold
  EXPECT_EQ(book.acks_beyond_run(), 1u);
  EXPECT_FALSE(book.AllAcknowledged(0));
  book.set_last_viewpoint(5);
  book.Record("a", 6);
  book.Record("a", 1u << 30);
  EXPECT_EQ(book.acks_beyond_run(), 3u);
  EXPECT_FALSE(book.AllAcknowledged(0));
  book.Record("a", 5);  // ahead of what a restarted source published, but in the run: taken
  EXPECT_TRUE(book.AllAcknowledged(5));
  EXPECT_EQ(book.acks_beyond_run(), 3u);
}

TEST(AckBook, ListsMissingConsumersInNameOrderOnce) {
  AckBook book({"c", "a", "b", "a"});
  EXPECT_EQ(book.Missing(0), (std::vector<std::string>{"a", "b", "c"}));
}

}  // namespace
}  // namespace reloc
