#include "reloc/app/cli.h"

#include <exception>
#include <iostream>

#include "reloc/app/project_files.h"
#include "reloc/common/config_error.h"
#include "reloc/common/scenario.h"

namespace reloc {

int ParseCommandLine(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return kConfigErrorExit;
  }
  return -1;
}

int RunMain(const std::string& program,
            CLI::App& app,
            int argc,
            char** argv,
            const std::function<int()>& body) {
  if (const int status = ParseCommandLine(app, argc, argv); status >= 0) return status;
  try {
    return body();
  } catch (const ConfigError& e) {
    std::cerr << program << ": " << e.what() << "\n";
    return kConfigErrorExit;
  } catch (const std::exception& e) {
    std::cerr << program << ": " << e.what() << "\n";
    return kRuntimeFailureExit;
  }
}

void AddSetOption(CLI::App& app, std::vector<std::string>& settings) {
  app.add_option("--set",
                 settings,
                 "Override a scenario field, FIELD=VALUE with FIELD a dotted path (e.g. "
                 "relocator.index=TRIANGLE_HASH); repeatable")
      ->take_all()
      ->allow_extra_args(false);
}

std::string ScenarioOptions::File() const { return path.empty() ? DefaultScenarioPath() : path; }

config::Scenario ScenarioOptions::Read() const {
  config::Scenario scenario = ReadScenarioFile(File());
  ApplySettings(&scenario, settings);
  return scenario;
}

config::Scenario ScenarioOptions::Load() const { return LoadScenario(File(), settings); }

std::string ScenarioOptions::CheckedName() const {
  return File() + " (with command-line overrides)";
}

void AddScenarioOptions(CLI::App& app, ScenarioOptions& options, const std::string& what) {
  app.add_option(
      "--scenario", options.path, "Scenario file" + what + " (default: scenarios/paper.textproto)");
  AddSetOption(app, options.settings);
}

}  // namespace reloc
