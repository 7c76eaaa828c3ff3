#include <google/protobuf/descriptor.pb.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "foxglove.pb.h"
#include "reloc/viz/scene.h"

namespace reloc::viz {
namespace {

template <class Message>
Message Decode(const VizMessage& m) {
  EXPECT_EQ(m.schema, Message::descriptor());
  Message out;
  EXPECT_TRUE(out.ParseFromString(m.bytes));
  return out;
}

const VizMessage* Find(const std::vector<VizMessage>& messages, const std::string& topic) {
  for (const auto& m : messages) {
    if (m.topic == topic) return &m;
  }
  return nullptr;
}

Eigen::Vector2d PointAt(const foxglove::PointCloud& cloud, std::size_t i) {
  float xyz[3];
  std::memcpy(xyz, cloud.data().data() + i * cloud.point_stride(), sizeof(xyz));
  EXPECT_EQ(xyz[2], 0.f);
  return {xyz[0], xyz[1]};
}

TEST(VizScene, TheGlobalMapIsAPointCloudInTheWorldFrame) {
  Scene scene;
  GlobalMap map;
  map.stamp.stamp_ns = 1'500'000'000;
  map.landmarks = {{1.0, 2.0}, {-3.5, 4.25}};
  const auto out = scene.OnGlobalMap(map);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].topic, "/world/global_map");
  const auto cloud = Decode<foxglove::PointCloud>(out[0]);
  EXPECT_EQ(cloud.frame_id(), "world");
  EXPECT_EQ(cloud.timestamp().seconds(), 1);
  EXPECT_EQ(cloud.timestamp().nanos(), 500'000'000);
  ASSERT_EQ(cloud.fields_size(), 3);
  EXPECT_EQ(cloud.fields(1).name(), "y");
  EXPECT_EQ(cloud.fields(1).offset(), 4u);
  EXPECT_EQ(cloud.fields(1).type(), foxglove::PackedElementField::FLOAT32);
  ASSERT_EQ(cloud.data().size(), 2u * 12u);
  EXPECT_EQ(PointAt(cloud, 1), Eigen::Vector2d(-3.5, 4.25));
}

TEST(VizScene, TheTruePoseEveryViewpointAndThePathOncePerSpacing) {
  SceneOptions options;
  options.path_spacing_m = 1.0;
  options.path_max_poses = 3;
  Scene scene(options);
  std::size_t paths = 0;
  for (int i = 0; i < 10; ++i) {
    GroundTruth t;
    t.stamp = StampedSeq{1, static_cast<std::uint64_t>(i + 1), i * 100'000'000LL, 2};
    t.robot_in_world = Pose2(0.5 * i, 0.0, M_PI / 2);
    const auto out = scene.OnTruth(t);
    const auto* pose = Find(out, "/robot2/true/pose");
    ASSERT_NE(pose, nullptr);
    const auto transform = Decode<foxglove::FrameTransform>(*pose);
    EXPECT_EQ(transform.parent_frame_id(), "world");
    EXPECT_EQ(transform.child_frame_id(), "robot2/true");
    EXPECT_DOUBLE_EQ(transform.translation().x(), 0.5 * i);
    EXPECT_NEAR(transform.rotation().z(), std::sqrt(0.5), 1e-12);
    if (const auto* path = Find(out, "/robot2/true/path")) {
      ++paths;
      EXPECT_LE(Decode<foxglove::PosesInFrame>(*path).poses_size(), 3);
    }
  }
  EXPECT_EQ(paths, 5u);  // at x = 0, 1, 2, 3, 4
}

TEST(VizScene, AnEstimatePlacesTheLocalMapByItsPsiAndLabelsTheState) {
  Scene scene;
  LocalMap map;
  map.stamp = StampedSeq{1, 7, 700'000'000, 1};
  map.features = {{1, {1.0, 0.0}, 1}, {2, {0.0, 2.0}, 3}};
  scene.OnLocalMap(map);

  Estimate waiting;
  waiting.stamp = map.stamp;
  auto out = scene.OnEstimate(waiting, "hybrid");
  ASSERT_EQ(out.size(), 1u);  // the label alone: no hypothesis to draw
  auto update = Decode<foxglove::SceneUpdate>(out[0]);
  ASSERT_EQ(update.entities_size(), 1);
  EXPECT_EQ(update.entities(0).id(), "robot1/hybrid");
  EXPECT_EQ(update.entities(0).arrows_size(), 0);
  EXPECT_EQ(update.entities(0).texts(0).text(), "hybrid: waiting-for-map");

  Estimate e = waiting;
  e.valid = true;
  e.state = RelocationState::kRelocated;
  e.global_from_local = Pose2(10.0, 20.0, M_PI / 2);
  e.robot_in_global = Pose2(10.0, 21.0, M_PI / 2);
  e.best_inliers = 12;
  e.best_scorings = 20;
  e.hypotheses = 300;
  out = scene.OnEstimate(e, "hybrid");
  update = Decode<foxglove::SceneUpdate>(*Find(out, "/robot1/hybrid/hypothesis"));
  ASSERT_EQ(update.entities(0).arrows_size(), 1);
  EXPECT_DOUBLE_EQ(update.entities(0).arrows(0).pose().position().y(), 21.0);
  EXPECT_GT(update.entities(0).arrows(0).color().g(), 0.5);  // relocated: green
  EXPECT_EQ(update.entities(0).texts(0).text(),
            "hybrid: relocated, 12 of 20 inliers, 300 hypotheses");
  const auto transform = Decode<foxglove::FrameTransform>(*Find(out, "/robot1/hybrid/pose"));
  EXPECT_EQ(transform.child_frame_id(), "robot1/hybrid");
  ASSERT_NE(Find(out, "/robot1/hybrid/path"), nullptr);
  const auto cloud = Decode<foxglove::PointCloud>(*Find(out, "/robot1/hybrid/local_map"));
  ASSERT_EQ(cloud.data().size(), 24u);
  // (1, 0) turned a quarter and moved by (10, 20).
  EXPECT_NEAR((PointAt(cloud, 0) - Eigen::Vector2d(10.0, 21.0)).norm(), 0.0, 1e-5);
  EXPECT_NEAR((PointAt(cloud, 1) - Eigen::Vector2d(8.0, 20.0)).norm(), 0.0, 1e-5);

  // With the truth known, the label says how far off the estimate is.
  GroundTruth truth;
  truth.stamp = map.stamp;
  truth.robot_in_world = Pose2(10.0, 21.5, 0.0);
  scene.OnTruth(truth);
  out = scene.OnEstimate(e, "hybrid");
  update = Decode<foxglove::SceneUpdate>(*Find(out, "/robot1/hybrid/hypothesis"));
  EXPECT_NE(update.entities(0).texts(0).text().find("0.50 m off"), std::string::npos);
}

TEST(VizScene, TheDescriptorSetHoldsTheTypesFileAndWhatItImports) {
  google::protobuf::FileDescriptorSet set;
  ASSERT_TRUE(set.ParseFromString(DescriptorSet(foxglove::PointCloud::descriptor())));
  ASSERT_GE(set.file_size(), 2);
  EXPECT_EQ(set.file(set.file_size() - 1).name(), "foxglove.proto");  // imports first
  bool timestamp = false;
  for (const auto& f : set.file())
    timestamp = timestamp || f.name() == "google/protobuf/timestamp.proto";
  EXPECT_TRUE(timestamp);
}

}  // namespace
}  // namespace reloc::viz
