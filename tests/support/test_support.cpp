#include "reloc/testing/test_support.h"

#include "reloc/common/scenario.h"

namespace reloc::testing {

std::string SourcePath(const std::string& relative) {
  return std::string(RELOC_SOURCE_DIR) + "/" + relative;
}

config::Scenario PaperScenario() { return LoadScenario(SourcePath("scenarios/paper.textproto")); }

config::Scenario SmallScenario() {
  config::Scenario s = PaperScenario();
  s.set_name("small");
  auto* bounds = s.mutable_world()->mutable_bounds();
  bounds->set_min_x_m(-50);
  bounds->set_max_x_m(50);
  bounds->set_min_y_m(-30);
  bounds->set_max_y_m(30);
  s.mutable_world()->set_landmark_count(2000);
  s.mutable_mapped_area()->set_min_x_m(-50);
  s.mutable_mapped_area()->set_max_x_m(50);
  s.mutable_mapped_area()->set_min_y_m(-10);
  s.mutable_mapped_area()->set_max_y_m(10);
  s.mutable_path()->mutable_start()->set_y_m(-20);
  s.mutable_path()->mutable_goal()->set_y_m(20);
  s.mutable_moving_objects()->set_count(100);
  CheckScenario(s, "SmallScenario");
  return s;
}

}  // namespace reloc::testing
