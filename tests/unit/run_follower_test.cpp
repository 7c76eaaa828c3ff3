#include "reloc/node/run_follower.h"

#include <gtest/gtest.h>

#include <vector>

#include "Odometry.h"

namespace reloc::dds {
namespace {

msg::RunInfo Info(std::uint64_t run,
                  std::vector<std::pair<std::uint32_t, std::uint32_t>> robots,
                  bool finished) {
  msg::RunInfo info;
  info.header().run_id(run);
  std::uint32_t total = 0;
  for (const auto& [robot, count] : robots) {
    msg::RobotRun r;
    r.robot(robot);
    r.viewpoint_count(count);
    info.robots().push_back(r);
    total += count;
  }
  info.viewpoint_count(total);
  info.finished(finished);
  return info;
}

msg::Odometry Sample(std::uint64_t run, std::uint32_t robot, std::uint64_t seq) {
  msg::Odometry o;
  o.header().run_id(run);
  o.header().robot(robot);
  o.header().seq(seq);
  return o;
}

TEST(RunFollower, AFinishedRunInfoEndsARobotItsSourceStoppedEarlyAndNoOther) {
  RunFollower run;
  ASSERT_TRUE(run.OnRunInfo(Info(7, {{1, 6}, {2, 6}}, false)));
  EXPECT_FALSE(run.OnRunInfo(Info(7, {{1, 6}, {2, 3}}, true)));
  EXPECT_TRUE(run.finished());
  EXPECT_EQ(run.robots().at(1), 6u);
  EXPECT_EQ(run.robots().at(2), 3u);
  EXPECT_EQ(run.viewpoint_count(), 9u);
  EXPECT_EQ(run.ended_early(), 1u);
  // Robot 2's viewpoints after its end are no viewpoints of the run any more.
  std::vector<msg::Odometry> early;
  EXPECT_TRUE(run.Admit(Sample(7, 2, 3), &early, "odometry"));
  EXPECT_FALSE(run.Admit(Sample(7, 2, 4), &early, "odometry"));
  EXPECT_EQ(run.out_of_run(), 1u);
}

TEST(RunFollower, AFinishedRunInfoCannotLengthenARobotNorAddOne) {
  RunFollower run;
  ASSERT_TRUE(run.OnRunInfo(Info(7, {{1, 6}}, false)));
  EXPECT_FALSE(run.OnRunInfo(Info(7, {{1, 9}, {4, 2}}, true)));
  EXPECT_EQ(run.robots().size(), 1u);
  EXPECT_EQ(run.robots().at(1), 6u);
  EXPECT_EQ(run.ended_early(), 0u);
}

TEST(RunFollower, AFinishedRunInfoGivesTheLengthOfARobotOfUnknownLength) {
  RunFollower run;
  ASSERT_TRUE(run.OnRunInfo(Info(7, {{1, 0}}, false)));
  EXPECT_FALSE(run.OnRunInfo(Info(7, {{1, 40}}, true)));
  EXPECT_EQ(run.robots().at(1), 40u);
  EXPECT_EQ(run.viewpoint_count(), 40u);
  EXPECT_EQ(run.ended_early(), 0u);
}

TEST(RunFollower, OnlyTheFirstFinishedRunInfoOfARunCounts) {
  RunFollower run;
  ASSERT_TRUE(run.OnRunInfo(Info(7, {{1, 6}}, false)));
  EXPECT_FALSE(run.OnRunInfo(Info(7, {{1, 6}}, true)));
  EXPECT_FALSE(run.OnRunInfo(Info(7, {{1, 2}}, true)));  // a late, contradicting one
  EXPECT_EQ(run.robots().at(1), 6u);
}

}  // namespace
}  // namespace reloc::dds
