#pragma once
// What every executable's command line shares, DDS or not: parsing, the exit-code convention,
// the main's error handling, and the scenario options (--scenario, --set).

#include <CLI/CLI.hpp>
#include <functional>
#include <string>
#include <vector>

#include "scenario.pb.h"

namespace reloc {

// The exit codes of every executable:
//   0  success (and --help);
//   2  bad input: a usage error, a malformed scenario or data file, a missing profile or map, an
//      output path that cannot be written: what the user has to change first (ConfigError);
//   1  runtime failure: the run itself went wrong (a DDS entity that cannot be created, a stage
//      that lost its peers).
inline constexpr int kConfigErrorExit = 2;
inline constexpr int kRuntimeFailureExit = 1;

// Parses the command line. Returns -1 to go on; otherwise the exit status to return at once:
// 0 after --help, kConfigErrorExit after a usage error (message on stderr).
int ParseCommandLine(CLI::App& app, int argc, char** argv);

// The main of every executable: parses the command line, then runs `body` and returns its status.
// A ConfigError escaping it prints "PROGRAM: message" on stderr and returns kConfigErrorExit; any
// other exception the same with kRuntimeFailureExit.
int RunMain(const std::string& program,
            CLI::App& app,
            int argc,
            char** argv,
            const std::function<int()>& body);

// --set FIELD=VALUE, repeatable: overrides of the scenario's fields after the file is read, in
// order (ApplySetting, reloc/common/scenario.h); a stage's own flags apply after them.
void AddSetOption(CLI::App& app, std::vector<std::string>& settings);

// --scenario FILE and --set, as every tool that reads a scenario takes them.
struct ScenarioOptions {
  std::string path;                   // empty: DefaultScenarioPath()
  std::vector<std::string> settings;  // --set FIELD=VALUE, in order

  // The file to read: path, else the default scenario.
  std::string File() const;
  // The file with the settings applied, not yet checked (a tool's own flags come next; then
  // CheckScenario with CheckedName()).
  config::Scenario Read() const;
  // Read() and checked. Throws ConfigError.
  config::Scenario Load() const;
  // How errors name the scenario once command-line overrides are applied.
  std::string CheckedName() const;
};

// Adds --scenario (described as "Scenario file" + `what`) and --set.
void AddScenarioOptions(CLI::App& app, ScenarioOptions& options, const std::string& what = "");

}  // namespace reloc
