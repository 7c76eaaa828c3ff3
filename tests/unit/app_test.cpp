// The command line every executable shares (reloc/app/cli.h): RunMain's exit codes and the
// scenario options.
#include <gtest/gtest.h>

#include <stdexcept>
#include <vector>

#include "reloc/app/cli.h"
#include "reloc/common/config_error.h"
#include "reloc/testing/test_support.h"

namespace reloc {
namespace {

int RunWith(std::vector<std::string> args, const std::function<int()>& body) {
  CLI::App app{"test"};
  int value = 0;
  app.add_option("--value", value);
  std::vector<char*> argv{const_cast<char*>("test")};
  for (auto& a : args) argv.push_back(a.data());
  return RunMain("test", app, static_cast<int>(argv.size()), argv.data(), body);
}

TEST(RunMain, ExitCodesFollowTheConvention) {
  EXPECT_EQ(RunWith({}, [] { return 0; }), 0);
  EXPECT_EQ(RunWith({}, [] { return 7; }), 7);  // the body's own status
  EXPECT_EQ(RunWith({"--help"}, [] { return 9; }), 0);
  EXPECT_EQ(RunWith({"--nonesuch"}, [] { return 0; }), kConfigErrorExit);
  EXPECT_EQ(RunWith({"--value", "x"}, [] { return 0; }), kConfigErrorExit);
  EXPECT_EQ(RunWith({}, []() -> int { throw ConfigError("bad scenario"); }), kConfigErrorExit);
  EXPECT_EQ(RunWith({}, []() -> int { throw std::runtime_error("lost peers"); }),
            kRuntimeFailureExit);
}

TEST(ScenarioOptions, SettingsApplyAfterTheFileAndTheDefaultFileIsThePapers) {
  ScenarioOptions options;
  options.path = reloc::testing::SourcePath("scenarios/paper.textproto");
  options.settings = {"seed=42", "relocator.pairs_per_viewpoint=77"};
  const auto scenario = options.Load();
  EXPECT_EQ(scenario.seed(), 42u);
  EXPECT_EQ(scenario.relocator().pairs_per_viewpoint(), 77u);
  options.settings = {"relocator.pairs_per_viewpoint=0"};  // out of range: Read takes it, Load not
  EXPECT_EQ(options.Read().relocator().pairs_per_viewpoint(), 0u);
  EXPECT_THROW(options.Load(), ConfigError);
  EXPECT_NE(ScenarioOptions().File().find("scenarios/paper.textproto"), std::string::npos);
}

}  // namespace
}  // namespace reloc
