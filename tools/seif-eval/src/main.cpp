// seif-eval: SEIF local-map accuracy against ground truth on a scenario, over seeds.
//   seif-eval [--scenario F] [--seeds 1,2,3] [--json]
#include <algorithm>
#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#include "reloc/app/cli.h"
#include "reloc/common/scenario.h"
#include "reloc/pipeline/oracle_option.h"
#include "seif_accuracy.h"

int main(int argc, char** argv) {
  CLI::App app{"seif-eval: SEIF local-map accuracy against ground truth, in-process"};
  reloc::ScenarioOptions scenario;
  std::vector<std::uint64_t> seeds{1, 2, 3};
  bool json = false;
  reloc::AddScenarioOptions(app, scenario);
  app.add_option("--seeds", seeds, "Seeds")->delimiter(',');
  app.add_flag("--json", json, "One JSON object per seed");
  bool batch = false;
  app.add_flag("--batch",
               batch,
               "Also solve the batch least-squares reference (full SLAM, same data and "
               "association): what a filter could at best reach");
  reloc::pipeline::Oracles oracles;
  reloc::pipeline::AddOracleOption(app, &oracles);
  double until_s = 0.0;
  app.add_option("--until-s",
                 until_s,
                 "Stop the run this many seconds after its start and judge the map there (what "
                 "the relocator has by then); default: the whole run")
      ->check(CLI::NonNegativeNumber);
  std::string trace_path;
  app.add_option("--trace",
                 trace_path,
                 "Write FILE.csv: every return that reached SEIF, its landmark and the true "
                 "landmark that created it, SEIF's robot pose and the true one (in the start's "
                 "frame); with several seeds, one file per seed (FILE-SEED.csv)");
  return reloc::RunMain("seif-eval", app, argc, argv, [&] {
    if (oracles.movers_hidden) {
      std::cerr << "seif-eval: --oracle movers-hidden changes only what the relocator is given "
                   "(SEIF is unchanged): use reloc-eval\n";
      return reloc::kConfigErrorExit;
    }
    const reloc::config::Scenario base = scenario.Load();
    if (!json) {
      std::printf("%5s %9s %10s %9s %10s %9s %9s %10s %9s %10s %9s %10s %9s %8s %8s %9s\n",
                  "seed",
                  "assoc",
                  "wrong_%",
                  "map",
                  "spurious",
                  "copies",
                  "rms_m",
                  "dr_rms_m",
                  "shape_m",
                  "al_goal_m",
                  "goal_m",
                  "dr_goal_m",
                  "med_us",
                  "pub_mov",
                  "pub_copy",
                  "pub_shape");
      if (batch) {
        // The batch reference's columns: with the SEIF's association, and with the true one.
        std::printf(
            "%5s %9s %10s %9s %10s\n", "", "batch_rms", "batch_goal", "true_rms", "true_goal");
      }
    }
    for (const auto seed : seeds) {
      reloc::config::Scenario s = base;
      s.set_seed(seed);
      std::FILE* trace = nullptr;
      if (!trace_path.empty()) {
        const std::string file = seeds.size() == 1
                                     ? trace_path + ".csv"
                                     : trace_path + "-" + std::to_string(seed) + ".csv";
        trace = std::fopen(file.c_str(), "w");
        if (trace == nullptr) {
          std::cerr << "seif-eval: cannot write " << file << "\n";
          return reloc::kConfigErrorExit;
        }
        std::fprintf(trace,
                     "seq,t_s,return,range_m,bearing_rad,true_landmark,true_object,landmark,"
                     "landmark_creator,created,landmark_x_m,landmark_y_m,robot_x_m,robot_y_m,"
                     "robot_theta_rad,true_x_m,true_y_m,true_theta_rad,heading_error_rad\n");
      }
      const reloc::eval::SeifAccuracy r =
          reloc::eval::MeasureSeif(s, batch, oracles, until_s, trace);
      if (trace != nullptr) std::fclose(trace);
      const double wrong =
          100.0 * r.wrong_associations / std::max<std::uint64_t>(r.associations, 1);
      if (json) {
        std::printf(
            "{\"seed\": %llu, \"associations\": %llu, \"wrong_associations\": %llu, "
            "\"association_error\": %.6f, \"association_error_cluster\": %.6f, \"map_size\": %zu, "
            "\"spurious_landmarks\": %llu, \"duplicate_landmarks\": %llu, "
            "\"landmark_rms_m\": %.6f, \"dead_reckoning_landmark_rms_m\": %.6f, "
            "\"shape_rms_m\": %.6f, \"aligned_goal_error_m\": %.6f, "
            "\"goal_error_m\": %.6f, \"goal_error_along_m\": %.6f, \"goal_error_lateral_m\": %.6f, "
            "\"goal_heading_error_rad\": %.6f, "
            "\"dead_reckoning_goal_error_m\": %.6f, \"median_us\": %.1f, \"max_us\": %.1f, "
            "\"robot_x_m\": %.17g, \"robot_y_m\": %.17g, \"robot_theta_rad\": %.17g, "
            "\"batch_landmark_rms_m\": %.6f, \"batch_goal_error_m\": %.6f, "
            "\"true_batch_landmark_rms_m\": %.6f, \"true_batch_goal_error_m\": %.6f, "
            "\"published_mover_share\": %.6f, \"published_copy_share\": %.6f, "
            "\"published_shape_m\": %.6f}\n",
            static_cast<unsigned long long>(seed),
            static_cast<unsigned long long>(r.associations),
            static_cast<unsigned long long>(r.wrong_associations),
            wrong / 100.0,
            static_cast<double>(r.wrong_cluster_associations) /
                static_cast<double>(std::max<std::uint64_t>(r.associations, 1)),
            r.map_size,
            static_cast<unsigned long long>(r.spurious_landmarks),
            static_cast<unsigned long long>(r.duplicate_landmarks),
            r.landmark_rms_m,
            r.dead_reckoning_landmark_rms_m,
            r.shape_rms_m,
            r.aligned_goal_error_m,
            r.goal_error_m,
            r.goal_error_along_m,
            r.goal_error_lateral_m,
            r.goal_heading_error_rad,
            r.dead_reckoning_goal_error_m,
            r.median_us,
            r.max_us,
            r.robot_in_local.x(),
            r.robot_in_local.y(),
            r.robot_in_local.theta(),
            r.batch_landmark_rms_m,
            r.batch_goal_error_m,
            r.true_batch_landmark_rms_m,
            r.true_batch_goal_error_m,
            r.published_mover_share,
            r.published_copy_share,
            r.published_shape_m);
      } else {
        std::printf(
            "%5llu %9llu %10.4f %9zu %10llu %9llu %9.4f %10.4f %9.4f %10.4f %9.4f %10.4f %9.1f "
            "%8.3f "
            "%8.3f %9.4f\n",
            static_cast<unsigned long long>(seed),
            static_cast<unsigned long long>(r.associations),
            wrong,
            r.map_size,
            static_cast<unsigned long long>(r.spurious_landmarks),
            static_cast<unsigned long long>(r.duplicate_landmarks),
            r.landmark_rms_m,
            r.dead_reckoning_landmark_rms_m,
            r.shape_rms_m,
            r.aligned_goal_error_m,
            r.goal_error_m,
            r.dead_reckoning_goal_error_m,
            r.median_us,
            r.published_mover_share,
            r.published_copy_share,
            r.published_shape_m);
        if (batch) {
          std::printf("%5s %9.4f %10.4f %9.4f %10.4f\n",
                      "",
                      r.batch_landmark_rms_m,
                      r.batch_goal_error_m,
                      r.true_batch_landmark_rms_m,
                      r.true_batch_goal_error_m);
        }
      }
    }
    return 0;
  });
}
