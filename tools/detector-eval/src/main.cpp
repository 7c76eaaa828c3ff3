// detector-eval: precision and recall of the landmark detector against ground truth, in-process.
//   detector-eval [--scenario F] [--seeds 1,2,3] [--objects 0,1000,3000] [--speeds 0.5:1.5,1.5:3]
//                 [--min-sightings 1,2] [--speed-threshold V] [--gating M] [--lifetime N]
// One row per combination, aggregated over seeds.
#include <cstdio>
#include <iostream>
#include <optional>

#include "detector_eval.h"
#include "reloc/app/cli.h"
#include "reloc/common/scenario.h"

int main(int argc, char** argv) {
  CLI::App app{"detector-eval: landmark-detector precision and recall against ground truth"};
  reloc::ScenarioOptions scenario;
  std::vector<std::uint64_t> seeds{1, 2, 3};
  std::vector<std::uint32_t> object_counts;
  std::vector<std::string> speeds;
  std::vector<std::uint32_t> min_sightings;
  std::vector<double> speed_thresholds;
  std::optional<double> gating;
  std::optional<std::uint32_t> lifetime;
  bool json = false;
  reloc::AddScenarioOptions(app, scenario);
  app.add_option("--seeds", seeds, "Seeds to aggregate over")->delimiter(',');
  app.add_option("--objects", object_counts, "Moving-object counts (default: the scenario's)")
      ->delimiter(',');
  app.add_option("--speeds", speeds, "Object speed ranges MIN:MAX in m/s")->delimiter(',');
  app.add_option("--min-sightings", min_sightings, "detector.min_sightings values")->delimiter(',');
  app.add_option("--speed-threshold", speed_thresholds, "detector.speed_threshold_mps values")
      ->delimiter(',');
  app.add_option("--gating", gating, "detector.gating_distance_m");
  app.add_option("--lifetime", lifetime, "detector.track_lifetime_viewpoints");
  app.add_flag("--json", json, "One JSON object per row instead of a table");
  return reloc::RunMain("detector-eval", app, argc, argv, [&] {
    reloc::config::Scenario base = scenario.Load();
    if (gating) base.mutable_detector()->set_gating_distance_m(*gating);
    if (lifetime) base.mutable_detector()->set_track_lifetime_viewpoints(*lifetime);
    if (object_counts.empty()) object_counts.push_back(base.moving_objects().count());
    if (speeds.empty()) {
      speeds.push_back(std::to_string(base.moving_objects().min_speed_mps()) + ":" +
                       std::to_string(base.moving_objects().max_speed_mps()));
    }
    if (min_sightings.empty()) min_sightings.push_back(base.detector().min_sightings());
    if (speed_thresholds.empty()) speed_thresholds.push_back(base.detector().speed_threshold_mps());

    if (!json)
      std::printf("%8s %11s %6s %6s %10s %9s %9s %10s %11s\n",
                  "objects",
                  "speed_mps",
                  "min_s",
                  "v_thr",
                  "precision",
                  "recall",
                  "leak",
                  "emitted",
                  "median_us");
    for (const auto count : object_counts) {
      for (const auto& speed : speeds) {
        const auto colon = speed.find(':');
        if (colon == std::string::npos)
          throw reloc::ConfigError("--speeds wants MIN:MAX, got " + speed);
        for (const auto sightings : min_sightings) {
          for (const double threshold : speed_thresholds) {
            reloc::eval::DetectionQuality total;
            std::vector<double> costs;
            for (const auto seed : seeds) {
              reloc::config::Scenario s = base;
              s.set_seed(seed);
              s.mutable_moving_objects()->set_count(count);
              s.mutable_moving_objects()->set_min_speed_mps(std::stod(speed.substr(0, colon)));
              s.mutable_moving_objects()->set_max_speed_mps(std::stod(speed.substr(colon + 1)));
              s.mutable_detector()->set_min_sightings(sightings);
              s.mutable_detector()->set_speed_threshold_mps(threshold);
              reloc::CheckScenario(s, scenario.File() + " (with detector-eval overrides)");
              const auto run = reloc::eval::RunDetector(s);
              total.Merge(run.quality);
              costs.insert(costs.end(), run.cost_us.begin(), run.cost_us.end());
            }
            const double median_us = reloc::eval::Median(costs);
            const auto emitted = static_cast<unsigned long long>(total.emitted);
            if (json) {
              std::printf(
                  "{\"objects\": %u, \"speed_mps\": \"%s\", \"min_sightings\": %u, "
                  "\"speed_threshold_mps\": %g, \"precision\": %.9f, \"recall\": %.9f, "
                  "\"moving_leak\": %.9f, \"emitted\": %llu, \"static_returns\": %llu, "
                  "\"median_us\": %.2f}\n",
                  count,
                  speed.c_str(),
                  sightings,
                  threshold,
                  total.precision(),
                  total.recall(),
                  total.moving_leak(),
                  emitted,
                  static_cast<unsigned long long>(total.static_returns),
                  median_us);
            } else {
              std::printf("%8u %11s %6u %6.2f %10.5f %9.5f %9.4f %10llu %11.1f\n",
                          count,
                          speed.c_str(),
                          sightings,
                          threshold,
                          total.precision(),
                          total.recall(),
                          total.moving_leak(),
                          emitted,
                          median_us);
            }
          }
        }
      }
    }
    return 0;
  });
}
