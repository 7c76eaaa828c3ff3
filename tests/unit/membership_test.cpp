#include "reloc/common/membership.h"

#include <gtest/gtest.h>

#include <map>
#include <string>
#include <vector>

namespace reloc {
namespace {

TEST(Rendezvous, EveryRobotHasOneOwnerAndTheyShareTheRobots) {
  const std::vector<std::string> members = {"hybrid-a", "hybrid-b"};
  std::map<std::string, int> owned;
  for (std::uint32_t robot = 1; robot <= 64; ++robot) ++owned[RendezvousOwner(robot, members)];
  EXPECT_EQ(owned["hybrid-a"] + owned["hybrid-b"], 64);
  EXPECT_GT(owned["hybrid-a"], 16);  // a fair share, not all to one
  EXPECT_GT(owned["hybrid-b"], 16);
  EXPECT_EQ(RendezvousOwner(3, {}), "");
}

TEST(Rendezvous, AMemberLeavingMovesOnlyItsRobots) {
  const std::vector<std::string> three = {"a", "b", "c"};
  const std::vector<std::string> two = {"a", "c"};
  for (std::uint32_t robot = 1; robot <= 100; ++robot) {
    const std::string before = RendezvousOwner(robot, three);
    if (before != "b") {
      EXPECT_EQ(RendezvousOwner(robot, two), before) << robot;
    }
  }
}

TEST(Membership, AMemberNotHeardWithinTheTimeoutHasLeft) {
  Membership m("a", 1.0);
  EXPECT_EQ(m.Update(0.0), std::vector<std::string>{"a"});
  m.Heard("b", 0.5);
  m.Heard("a", 0.5);  // itself: always live, never "heard"
  EXPECT_EQ(m.Update(1.0), (std::vector<std::string>{"a", "b"}));
  m.Heard("b", 0.2);  // an older heartbeat does not move the last one back
  EXPECT_EQ(m.Update(1.4), (std::vector<std::string>{"a", "b"}));
  EXPECT_EQ(m.Update(1.6), std::vector<std::string>{"a"});
  for (std::uint32_t robot = 1; robot <= 8; ++robot) EXPECT_TRUE(m.Owns(robot));
}

}  // namespace
}  // namespace reloc
