// reloc-eval: runs the in-process pipeline (simulator, detector, SEIF, relocators: the cores of
// the DDS services, no DDS) over change ratios x seeds x pair budgets, every scheme on the same
// local maps, and scores each scheme's estimate against ground truth. Writes DIR/results.csv
// (one row per run) and, with --viewpoints, DIR/viewpoints.csv (one row per run and viewpoint).
#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <mutex>
#include <numeric>
#include <sstream>
#include <thread>

#include "reloc/common/config_error.h"
#include "reloc/common/scenario.h"
#include "reloc/node/cli.h"
#include "reloc/pipeline/pipeline.h"

namespace {

using reloc::config::Relocator;

struct RunSpec {
  double change_ratio;
  std::uint64_t seed;
  std::uint32_t np;
};

// One relocator configuration of a run: a scheme and the choices that differ from the scenario.
struct Variant {
  // The scheme's name, with "+wilson", "+ratio", "+nearest" for choices other than the defaults.
  std::string label;
  Relocator::Scheme scheme;
  Relocator::Preference preference;
  Relocator::FeatureChoice feature_choice;
};

struct SchemeResult {
  std::string scheme;
  double goal_error_m = NAN;
  double goal_error_raw_m = NAN;  // with the best hypothesis' own psi (no refinement)
  double goal_heading_error_rad = NAN;
  int relocated_at = -1;        // first viewpoint from which the error stays under 2 m
  int state_relocated_at = -1;  // first viewpoint from which the state stays "relocated"
  std::string final_state;
  double mean_ms = 0.0, p99_ms = 0.0, mean_generation_ms = 0.0;
  std::uint64_t hypotheses = 0, features = 0, pairs = 0;
};

struct RunResult {
  RunSpec spec;
  double mean_seif_ms = 0.0;
  std::vector<SchemeResult> schemes;
  std::string viewpoint_rows;
};

constexpr double kSuccessM = 2.0;

RunResult Run(const reloc::config::Scenario& base,
              const RunSpec& spec,
              const std::vector<Variant>& schemes,
              bool keep_viewpoints) {
  reloc::config::Scenario scenario = base;
  scenario.set_seed(spec.seed);
  scenario.mutable_change()->set_ratio(spec.change_ratio);
  std::vector<Relocator> options;
  for (const auto& s : schemes) {
    Relocator o = reloc::pipeline::SchemeOptions(scenario, s.scheme);
    o.set_pairs_per_viewpoint(spec.np);
    o.set_preference(s.preference);
    o.set_feature_choice(s.feature_choice);
    options.push_back(o);
  }
  reloc::pipeline::InProcessPipeline pipeline(scenario, options);
  const std::size_t n = schemes.size();
  std::vector<std::vector<double>> errors(n), ms(n), generation(n);
  std::vector<std::vector<bool>> relocated(n);
  std::vector<double> seif_ms;
  RunResult result;
  result.spec = spec;
  result.schemes.resize(n);
  std::ostringstream rows;
  rows << std::setprecision(10);
  while (!pipeline.done()) {
    const auto v = pipeline.Next();
    seif_ms.push_back(v.seif_ms);
    for (std::size_t k = 0; k < n; ++k) {
      const auto& e = v.estimates[k];
      const double error =
          e.valid ? (e.robot_in_global.translation() - v.true_robot_in_world.translation()).norm()
                  : INFINITY;
      errors[k].push_back(error);
      ms[k].push_back(e.compute_ms);
      generation[k].push_back(e.generation_ms);
      relocated[k].push_back(e.state == reloc::relocator::RelocationState::kRelocated);
      auto& r = result.schemes[k];
      if (pipeline.done()) {
        r.goal_error_m = error;
        r.goal_error_raw_m =
            e.valid ? ((e.raw_global_from_local * v.local_map.robot_in_local).translation() -
                       v.true_robot_in_world.translation())
                          .norm()
                    : INFINITY;
        r.goal_heading_error_rad =
            e.valid
                ? reloc::NormalizeAngle(e.robot_in_global.theta() - v.true_robot_in_world.theta())
                : NAN;
        r.final_state = reloc::relocator::ToString(e.state);
        r.hypotheses = e.hypotheses;
        r.features = e.features;
      }
      r.pairs += e.pairs_scored;
      if (keep_viewpoints) {
        rows << spec.change_ratio << ',' << spec.seed << ',' << schemes[k].label << ',' << spec.np
             << ',' << v.seq << ',' << reloc::relocator::ToString(e.state) << ','
             << (std::isfinite(error) ? error : -1.0) << ',' << e.robot_in_global.x() << ','
             << e.robot_in_global.y() << ',' << e.robot_in_global.theta() << ','
             << v.true_robot_in_world.x() << ',' << v.true_robot_in_world.y() << ','
             << v.true_robot_in_world.theta() << ',' << e.best_inliers << ',' << e.best_scorings
             << ',' << e.hypotheses << ',' << e.features << ',' << e.pairs_scored << ','
             << e.generation_ms << ',' << e.compute_ms << ',' << v.seif_ms << '\n';
      }
    }
  }
  result.viewpoint_rows = rows.str();
  result.mean_seif_ms = std::accumulate(seif_ms.begin(), seif_ms.end(), 0.0) / seif_ms.size();
  for (std::size_t k = 0; k < n; ++k) {
    auto& r = result.schemes[k];
    r.scheme = schemes[k].label;
    const auto& e = errors[k];
    for (int i = static_cast<int>(e.size()); i-- > 0 && e[i] < kSuccessM;) r.relocated_at = i + 1;
    const auto& st = relocated[k];
    for (int i = static_cast<int>(st.size()); i-- > 0 && st[i];) r.state_relocated_at = i + 1;
    r.mean_ms = std::accumulate(ms[k].begin(), ms[k].end(), 0.0) / ms[k].size();
    r.mean_generation_ms =
        std::accumulate(generation[k].begin(), generation[k].end(), 0.0) / generation[k].size();
    std::vector<double> sorted = ms[k];
    std::sort(sorted.begin(), sorted.end());
    r.p99_ms = sorted[std::min(sorted.size() - 1, static_cast<std::size_t>(0.99 * sorted.size()))];
  }
  return result;
}

std::vector<std::string> SplitList(const std::vector<std::string>& items) {
  std::vector<std::string> out;
  for (const auto& item : items) {
    std::stringstream ss(item);
    std::string part;
    while (std::getline(ss, part, ',')) {
      if (!part.empty()) out.push_back(part);
    }
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"reloc-eval: the in-process pipeline over change ratios x schemes x seeds"};
  std::string scenario_path;
  std::vector<std::string> ratio_args, scheme_args, seed_args, np_args;
  std::string out_dir;
  unsigned jobs = std::max(1u, std::thread::hardware_concurrency());
  bool viewpoints = false;
  app.add_option("--scenario", scenario_path, "Scenario file (default scenarios/paper.textproto)");
  app.add_option("--ratios",
                 ratio_args,
                 "Change ratios, comma-separated (default: 0.00 to 0.99 in steps of 0.01)");
  app.add_option("--schemes",
                 scheme_args,
                 "hybrid, depth-first, breadth-first, exhaustive (default: the first three)");
  std::vector<std::string> preference_args, feature_args;
  app.add_option(
      "--preferences",
      preference_args,
      "Preference rules to compare: wilson, ratio, significance (default: the scenario's)");
  app.add_option("--feature-choices",
                 feature_args,
                 "Hybrid feature choices to compare: cursor, nearest (default: the scenario's)");
  app.add_option("--seeds", seed_args, "Seeds (default: the scenario's)");
  app.add_option("--np", np_args, "Pairs per viewpoint N_p, one or more (default: the scenario's)");
  app.add_option("--out", out_dir, "Output folder for results.csv (default: none, table only)");
  app.add_option("--jobs", jobs, "Runs in parallel (default: all cores)");
  app.add_flag("--viewpoints", viewpoints, "Also write DIR/viewpoints.csv (every viewpoint)");
  if (const int status = reloc::ParseCommandLine(app, argc, argv); status >= 0) return status;
  try {
    const std::string path = scenario_path.empty() ? reloc::DefaultScenarioPath() : scenario_path;
    const reloc::config::Scenario base = reloc::LoadScenario(path);
    std::vector<double> ratios;
    for (const auto& r : SplitList(ratio_args)) ratios.push_back(std::stod(r));
    if (ratios.empty()) {
      for (int i = 0; i < 100; ++i) ratios.push_back(i / 100.0);
    }
    std::vector<Relocator::Scheme> schemes;
    for (const auto& s : SplitList(scheme_args)) {
      Relocator::Scheme scheme;
      if (!reloc::relocator::ParseScheme(s, &scheme)) {
        throw reloc::ConfigError("--schemes: unknown scheme '" + s +
                                 "' (hybrid, depth-first, breadth-first, exhaustive)");
      }
      schemes.push_back(scheme);
    }
    if (schemes.empty()) {
      schemes = {Relocator::HYBRID, Relocator::DEPTH_FIRST, Relocator::BREADTH_FIRST};
    }
    std::vector<Relocator::Preference> preferences;
    for (const auto& p : SplitList(preference_args)) {
      if (p == "wilson")
        preferences.push_back(Relocator::WILSON);
      else if (p == "ratio")
        preferences.push_back(Relocator::RATIO);
      else if (p == "significance")
        preferences.push_back(Relocator::SIGNIFICANCE);
      else
        throw reloc::ConfigError("--preferences: unknown rule '" + p +
                                 "' (wilson, ratio, significance)");
    }
    if (preferences.empty()) preferences.push_back(base.relocator().preference());
    std::vector<Relocator::FeatureChoice> choices;
    for (const auto& c : SplitList(feature_args)) {
      if (c == "cursor")
        choices.push_back(Relocator::CURSOR);
      else if (c == "nearest")
        choices.push_back(Relocator::NEAREST_TO_SAMPLE);
      else
        throw reloc::ConfigError("--feature-choices: unknown '" + c + "' (cursor, nearest)");
    }
    if (choices.empty()) choices.push_back(base.relocator().feature_choice());
    std::vector<Variant> variants;
    for (const auto scheme : schemes) {
      for (const auto preference : preferences) {
        for (const auto choice : choices) {
          // The feature choice only matters to the hybrid: one variant for the others.
          if (scheme != Relocator::HYBRID && choice != choices.front()) continue;
          std::string label = reloc::relocator::SchemeName(scheme);
          if (preference == Relocator::RATIO) label += "+ratio";
          if (preference == Relocator::WILSON) label += "+wilson";
          if (scheme == Relocator::HYBRID && choice != Relocator::CURSOR) label += "+nearest";
          variants.push_back({label, scheme, preference, choice});
        }
      }
    }
    std::vector<std::uint64_t> seeds;
    for (const auto& s : SplitList(seed_args)) seeds.push_back(std::stoull(s));
    if (seeds.empty()) seeds.push_back(base.seed());
    std::vector<std::uint32_t> nps;
    for (const auto& s : SplitList(np_args))
      nps.push_back(static_cast<std::uint32_t>(std::stoul(s)));
    if (nps.empty()) nps.push_back(base.relocator().pairs_per_viewpoint());
    for (const double r : ratios) {
      if (!(r >= 0.0 && r <= 1.0)) throw reloc::ConfigError("--ratios: each must be in [0, 1]");
    }

    std::vector<RunSpec> specs;
    for (const double r : ratios)
      for (const auto seed : seeds)
        for (const auto np : nps) specs.push_back({r, seed, np});
    std::vector<RunResult> results(specs.size());
    std::atomic<std::size_t> next{0}, finished{0};
    std::mutex print;
    auto worker = [&] {
      for (std::size_t i = next++; i < specs.size(); i = next++) {
        results[i] = Run(base, specs[i], variants, viewpoints);
        const std::size_t done = ++finished;
        std::lock_guard<std::mutex> lock(print);
        std::fprintf(stderr, "\rreloc-eval: %zu/%zu runs", done, specs.size());
      }
    };
    std::vector<std::thread> threads;
    for (unsigned j = 0; j < std::max(1u, jobs); ++j) threads.emplace_back(worker);
    for (auto& t : threads) t.join();
    std::fprintf(stderr, "\n");

    const std::string header =
        "change_ratio,seed,scheme,np,goal_error_m,goal_error_raw_m,goal_heading_error_rad,"
        "relocated_at_viewpoint,"
        "state_relocated_at_viewpoint,final_state,mean_ransac_ms,p99_ransac_ms,"
        "mean_generation_ms,mean_seif_ms,hypotheses_final,features_final,pairs_total";
    std::ostringstream csv;
    csv << std::setprecision(10) << header << '\n';
    std::printf("%6s %5s %22s %7s %9s %8s %8s %15s %8s %8s %9s\n",
                "ratio",
                "seed",
                "scheme",
                "np",
                "goal_m",
                "reloc_at",
                "state_at",
                "final_state",
                "mean_ms",
                "p99_ms",
                "hyps");
    for (const auto& run : results) {
      for (const auto& r : run.schemes) {
        csv << run.spec.change_ratio << ',' << run.spec.seed << ',' << r.scheme << ','
            << run.spec.np << ',' << (std::isfinite(r.goal_error_m) ? r.goal_error_m : -1.0) << ','
            << (std::isfinite(r.goal_error_raw_m) ? r.goal_error_raw_m : -1.0) << ','
            << r.goal_heading_error_rad << ',' << r.relocated_at << ',' << r.state_relocated_at
            << ',' << r.final_state << ',' << r.mean_ms << ',' << r.p99_ms << ','
            << r.mean_generation_ms << ',' << run.mean_seif_ms << ',' << r.hypotheses << ','
            << r.features << ',' << r.pairs << '\n';
        std::printf("%6.2f %5llu %22s %7u %9.3f %8d %8d %15s %8.3f %8.3f %9llu\n",
                    run.spec.change_ratio,
                    static_cast<unsigned long long>(run.spec.seed),
                    r.scheme.c_str(),
                    run.spec.np,
                    r.goal_error_m,
                    r.relocated_at,
                    r.state_relocated_at,
                    r.final_state.c_str(),
                    r.mean_ms,
                    r.p99_ms,
                    static_cast<unsigned long long>(r.hypotheses));
      }
    }
    if (!out_dir.empty()) {
      std::filesystem::create_directories(out_dir);
      std::ofstream(out_dir + "/results.csv") << csv.str();
      if (viewpoints) {
        std::ofstream v(out_dir + "/viewpoints.csv");
        v << "change_ratio,seed,scheme,np,seq,state,error_m,x_m,y_m,theta_rad,true_x_m,true_y_m,"
             "true_theta_rad,best_inliers,best_scorings,hypotheses,features,pairs_scored,"
             "generation_ms,compute_ms,seif_ms\n";
        for (const auto& run : results) v << run.viewpoint_rows;
      }
    }
  } catch (const reloc::ConfigError& e) {
    std::cerr << "reloc-eval: " << e.what() << "\n";
    return reloc::kConfigErrorExit;
  } catch (const std::exception& e) {
    std::cerr << "reloc-eval: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
