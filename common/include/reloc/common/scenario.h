#pragma once
// Loading and validating scenario files (idl/scenario.proto, text format).
//
// A malformed file fails with file:line:column; a value out of range or inconsistent with another
// fails naming the field and the allowed range. Callers at configuration boundaries catch
// ConfigError and exit with status 2 before starting anything.

#include <cstdint>
#include <string>
#include <vector>

#include "reloc/common/config_error.h"
#include "reloc/common/types.h"
#include "scenario.pb.h"

namespace reloc {

// Parses scenario text; `source_name` prefixes error locations. Throws ConfigError.
config::Scenario ParseScenarioText(const std::string& text, const std::string& source_name);

// Reads and parses a scenario file (refusing files above 16 MiB). Throws ConfigError.
config::Scenario ReadScenarioFile(const std::string& path);

// Every problem of a parsed scenario, one message each, naming the field and the allowed range.
std::vector<std::string> ValidateScenario(const config::Scenario& scenario);

// Throws ConfigError listing every problem ValidateScenario finds.
void CheckScenario(const config::Scenario& scenario, const std::string& source_name);

// Reads, parses and validates. Throws ConfigError.
config::Scenario LoadScenario(const std::string& path);

// Path length of start -> waypoints -> goal, and the number of viewpoints along it.
double PathLength(const config::Path& path);
std::uint32_t ViewpointCount(const config::Path& path);

std::string TimingModeName(config::Timing::Mode mode);
// A source's run description: the scenario's name, seed, change ratio and timing mode, with this
// run's id and viewpoint count.
RunInfo MakeRunInfo(const config::Scenario& scenario,
                    std::uint64_t run_id,
                    std::uint32_t viewpoint_count,
                    bool finished);

}  // namespace reloc
