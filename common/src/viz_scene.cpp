#include <google/protobuf/descriptor.pb.h>

#include <cmath>
#include <cstring>
#include <set>
#include <sstream>

#include "foxglove.pb.h"
#include "reloc/viz/scene.h"

namespace reloc::viz {
namespace {

constexpr const char* kWorld = "world";

void SetStamp(std::int64_t stamp_ns, google::protobuf::Timestamp* t) {
  const std::int64_t ns = std::max<std::int64_t>(stamp_ns, 0);
  t->set_seconds(ns / 1'000'000'000);
  t->set_nanos(static_cast<std::int32_t>(ns % 1'000'000'000));
}

// A planar pose in 3-D: z = 0, the heading a rotation about z.
void SetPose(const Pose2& p, foxglove::Pose* out) {
  out->mutable_position()->set_x(p.x());
  out->mutable_position()->set_y(p.y());
  out->mutable_position()->set_z(0.0);
  out->mutable_orientation()->set_z(std::sin(p.theta() / 2.0));
  out->mutable_orientation()->set_w(std::cos(p.theta() / 2.0));
}

void SetColor(double r, double g, double b, double a, foxglove::Color* c) {
  c->set_r(r);
  c->set_g(g);
  c->set_b(b);
  c->set_a(a);
}

template <class Message>
VizMessage Pack(std::string topic, std::int64_t stamp_ns, const Message& m) {
  return {std::move(topic), Message::descriptor(), m.SerializeAsString(), stamp_ns};
}

// Points (x, y, z = 0 as float32) in the world frame.
foxglove::PointCloud Cloud(std::int64_t stamp_ns, const std::vector<Eigen::Vector2d>& points) {
  foxglove::PointCloud cloud;
  SetStamp(stamp_ns, cloud.mutable_timestamp());
  cloud.set_frame_id(kWorld);
  cloud.mutable_pose()->mutable_orientation()->set_w(1.0);
  cloud.set_point_stride(12);
  const char* names[] = {"x", "y", "z"};
  for (std::uint32_t i = 0; i < 3; ++i) {
    auto* f = cloud.add_fields();
    f->set_name(names[i]);
    f->set_offset(4 * i);
    f->set_type(foxglove::PackedElementField::FLOAT32);
  }
  std::string data(points.size() * 12, '\0');
  for (std::size_t i = 0; i < points.size(); ++i) {
    const float xyz[3] = {
        static_cast<float>(points[i].x()), static_cast<float>(points[i].y()), 0.f};
    std::memcpy(&data[i * 12], xyz, sizeof(xyz));
  }
  cloud.set_data(std::move(data));
  return cloud;
}

foxglove::FrameTransform Transform(std::int64_t stamp_ns,
                                   const std::string& child,
                                   const Pose2& p) {
  foxglove::FrameTransform t;
  SetStamp(stamp_ns, t.mutable_timestamp());
  t.set_parent_frame_id(kWorld);
  t.set_child_frame_id(child);
  t.mutable_translation()->set_x(p.x());
  t.mutable_translation()->set_y(p.y());
  t.mutable_rotation()->set_z(std::sin(p.theta() / 2.0));
  t.mutable_rotation()->set_w(std::cos(p.theta() / 2.0));
  return t;
}

template <class Poses>
foxglove::PosesInFrame PathMessage(std::int64_t stamp_ns, const Poses& poses) {
  foxglove::PosesInFrame path;
  SetStamp(stamp_ns, path.mutable_timestamp());
  path.set_frame_id(kWorld);
  for (const auto& p : poses) SetPose(p, path.add_poses());
  return path;
}

std::string RobotTopic(std::uint32_t robot, const std::string& who, const char* what) {
  return "/robot" + std::to_string(robot) + "/" + who + "/" + what;
}

void Collect(const google::protobuf::FileDescriptor* file,
             std::set<std::string>* done,
             google::protobuf::FileDescriptorSet* set) {
  if (!done->insert(file->name()).second) return;
  for (int i = 0; i < file->dependency_count(); ++i) Collect(file->dependency(i), done, set);
  file->CopyTo(set->add_file());
}

}  // namespace

std::string DescriptorSet(const google::protobuf::Descriptor* type) {
  google::protobuf::FileDescriptorSet set;
  std::set<std::string> done;
  Collect(type->file(), &done, &set);
  return set.SerializeAsString();
}

Scene::Scene(SceneOptions options) : options_(options) {}

void Scene::Reset() { robots_.clear(); }

bool Scene::Grow(Path& path, const Pose2& pose) const {
  if (!path.poses.empty() &&
      (path.poses.back().translation() - pose.translation()).norm() < options_.path_spacing_m) {
    return false;
  }
  path.poses.push_back(pose);
  while (path.poses.size() > options_.path_max_poses) path.poses.pop_front();
  return true;
}

std::vector<VizMessage> Scene::OnGlobalMap(const GlobalMap& map) {
  return {Pack("/world/global_map", map.stamp.stamp_ns, Cloud(map.stamp.stamp_ns, map.landmarks))};
}

std::vector<VizMessage> Scene::OnTruth(const GroundTruth& truth) {
  const auto robot = truth.stamp.robot;
  const auto stamp = truth.stamp.stamp_ns;
  auto& state = robots_[robot];
  state.truth = truth.robot_in_world;
  std::vector<VizMessage> out;
  out.push_back(Pack(RobotTopic(robot, "true", "pose"),
                     stamp,
                     Transform(stamp, "robot" + std::to_string(robot) + "/true", *state.truth)));
  if (Grow(state.true_path, *state.truth)) {
    out.push_back(
        Pack(RobotTopic(robot, "true", "path"), stamp, PathMessage(stamp, state.true_path.poses)));
  }
  return out;
}

void Scene::OnLocalMap(const LocalMap& map) {
  auto& maps = robots_[map.stamp.robot].local_maps;
  maps[map.stamp.seq] = map;
  while (maps.size() > options_.local_maps_kept) maps.erase(maps.begin());
}

std::vector<VizMessage> Scene::OnEstimate(const Estimate& e, const std::string& scheme) {
  const auto robot = e.stamp.robot;
  const auto stamp = e.stamp.stamp_ns;
  auto& state = robots_[robot];
  std::vector<VizMessage> out;

  foxglove::SceneUpdate update;
  auto* entity = update.add_entities();
  SetStamp(stamp, entity->mutable_timestamp());
  entity->set_frame_id(kWorld);
  entity->set_id("robot" + std::to_string(robot) + "/" + scheme);
  auto* text = entity->add_texts();
  text->set_billboard(true);
  text->set_scale_invariant(true);
  text->set_font_size(14.0);
  SetColor(1.0, 1.0, 1.0, 1.0, text->mutable_color());
  std::ostringstream label;
  label << scheme << ": " << ToString(e.state);
  if (e.valid) {
    label << ", " << e.best_inliers << " of " << e.best_scorings << " inliers, " << e.hypotheses
          << " hypotheses";
    if (state.truth) {
      label.precision(2);
      label << std::fixed << ", "
            << (e.robot_in_global.translation() - state.truth->translation()).norm() << " m off";
    }
    auto* arrow = entity->add_arrows();
    SetPose(e.robot_in_global, arrow->mutable_pose());
    arrow->set_shaft_length(0.8);
    arrow->set_shaft_diameter(0.15);
    arrow->set_head_length(0.4);
    arrow->set_head_diameter(0.35);
    if (e.state == RelocationState::kRelocated) {
      SetColor(0.2, 0.85, 0.3, 1.0, arrow->mutable_color());
    } else {
      SetColor(1.0, 0.7, 0.1, 0.9, arrow->mutable_color());
    }
    SetPose(Pose2(e.robot_in_global.x(), e.robot_in_global.y() + 1.0, 0.0), text->mutable_pose());
  } else if (state.truth) {
    SetPose(Pose2(state.truth->x(), state.truth->y() + 1.0, 0.0), text->mutable_pose());
  }
  text->set_text(label.str());
  out.push_back(Pack(RobotTopic(robot, scheme, "hypothesis"), stamp, update));
  if (!e.valid) return out;

  out.push_back(
      Pack(RobotTopic(robot, scheme, "pose"),
           stamp,
           Transform(stamp, "robot" + std::to_string(robot) + "/" + scheme, e.robot_in_global)));
  auto& path = state.estimated_paths[scheme];
  if (Grow(path, e.robot_in_global)) {
    out.push_back(Pack(RobotTopic(robot, scheme, "path"), stamp, PathMessage(stamp, path.poses)));
  }
  const auto map = state.local_maps.find(e.stamp.seq);
  if (map != state.local_maps.end()) {
    std::vector<Eigen::Vector2d> placed;
    placed.reserve(map->second.features.size());
    for (const auto& f : map->second.features) placed.push_back(e.global_from_local * f.position_m);
    out.push_back(Pack(RobotTopic(robot, scheme, "local_map"), stamp, Cloud(stamp, placed)));
  }
  return out;
}

}  // namespace reloc::viz
