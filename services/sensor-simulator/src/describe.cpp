#include "reloc/simulator/describe.h"

#include <fstream>
#include <iostream>

#include "reloc/common/scenario.h"
#include "reloc/simulator/simulator.h"

namespace reloc::sim {

int PrintDescription(const config::Scenario& scenario,
                     std::ostream& out,
                     const std::string& map_csv) {
  // Dead reckoning over the same noise draws as the real run: how far odometry alone drifts.
  Simulator simulator(scenario, 0);
  Pose2 dead_reckoning = simulator.true_poses().front();
  std::size_t returns = 0;
  while (!simulator.done()) {
    const Viewpoint viewpoint = simulator.Next();
    dead_reckoning = dead_reckoning * viewpoint.odometry.prev_from_current;
    returns += viewpoint.scan.returns.size();
  }
  const Pose2& goal = simulator.true_poses().back();
  const World& world = simulator.world();
  out << "{\"scenario\": \"" << scenario.name() << "\", \"seed\": " << scenario.seed()
      << ", \"change_ratio\": " << scenario.change().ratio()
      << ", \"landmarks\": " << world.landmarks.size() << ", \"changed\": " << world.changed_count
      << ", \"global_map_landmarks\": " << world.global_map.landmarks.size()
      << ", \"moving_objects\": " << scenario.moving_objects().count()
      << ", \"viewpoints\": " << ViewpointCount(scenario.path())
      << ", \"path_length_m\": " << PathLength(scenario.path()) << ", \"mean_returns_per_scan\": "
      << static_cast<double>(returns) / simulator.viewpoint_count()
      << ", \"dead_reckoning_goal_error_m\": "
      << (dead_reckoning.translation() - goal.translation()).norm()
      << ", \"dead_reckoning_goal_heading_error_rad\": "
      << NormalizeAngle(dead_reckoning.theta() - goal.theta()) << ", \"mapped_area\": ["
      << world.global_map.mapped_area.min_x_m << ", " << world.global_map.mapped_area.min_y_m
      << ", " << world.global_map.mapped_area.max_x_m << ", "
      << world.global_map.mapped_area.max_y_m << "]}\n";
  if (map_csv.empty()) return 0;
  // A map landmark is unchanged iff a world landmark still stands on it (removed ones are gone).
  std::vector<bool> changed(world.global_map.landmarks.size(), true);
  for (const auto& l : world.landmarks) {
    if (l.map_index >= 0 && !l.changed) changed[l.map_index] = false;
  }
  std::ofstream csv(map_csv);
  csv << "x_m,y_m,changed\n";
  for (std::size_t i = 0; i < changed.size(); ++i) {
    csv << world.global_map.landmarks[i].x() << ',' << world.global_map.landmarks[i].y() << ','
        << (changed[i] ? 1 : 0) << '\n';
  }
  if (!csv) {
    std::cerr << "sensor-simulator: cannot write " << map_csv << "\n";
    return 1;
  }
  return 0;
}

}  // namespace reloc::sim
