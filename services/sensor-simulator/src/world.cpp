#include "reloc/simulator/world.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "reloc/common/rng.h"

namespace reloc::sim {
namespace {

Eigen::Vector2d UniformIn(const Box2& box, RandomStream& rng) {
  std::uniform_real_distribution<double> ux(box.min_x_m, box.max_x_m);
  std::uniform_real_distribution<double> uy(box.min_y_m, box.max_y_m);
  const double x = ux(rng);
  return Eigen::Vector2d(x, uy(rng));
}

}  // namespace

Box2 ToBox2(const config::Box& box) {
  return Box2{box.min_x_m(), box.min_y_m(), box.max_x_m(), box.max_y_m()};
}

World MakeWorld(const config::Scenario& scenario) {
  World world;
  world.bounds = ToBox2(scenario.world().bounds());
  world.global_map.mapped_area = ToBox2(scenario.mapped_area());
  const std::uint32_t n = scenario.world().landmark_count();
  world.original_count = n;
  world.changed_count =
      static_cast<std::uint32_t>(std::lround(scenario.change().ratio() * static_cast<double>(n)));

  RandomStream landmark_rng = MakeRandomStream(scenario.seed(), "sensor-simulator/landmarks");
  std::vector<Eigen::Vector2d> original(n);
  for (auto& p : original) p = UniformIn(world.bounds, landmark_rng);

  // Which landmarks change: a uniform subset of exactly changed_count (partial Fisher-Yates).
  RandomStream change_rng = MakeRandomStream(scenario.seed(), "sensor-simulator/change");
  std::vector<bool> changed(n, false);
  const auto kind = scenario.change().kind();
  if (kind != config::Change::ADDED) {
    std::vector<std::uint32_t> ids(n);
    std::iota(ids.begin(), ids.end(), 0u);
    for (std::uint32_t i = 0; i < world.changed_count; ++i) {
      std::uniform_int_distribution<std::uint32_t> pick(i, n - 1);
      std::swap(ids[i], ids[pick(change_rng)]);
      changed[ids[i]] = true;
    }
  }

  std::vector<std::int32_t> map_index(n, -1);
  for (std::uint32_t id = 0; id < n; ++id) {
    if (!world.global_map.mapped_area.Contains(original[id])) continue;
    if (!changed[id]) map_index[id] = static_cast<std::int32_t>(world.global_map.landmarks.size());
    world.global_map.landmarks.push_back(original[id]);
  }

  world.landmarks.reserve(n + (kind == config::Change::ADDED ? world.changed_count : 0));
  for (std::uint32_t id = 0; id < n; ++id) {
    if (changed[id] && kind == config::Change::REMOVED) continue;
    WorldLandmark landmark;
    landmark.id = static_cast<std::int32_t>(id);
    landmark.changed = changed[id];
    landmark.map_index = map_index[id];
    landmark.position_m = changed[id] ? UniformIn(world.bounds, change_rng) : original[id];
    world.landmarks.push_back(landmark);
  }
  if (kind == config::Change::ADDED) {
    for (std::uint32_t i = 0; i < world.changed_count; ++i) {
      WorldLandmark landmark;
      landmark.id = static_cast<std::int32_t>(n + i);
      landmark.changed = true;
      landmark.position_m = UniformIn(world.bounds, change_rng);
      world.landmarks.push_back(landmark);
    }
  }
  return world;
}

}  // namespace reloc::sim
