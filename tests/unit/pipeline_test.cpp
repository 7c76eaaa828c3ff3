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
            (std::vector<std::string>{"none",
                                      "detector",
                                      "association",
                                      "both",
                                      "closure",
                                      "closure-cluster",
                                      "movers-pose-free",
                                      "movers-hidden"}));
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
  ASSERT_TRUE(ParseOracles("movers-hidden", &oracles));
  EXPECT_TRUE(oracles.movers_hidden);
  EXPECT_FALSE(oracles.movers_pose_free || oracles.closure || oracles.detector);
}

TEST(MoverOwners, HidesTheLandmarksMostOfWhoseReturnsCameFromMovers) {
  // Returns 0 and 1 are of landmarks, 2 of a mover; SEIF put them on landmarks 5, 6 and 7, and
  // on the next viewpoint a mover return on 6 and a landmark return on 7 (7: one each, a tie).
  SensorViewpoint v;
  v.truth.returns.resize(3);
  v.truth.returns[0].landmark_id = 11;
  v.truth.returns[1].landmark_id = 12;
  v.truth.returns[2].object_id = 4;  // landmark_id -1: a mover
  Features features;
  features.scan_indices = {0, 1, 2};
  seif::LocalMapUpdate update;
  update.return_landmarks = {5, 6, 7};
  MoverOwners owners;
  owners.Count(v, features, update);
  features.scan_indices = {2, 0};
  update.return_landmarks = {6, 7};
  owners.Count(v, features, update);
  owners.Count(v, features, seif::LocalMapUpdate{});  // nothing associated: nothing counted
  LocalMap local;
  for (const std::uint32_t id : {5u, 6u, 7u, 8u}) {
    LocalMapFeature f;
    f.id = id;
    local.features.push_back(f);
  }
  local.observed_ids = {5, 6, 7};
  owners.Hide(&local);
  std::vector<std::uint32_t> kept;
  for (const auto& f : local.features) kept.push_back(f.id);
  EXPECT_EQ(kept, (std::vector<std::uint32_t>{5, 6, 7, 8})) << "6 and 7 are ties, 8 unseen";
  update.return_landmarks = {7, 5};
  owners.Count(v, features, update);  // 7 now two mover returns against one
  owners.Hide(&local);
  kept.clear();
  for (const auto& f : local.features) kept.push_back(f.id);
  EXPECT_EQ(kept, (std::vector<std::uint32_t>{5, 6, 8}));
  EXPECT_EQ(local.observed_ids, (std::vector<std::uint32_t>{5, 6}));
}

}  // namespace
}  // namespace reloc::pipeline
