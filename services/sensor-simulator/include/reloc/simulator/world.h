#pragma once
// The simulated world of one scenario: landmarks before and after the change, and the global map
// made before the change (DESIGN.md, "The paper's experiment").
//
// Landmark ids 0..N-1 are the original landmarks, drawn uniformly in the world bounds. Exactly
// round(ratio * N) of them change: MOVED ones get a new uniform position, REMOVED ones leave the
// world, and for ADDED, round(ratio * N) new landmarks (ids N..) appear. The global map is every
// original landmark inside the mapped area at its original position.

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "reloc/common/types.h"
#include "scenario.pb.h"

namespace reloc::sim {

struct WorldLandmark {
  Eigen::Vector2d position_m;
  std::int32_t id = -1;
  std::int32_t map_index = -1;  // index in the global map if unchanged and mapped, else -1
  bool changed = false;
};

struct World {
  Box2 bounds;
  std::vector<WorldLandmark> landmarks;  // what the laser sees now
  GlobalMap global_map;                  // what the robot was given
  std::uint32_t original_count = 0;
  std::uint32_t changed_count = 0;
};

// Deterministic in (scenario.seed(), the world's parameters).
World MakeWorld(const config::Scenario& scenario);

Box2 ToBox2(const config::Box& box);

}  // namespace reloc::sim
