// Fuzz target: the scenario text parser and validator (common/src/scenario.cpp). Any text must
// either parse or fail with a ConfigError, and a parsed scenario must validate without crashing;
// a valid one must give a path length and a viewpoint count. Each line of the input is also tried
// as a --set FIELD=VALUE on an empty scenario (ApplySetting): applied or a ConfigError. The same
// text is also read as a pipeline description (common/src/pipeline_plan.cpp): parsed or a
// ConfigError; a valid one is planned, and its first line tried as --instances and --without.
#include <algorithm>
#include <cstdint>
#include <string>

#include "reloc/common/pipeline_plan.h"
#include "reloc/common/scenario.h"
#include "reloc/common/text_proto.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const auto scenario = reloc::ParseScenarioText(text, "fuzz");
    if (reloc::ValidateScenario(scenario).empty()) {
      (void)reloc::PathLength(scenario.path());
      (void)reloc::ViewpointCount(scenario.path());
    }
  } catch (const reloc::ConfigError&) {
  }
  reloc::config::Scenario settings;
  std::size_t begin = 0;
  while (begin <= text.size()) {
    const std::size_t end = std::min(text.find('\n', begin), text.size());
    try {
      reloc::ApplySetting(&settings, text.substr(begin, end - begin));
    } catch (const reloc::ConfigError&) {
    }
    begin = end + 1;
  }
  (void)reloc::ValidateScenario(settings);
  try {
    reloc::config::Pipeline pipeline;
    reloc::ParseTextProto(text, "fuzz", "pipeline", &pipeline);
    if (reloc::ValidatePipeline(pipeline).empty()) {
      (void)reloc::PlanPipeline(pipeline, reloc::config::Scenario(), {"s", {"seed=2"}, "o"});
      const std::string first = text.substr(0, text.find('\n'));
      try {
        reloc::SetInstances(&pipeline, first);
      } catch (const reloc::ConfigError&) {
      }
      try {
        reloc::SetReplicas(&pipeline, first);
      } catch (const reloc::ConfigError&) {
      }
      try {
        reloc::RemoveStage(&pipeline, first);
      } catch (const reloc::ConfigError&) {
      }
      (void)reloc::PlanPipeline(pipeline, reloc::config::Scenario(), {"", {}, "o"});
    }
  } catch (const reloc::ConfigError&) {
  }
  return 0;
}
