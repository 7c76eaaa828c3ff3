#include "reloc/common/lockstep.h"

#include <gtest/gtest.h>

namespace reloc {
namespace {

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

TEST(AckBook, ListsMissingConsumersInNameOrderOnce) {
  AckBook book({"c", "a", "b", "a"});
  EXPECT_EQ(book.Missing(0), (std::vector<std::string>{"a", "b", "c"}));
}

}  // namespace
}  // namespace reloc
