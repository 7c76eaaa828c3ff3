#include "reloc/common/scenario.h"
#include "reloc/node/sample_limits.h"
#include "reloc/node/source_node.h"

namespace reloc {

void AddSourceOptions(CLI::App& app, SourceCli& cli) {
  AddScenarioOptions(app, cli.scenario);
  app.add_option("--change-ratio", cli.change_ratio, "Override change.ratio, in [0, 1)");
  app.add_option("--seed", cli.seed, "Override the scenario seed");
  app.add_option("--mode", cli.mode, "Override timing.mode")
      ->check(CLI::IsMember({"lockstep", "realtime", "free"}));
  app.add_option("--rate", cli.rate_hz, "Override timing.rate_hz (realtime mode), in Hz");
  app.add_option("--expect",
                 cli.expect,
                 "Lockstep consumer to wait for (repeatable, or comma-separated); replaces "
                 "timing.lockstep_consumers. Realtime/free: consumers whose ready the source "
                 "waits for before its first viewpoint")
      ->delimiter(',');
  app.add_option("--wait-readers",
                 cli.node.wait_readers,
                 "Realtime/free: first wait for this many matched readers of odometry and scan")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--wait-truth-readers",
                 cli.node.wait_truth_readers,
                 "Realtime/free: first wait for this many matched readers of ground_truth")
      ->check(CLI::NonNegativeNumber);
  app.add_flag("--resume",
               cli.node.resume,
               "Lockstep: continue the run the consumers are on (their acknowledgements), after "
               "the last viewpoint they finished; same scenario and seed as that run");
  app.add_option("--resume-wait-s",
                 cli.node.resume_wait_s,
                 "With --resume: how long to listen for the consumers' acknowledgements")
      ->check(CLI::Range(0.1, 60.0))
      ->capture_default_str();
  app.add_option("--map-part-landmarks",
                 cli.node.map_part_landmarks,
                 "Landmarks per part of the global map on the wire")
      ->check(CLI::Range(std::size_t{1}, dds::kMaxPartLandmarks))
      ->capture_default_str();
  AddCommonOptions(app, cli.node.common);
}

void ApplySourceOptions(SourceCli& cli, bool needs_consumers) {
  config::Scenario scenario = cli.scenario.Read();
  if (cli.change_ratio) scenario.mutable_change()->set_ratio(*cli.change_ratio);
  if (cli.seed) scenario.set_seed(*cli.seed);
  if (cli.rate_hz) scenario.mutable_timing()->set_rate_hz(*cli.rate_hz);
  if (cli.mode) {
    config::Timing::Mode mode = config::Timing::LOCKSTEP;
    if (*cli.mode == "realtime") mode = config::Timing::REALTIME;
    if (*cli.mode == "free") mode = config::Timing::FREE;
    scenario.mutable_timing()->set_mode(mode);
  }
  if (!cli.expect.empty()) {
    scenario.mutable_timing()->clear_lockstep_consumers();
    for (const auto& name : cli.expect) scenario.mutable_timing()->add_lockstep_consumers(name);
  }
  CheckScenario(scenario, cli.scenario.CheckedName());
  if (needs_consumers && scenario.timing().mode() == config::Timing::LOCKSTEP &&
      scenario.timing().lockstep_consumers_size() == 0) {
    throw ConfigError(
        "lockstep mode needs the consumers to wait for: pass --expect NAME (repeatable) or set "
        "timing.lockstep_consumers in " +
        cli.scenario.File());
  }
  cli.node.scenario = std::move(scenario);
  cli.node.lockstep_consumers.assign(cli.node.scenario.timing().lockstep_consumers().begin(),
                                     cli.node.scenario.timing().lockstep_consumers().end());
}

}  // namespace reloc
