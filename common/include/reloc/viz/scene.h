#pragma once
// What a run looks like in Foxglove: the global map, each robot's true and estimated poses and
// paths, its local map as each scheme's psi places it, and each scheme's best hypothesis with the
// relocation state as text, in Foxglove's published message schemas (idl/foxglove.proto:
// foxglove.PointCloud, FrameTransform, PosesInFrame, SceneUpdate), which Foxglove draws without
// configuration. No DDS: the recorder writes these messages into its MCAP file and the
// foxglove-bridge sends them live, from the same samples.
//
// Topics (R the robot, S the scheme; every frame is "world", the global map's):
//   /world/global_map     PointCloud       the global map's landmarks
//   /robotR/true/pose     FrameTransform   world -> robotR/true (ground truth: evaluation only)
//   /robotR/true/path     PosesInFrame     the true path so far
//   /robotR/S/pose        FrameTransform   world -> robotR/S, while S has a best hypothesis
//   /robotR/S/path        PosesInFrame     S's estimated path so far (its valid viewpoints)
//   /robotR/S/local_map   PointCloud       the local map placed by S's psi
//   /robotR/S/hypothesis  SceneUpdate      S's best hypothesis: an arrow at the robot pose it
//                                          implies (green relocated, amber candidate) and a label

#include <google/protobuf/descriptor.h>
#include <google/protobuf/message.h>

#include <cstdint>
#include <deque>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "reloc/common/estimate.h"
#include "reloc/common/types.h"

namespace reloc::viz {

// One message to publish or record: its topic, its schema (a foxglove.* message type) and the
// serialized protobuf.
struct VizMessage {
  std::string topic;
  const google::protobuf::Descriptor* schema = nullptr;
  std::string bytes;
  std::int64_t stamp_ns = 0;
};

// The serialized google.protobuf.FileDescriptorSet of `type`'s file and every file it imports
// (imports first): a protobuf schema as MCAP and the Foxglove WebSocket protocol carry it.
std::string DescriptorSet(const google::protobuf::Descriptor* type);

struct SceneOptions {
  double path_spacing_m = 0.5;        // a path grows by a pose once the robot moved this far
  std::size_t path_max_poses = 2000;  // the oldest poses leave a longer path
  std::size_t local_maps_kept = 64;   // per robot: viewpoints whose estimates may still come
};

// Turns the run's samples into visualization messages; each call returns what changed.
class Scene {
 public:
  explicit Scene(SceneOptions options = {});

  std::vector<VizMessage> OnGlobalMap(const GlobalMap& map);
  std::vector<VizMessage> OnTruth(const GroundTruth& truth);
  // A whole local map (after delta decoding), kept for the estimates of its viewpoint.
  void OnLocalMap(const LocalMap& map);
  std::vector<VizMessage> OnEstimate(const Estimate& estimate, const std::string& scheme);
  // Forgets every robot (a new run).
  void Reset();

 private:
  struct Path {
    std::deque<Pose2> poses;
  };
  struct RobotState {
    std::map<std::uint64_t, LocalMap> local_maps;  // by seq, the newest local_maps_kept
    std::optional<Pose2> truth;                    // the newest true pose
    Path true_path;
    std::map<std::string, Path> estimated_paths;  // by scheme
  };
  bool Grow(Path& path, const Pose2& pose) const;

  SceneOptions options_;
  std::map<std::uint32_t, RobotState> robots_;
};

}  // namespace reloc::viz
