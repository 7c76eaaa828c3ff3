#include "reloc/simulator/describe.h"

#include "reloc/common/scenario.h"
#include "reloc/simulator/world.h"

namespace reloc::sim {

int PrintDescription(const config::Scenario& scenario, std::ostream& out) {
  const World world = MakeWorld(scenario);
  out << "{\"scenario\": \"" << scenario.name() << "\", \"seed\": " << scenario.seed()
      << ", \"change_ratio\": " << scenario.change().ratio()
      << ", \"landmarks\": " << world.landmarks.size() << ", \"changed\": " << world.changed_count
      << ", \"global_map_landmarks\": " << world.global_map.landmarks.size()
      << ", \"moving_objects\": " << scenario.moving_objects().count()
      << ", \"viewpoints\": " << ViewpointCount(scenario.path())
      << ", \"path_length_m\": " << PathLength(scenario.path()) << "}\n";
  return 0;
}

}  // namespace reloc::sim
