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

// One command-line override of a scenario field, "FIELD=VALUE" with FIELD a dotted path of the
// scenario's fields (`relocator.index=TRIANGLE_HASH`, `path.start.y_m=-10`): VALUE in text format
// (a number, true / false, an enum name; a string with or without its quotes; for a message field
// its fields, `path.start={x_m: 0 y_m: -10}`; for a repeated field a comma-separated list, which
// replaces it). Throws ConfigError naming the setting and what is wrong (an unknown field, with
// the section's fields listed; a value of the wrong type). Not validated: call CheckScenario.
void ApplySetting(config::Scenario* scenario, const std::string& setting);
void ApplySettings(config::Scenario* scenario, const std::vector<std::string>& settings);
// Reads and parses `path`, applies `settings` in order, validates. Throws ConfigError.
config::Scenario LoadScenario(const std::string& path, const std::vector<std::string>& settings);

// Path length of start -> waypoints -> goal, and the number of viewpoints along it.
double PathLength(const config::Path& path);
std::uint32_t ViewpointCount(const config::Path& path);

std::string TimingModeName(config::Timing::Mode mode);
// The simulation's fleet (Fleet in scenario.proto): the offset between neighbouring robots'
// paths ((6, 0) m unless set), and robot `robot`'s path (robot 1's is path itself).
config::Vec2 FleetOffset(const config::Scenario& scenario);
config::Path RobotPath(const config::Scenario& scenario, std::uint32_t robot);

// A source's run description: the scenario's name, seed, change ratio and timing mode, with this
// run's id and its robots (any order; the description lists them in robot order).
RunInfo MakeRunInfo(const config::Scenario& scenario,
                    std::uint64_t run_id,
                    std::vector<RobotRun> robots,
                    bool finished);

}  // namespace reloc
