#pragma once
// The real data, for the tests that read it: UTIAS MR.CLAM Dataset 6 as the robot 1 scenario
// finds it. It is not in the repository; a test of this fixture is skipped without it.
#include <gtest/gtest.h>

#include <string>

#include "reloc/common/config_error.h"
#include "reloc/common/scenario.h"
#include "reloc/dataset/dataset_source.h"

namespace reloc::dataset {

class MrclamDataset6 : public ::testing::Test {
 protected:
  void SetUp() override {
    scenario = LoadScenario(std::string(RELOC_SOURCE_DIR) + "/scenarios/mrclam6-robot1.textproto");
    try {
      dir = ResolveDatasetDirectory(scenario);
    } catch (const ConfigError& e) {
      GTEST_SKIP() << e.what();
    }
  }
  config::Scenario scenario;
  std::string dir;
};

}  // namespace reloc::dataset
