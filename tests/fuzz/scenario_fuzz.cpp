// Fuzz target: the scenario text parser and validator (common/src/scenario.cpp). Any text must
// either parse or fail with a ConfigError, and a parsed scenario must validate without crashing;
// a valid one must give a path length and a viewpoint count. Each line of the input is also tried
// as a --set FIELD=VALUE on an empty scenario (ApplySetting): applied or a ConfigError.
#include <algorithm>
#include <cstdint>
#include <string>

#include "reloc/common/scenario.h"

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
  return 0;
}
