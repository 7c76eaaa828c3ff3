#include "reloc/pipeline/pipeline.h"

#include <gtest/gtest.h>

namespace reloc::pipeline {
namespace {

TEST(LandmarkClusters, ChainsOfNeighboursAreOneClusterNamedByTheirSmallestId) {
  // 7 - 3 - 9 chained 0.2 m apart (7 and 9 are 0.4 m apart), 5 alone 1 m away, 4 on its own.
  const std::map<int, Eigen::Vector2d> landmarks = {
      {7, {0.0, 0.0}}, {3, {0.2, 0.0}}, {9, {0.4, 0.0}}, {5, {1.4, 0.0}}, {4, {-3.0, 2.0}}};
  const std::map<int, int> clusters = LandmarkClusters(landmarks, 0.3);
  EXPECT_EQ(clusters, (std::map<int, int>{{3, 3}, {4, 4}, {5, 5}, {7, 3}, {9, 3}}));
  // A radius that reaches 5 from 9 joins it too; one that reaches nothing leaves every one alone.
  EXPECT_EQ(LandmarkClusters(landmarks, 1.0).at(5), 3);
  const std::map<int, int> alone = LandmarkClusters(landmarks, 0.1);
  for (const auto& [id, cluster] : alone) EXPECT_EQ(cluster, id);
  EXPECT_TRUE(LandmarkClusters({}, 0.3).empty());
}

TEST(Oracles, EveryNameParsesToTheOraclesThatPrintIt) {
  EXPECT_EQ(OracleNames(),
            (std::vector<std::string>{
                "none", "detector", "association", "both", "closure", "closure-cluster"}));
  for (const std::string& name : OracleNames()) {
    Oracles oracles;
    ASSERT_TRUE(ParseOracles(name, &oracles)) << name;
    EXPECT_EQ(OraclesName(oracles), name);
  }
  Oracles oracles;
  ASSERT_TRUE(ParseOracles("closure-cluster", &oracles));
  EXPECT_TRUE(oracles.closure && oracles.by_cluster);
  EXPECT_FALSE(oracles.detector || oracles.association);
  EXPECT_FALSE(ParseOracles("cluster", &oracles));
}

}  // namespace
}  // namespace reloc::pipeline
