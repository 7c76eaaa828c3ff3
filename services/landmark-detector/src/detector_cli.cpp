#include "reloc/detector/detector_cli.h"

#include "reloc/common/scenario.h"

namespace reloc::detector {

void AddDetectorOptions(CLI::App& app, DetectorCli& cli) {
  AddScenarioOptions(app, cli.scenario, " for the detector and laser sections");
  app.add_option(
      "--speed-threshold", cli.speed_threshold_mps, "Override detector.speed_threshold_mps (m/s)");
  app.add_option(
      "--gating-distance", cli.gating_distance_m, "Override detector.gating_distance_m (m)");
  app.add_option(
      "--track-lifetime", cli.track_lifetime, "Override detector.track_lifetime_viewpoints");
  app.add_option("--min-sightings",
                 cli.min_sightings,
                 "Override detector.min_sightings (1: pass first sightings, 2: hold them)");
  AddStageOptions(app, cli.node.stage);
  AddCommonOptions(app, cli.node.common);
}

void ApplyDetectorOptions(DetectorCli& cli) {
  config::Scenario scenario = cli.scenario.Read();
  auto* detector = scenario.mutable_detector();
  if (cli.speed_threshold_mps) detector->set_speed_threshold_mps(*cli.speed_threshold_mps);
  if (cli.gating_distance_m) detector->set_gating_distance_m(*cli.gating_distance_m);
  if (cli.track_lifetime) detector->set_track_lifetime_viewpoints(*cli.track_lifetime);
  if (cli.min_sightings) detector->set_min_sightings(*cli.min_sightings);
  CheckScenario(scenario, cli.scenario.CheckedName());
  cli.node.scenario = std::move(scenario);
}

}  // namespace reloc::detector
