// dataset-player: publishes a recorded dataset (UTIAS MR.CLAM) on the sensor topics, in place of
// the sensor-simulator: the same topics, lockstep protocol, run info and --resume.
#include <iostream>
#include <optional>

#include "reloc/app/logging.h"
#include "reloc/common/config_error.h"
#include "reloc/common/scenario.h"
#include "reloc/dataset/dataset_source.h"
#include "reloc/dataset/odometry_model.h"
#include "reloc/dataset/sensor_model.h"
#include "reloc/node/shutdown.h"
#include "reloc/node/source_node.h"

int main(int argc, char** argv) {
  reloc::InstallShutdownHandler();
  CLI::App app{"dataset-player: a recorded dataset (MR.CLAM) on the pipeline's sensor topics"};
  reloc::SourceCli cli;
  std::string dataset_dir;
  std::optional<unsigned> robot;
  bool describe = false;
  bool sensor_model = false;
  bool odometry_model = false;
  double odometry_window_s = 10.0;
  std::string map_csv;
  reloc::AddSourceOptions(app, cli);
  app.add_flag("--describe", describe, "Print what the dataset plays as JSON and exit");
  app.add_flag("--sensor-model",
               sensor_model,
               "Measure the sensor against the motion capture (noise, field of view, detection "
               "probability per metre of range) over the scenario's robots (or --robots), print "
               "it as JSON with the scenario's laser section, and exit");
  CLI::Option* odometry_flag =
      app.add_flag("--odometry-model",
                   odometry_model,
                   "Measure the odometry against the motion capture (the noise model the player "
                   "reports, fitted over windows of --odometry-window-s; the turn-rate and forward "
                   "scales) over the scenario's robots (or --robots), print it as JSON with the "
                   "scenario's odometry section, and exit");
  app.add_option("--odometry-window-s",
                 odometry_window_s,
                 "With --odometry-model: the horizon the model is fitted over, in seconds")
      ->needs(odometry_flag);
  app.add_option("--map-csv",
                 map_csv,
                 "With --describe: write the global map as CSV (x_m,y_m,changed), for pictures");
  app.add_option(
      "--dataset-dir", dataset_dir, "The dataset's folder (overrides dataset.directory)");
  app.add_option("--robot", robot, "Override dataset.robot (MR.CLAM: 1 to 5)");
  std::vector<std::uint32_t> robots;
  app.add_option("--robots",
                 robots,
                 "A fleet: play these robots together in one run (overrides dataset.robots; "
                 "comma-separated)")
      ->delimiter(',');
  return reloc::RunMain("dataset-player", app, argc, argv, [&] {
    reloc::SetupCommon("dataset-player", cli.node.common);
    reloc::ApplySourceOptions(cli, !describe && !sensor_model && !odometry_model);
    if (!cli.node.scenario.has_dataset()) {
      throw reloc::ConfigError(
          "the scenario has no dataset section (the sensor-simulator plays "
          "simulated scenarios)");
    }
    if (robot) {
      cli.node.scenario.mutable_dataset()->set_robot(*robot);
      reloc::CheckScenario(cli.node.scenario, "--robot");
    }
    if (!robots.empty()) {
      auto* d = cli.node.scenario.mutable_dataset();
      d->clear_robots();
      for (const auto r : robots) d->add_robots(r);
      reloc::CheckScenario(cli.node.scenario, "--robots");
    }
    const std::string dir = reloc::dataset::ResolveDatasetDirectory(cli.node.scenario, dataset_dir);
    if (sensor_model || odometry_model) {
      const auto& d = cli.node.scenario.dataset();
      std::vector<reloc::dataset::MrclamRobotData> data;
      if (d.robots_size() == 0)
        data.push_back(reloc::dataset::ReadMrclam(dir, static_cast<int>(d.robot())));
      for (const auto r : d.robots())
        data.push_back(reloc::dataset::ReadMrclam(dir, static_cast<int>(r)));
      if (sensor_model) {
        reloc::dataset::PrintSensorModel(
            reloc::dataset::FitSensorModel(data, d.frame_tolerance_s()), std::cout);
      }
      if (odometry_model) {
        reloc::dataset::PrintOdometryModel(
            reloc::dataset::FitOdometryModel(data, d.frame_tolerance_s(), odometry_window_s),
            std::cout);
      }
      return 0;
    }
    if (describe) {
      return reloc::dataset::PrintDescription(cli.node.scenario, dir, std::cout, map_csv);
    }
    cli.node.participant_name = "dataset-player";
    // Read and cut once (the files are checked here, before any DDS): a resume makes the same
    // viewpoints under the run id it takes over. A fleet: every robot's data, over one map.
    const std::vector<reloc::dataset::DatasetSource> played =
        reloc::dataset::ReadFleet(cli.node.scenario, dir);
    return reloc::RunSourceNode(cli.node, [&](std::uint64_t run_id) {
      reloc::Fleet fleet;
      for (const auto& one : played) {
        auto source = std::make_unique<reloc::dataset::DatasetSource>(one);
        source->set_run_id(run_id);
        fleet.push_back(std::move(source));
      }
      return fleet;
    });
  });
}
