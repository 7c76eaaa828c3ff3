// reloc-eval: runs the in-process pipeline (simulator, detector, SEIF, relocators: the cores of
// the DDS services, no DDS) over change ratios x seeds x pair budgets (x a fleet's robots, with
// --robots), every scheme on the same local maps, and scores each scheme's estimate against
// ground truth. Writes DIR/results.csv (one row per run) and, with --viewpoints,
// DIR/viewpoints.csv (one row per run and viewpoint), with --hypotheses-at DIR/hypotheses.csv.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <mutex>
#include <numeric>
#include <set>
#include <sstream>
#include <thread>

#include "hypotheses.h"
#include "reloc/app/cli.h"
#include "reloc/common/config_error.h"
#include "reloc/common/scenario.h"
#include "reloc/evaluation/run_record.h"
#include "reloc/pipeline/oracle_option.h"
#include "reloc/pipeline/pipeline.h"

namespace {

using reloc::config::Relocator;
using Clock = std::chrono::steady_clock;

struct RunSpec {
  double change_ratio;
  std::uint64_t seed;
  std::uint32_t np;
  std::uint32_t robot;  // of a fleet (simulated or a dataset's): the robot this run is
};

// The scenario's robot: fleet.robot, or dataset.robot for a dataset.
std::uint32_t ScenarioRobot(const reloc::config::Scenario& scenario) {
  return scenario.has_dataset() ? scenario.dataset().robot() : scenario.fleet().robot();
}

// `scenario` run as robot `robot` of its fleet (each robot's run is what it lives in the fleet).
void SetRobot(reloc::config::Scenario* scenario, std::uint32_t robot) {
  reloc::ApplySetting(scenario,
                      std::string(scenario->has_dataset() ? "dataset.robot=" : "fleet.robot=") +
                          std::to_string(robot));
}

// --robots: "all" (fleet.robots' 1 to N, or dataset.robots), a list, or none (the scenario's
// robot). Each is checked as the scenario would be with it set.
std::vector<std::uint32_t> RobotsToRun(const reloc::config::Scenario& scenario,
                                       const std::vector<std::string>& args) {
  std::vector<std::uint32_t> robots;
  if (args.size() == 1 && args[0] == "all") {
    if (scenario.has_dataset()) {
      robots.assign(scenario.dataset().robots().begin(), scenario.dataset().robots().end());
      if (robots.empty()) robots.push_back(scenario.dataset().robot());
    } else {
      for (std::uint32_t r = 1; r <= scenario.fleet().robots(); ++r) robots.push_back(r);
    }
    return robots;
  }
  for (const auto& a : args) {
    if (a.empty() || a.size() > 9 || a.find_first_not_of("0123456789") != std::string::npos) {
      throw reloc::ConfigError("--robots: '" + a + "' is not a robot (a number, or all)");
    }
    const auto robot = static_cast<std::uint32_t>(std::stoul(a));
    reloc::config::Scenario with = scenario;
    SetRobot(&with, robot);
    reloc::CheckScenario(with, "--robots " + a);
    robots.push_back(robot);
  }
  if (robots.empty()) robots.push_back(ScenarioRobot(scenario));
  return robots;
}

// One relocator configuration of a run: a scheme and the choices that differ from the scenario.
struct Variant {
  // The scheme's name, with "+wilson", "+ratio", "+nearest" for choices other than the defaults.
  std::string label;
  Relocator::Scheme scheme;
  Relocator::Preference preference;
  Relocator::FeatureChoice feature_choice;
};

// The relocator options of each variant: the scenario's, with the variant's choices and N_p.
std::vector<Relocator> OptionsOf(const reloc::config::Scenario& scenario,
                                 const std::vector<Variant>& variants,
                                 std::uint32_t np) {
  std::vector<Relocator> options;
  for (const auto& v : variants) {
    Relocator o = reloc::pipeline::SchemeOptions(scenario, v.scheme);
    o.set_pairs_per_viewpoint(np);
    o.set_preference(v.preference);
    o.set_feature_choice(v.feature_choice);
    options.push_back(o);
  }
  return options;
}

struct SchemeResult {
  reloc::evaluation::SchemeSummary summary;
  double goal_error_raw_m = -1.0;  // with the best hypothesis' own psi (no refinement)
};

struct RunResult {
  RunSpec spec;
  double mean_seif_ms = 0.0;
  std::vector<SchemeResult> schemes;
  std::string viewpoint_rows;
  std::string hypothesis_rows;  // --hypotheses-at
};

RunResult Run(const reloc::config::Scenario& base,
              const RunSpec& spec,
              const std::vector<Variant>& schemes,
              const reloc::pipeline::Oracles& oracles,
              bool keep_viewpoints,
              const std::set<std::uint64_t>& hypotheses_at) {
  reloc::config::Scenario scenario = base;
  if (spec.robot != ScenarioRobot(base)) SetRobot(&scenario, spec.robot);
  scenario.set_seed(spec.seed);
  scenario.mutable_change()->set_ratio(spec.change_ratio);
  reloc::pipeline::InProcessPipeline pipeline(
      scenario, OptionsOf(scenario, schemes, spec.np), oracles);
  const std::size_t n = schemes.size();
  reloc::evaluation::RunRecord record;
  std::vector<double> seif_ms;
  RunResult result;
  result.spec = spec;
  result.schemes.resize(n);
  std::uint64_t last_seq = 0;
  std::ostringstream run_prefix;
  run_prefix << std::setprecision(10) << spec.change_ratio << ',' << spec.seed << ',' << spec.np
             << ',' << spec.robot << ',';
  while (!pipeline.done()) {
    const auto v = pipeline.Next();
    last_seq = v.seq;
    seif_ms.push_back(v.seif_ms);
    record.AddTruth(v.seq, v.true_robot_in_world);
    for (std::size_t k = 0; k < n; ++k) {
      const auto& e = v.estimates[k];
      record.AddEstimate(schemes[k].label, e);
      if (hypotheses_at.count(v.seq) > 0) {
        result.hypothesis_rows +=
            reloc::evaluation::HypothesisRows(run_prefix.str(),
                                              schemes[k].label,
                                              v.seq,
                                              pipeline.relocator(k),
                                              e.valid ? static_cast<std::int64_t>(e.best_id) : -1,
                                              v.local_map.robot_in_local,
                                              v.true_robot_in_world);
      }
      if (pipeline.done() && e.valid) {
        result.schemes[k].goal_error_raw_m =
            ((e.raw_global_from_local * v.local_map.robot_in_local).translation() -
             v.true_robot_in_world.translation())
                .norm();
      }
    }
  }
  const auto summaries = record.Summaries(last_seq);
  for (std::size_t k = 0; k < n; ++k) result.schemes[k].summary = summaries[k];
  if (keep_viewpoints) {
    std::ostringstream rows;
    for (const auto& row : record.Rows()) {
      rows << reloc::evaluation::RunRecord::CsvLine(run_prefix.str(), row) << '\n';
    }
    result.viewpoint_rows = rows.str();
  }
  result.mean_seif_ms = std::accumulate(seif_ms.begin(), seif_ms.end(), 0.0) / seif_ms.size();
  return result;
}

// Success (goal error under 2 m) per scheme in change-ratio bands, and the hybrid's break point:
// the largest change ratio up to which it succeeds on at least 90 % of the runs at every ratio.
void WriteSummary(const std::string& path,
                  const std::vector<RunResult>& results,
                  int argc,
                  char** argv) {
  struct Cell {
    int runs = 0, successes = 0;
  };
  // (scheme, np) -> ratio -> cell
  std::map<std::pair<std::string, std::uint32_t>, std::map<double, Cell>> table;
  std::set<std::uint64_t> seeds;
  for (const auto& run : results) {
    seeds.insert(run.spec.seed);
    for (const auto& scheme : run.schemes) {
      Cell& c = table[{scheme.summary.scheme, run.spec.np}][run.spec.change_ratio];
      ++c.runs;
      const double e = scheme.summary.goal_error_m;
      c.successes += e >= 0.0 && e < 2.0 ? 1 : 0;
    }
  }
  std::ofstream out(path);
  out << "# reloc-eval summary\n\n`";
  for (int i = 0; i < argc; ++i) out << (i ? " " : "") << argv[i];
  out << "`\n\n"
      << results.size() << " runs, " << seeds.size()
      << " seed(s). Success: goal error under 2 m.\n\n";
  const double bands[] = {0.0, 0.2, 0.4, 0.6, 0.8, 1.0001};
  out << "| scheme | N_p | 0.0-0.2 | 0.2-0.4 | 0.4-0.6 | 0.6-0.8 | 0.8-1.0 | break point |\n";
  out << "|---|---|---|---|---|---|---|---|\n";
  for (const auto& [key, by_ratio] : table) {
    out << "| " << key.first << " | " << key.second;
    for (int b = 0; b < 5; ++b) {
      int runs = 0, ok = 0;
      for (const auto& [ratio, c] : by_ratio) {
        if (ratio >= bands[b] && ratio < bands[b + 1]) {
          runs += c.runs;
          ok += c.successes;
        }
      }
      out << " | ";
      if (runs > 0) out << std::fixed << std::setprecision(0) << 100.0 * ok / runs << " %";
      out << std::defaultfloat << std::setprecision(6);
    }
    double break_point = -1.0;
    for (const auto& [ratio, c] : by_ratio) {
      if (c.successes < 0.9 * c.runs) break;
      break_point = ratio;
    }
    out << " | "
        << (break_point >= 0
                ? std::to_string(static_cast<int>(std::lround(100 * break_point))) + " %"
                : "none")
        << " |\n";
  }
  out << "\nBreak point: the largest change ratio up to which the scheme succeeds on at least 90 % "
         "of the runs at every ratio swept. The paper's hybrid: 58 %.\n";
}

// --bench: one run of the default scenario, every stage's cost per viewpoint (median, p99) beside
// the paper's Pentium 4 figures.
int Bench(const reloc::config::Scenario& scenario, const std::vector<Variant>& schemes) {
  reloc::pipeline::InProcessPipeline pipeline(
      scenario, OptionsOf(scenario, schemes, scenario.relocator().pairs_per_viewpoint()));
  std::map<std::string, std::vector<double>> ms;
  std::vector<std::string> order = {"sensor-simulator", "landmark-detector", "seif"};
  for (const auto& s : schemes) order.push_back("ransac-relocator " + s.label);
  const auto start = std::chrono::steady_clock::now();
  while (!pipeline.done()) {
    const auto v = pipeline.Next();
    ms["sensor-simulator"].push_back(v.simulator_ms);
    ms["landmark-detector"].push_back(v.detector_ms);
    ms["seif"].push_back(v.seif_ms);
    for (std::size_t k = 0; k < schemes.size(); ++k) {
      ms["ransac-relocator " + schemes[k].label].push_back(v.estimates[k].compute_ms);
    }
  }
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf(
      "cost per viewpoint, scenario '%s', change ratio %.2f, seed %llu, %u viewpoints, "
      "N_p %u (one core)\n",
      scenario.name().c_str(),
      scenario.change().ratio(),
      static_cast<unsigned long long>(scenario.seed()),
      pipeline.viewpoint_count(),
      scenario.relocator().pairs_per_viewpoint());
  std::printf("%-32s %10s %10s %10s   %s\n",
              "stage",
              "median ms",
              "p99 ms",
              "max ms",
              "paper (Pentium 4 1.8 GHz)");
  for (const auto& stage : order) {
    std::vector<double> v = ms[stage];
    std::sort(v.begin(), v.end());
    const auto at = [&](double q) {
      return v[std::min(v.size() - 1, static_cast<std::size_t>(q * v.size()))];
    };
    const char* paper = stage == "seif"                           ? "350 ms"
                        : stage.rfind("ransac-relocator", 0) == 0 ? "308 ms (N_p = 1000)"
                                                                  : "-";
    std::printf(
        "%-32s %10.3f %10.3f %10.3f   %s\n", stage.c_str(), at(0.5), at(0.99), v.back(), paper);
  }
  std::printf("in-process pipeline: %.1f viewpoints/s (%u in %.2f s, one thread)\n",
              pipeline.viewpoint_count() / wall_s,
              pipeline.viewpoint_count(),
              wall_s);
  return 0;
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
  reloc::ScenarioOptions scenario;
  std::vector<std::string> ratio_args, scheme_args, seed_args, np_args;
  std::string out_dir;
  unsigned jobs = std::max(1u, std::thread::hardware_concurrency());
  bool viewpoints = false;
  reloc::AddScenarioOptions(app, scenario);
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
  std::vector<std::string> robot_args;
  app.add_option("--robots",
                 robot_args,
                 "A fleet's robots, each a run of its own: all (fleet.robots, or dataset.robots) "
                 "or a list (default: the scenario's robot, fleet.robot or dataset.robot)");
  app.add_option("--out", out_dir, "Output folder for results.csv (default: none, table only)");
  app.add_option("--jobs", jobs, "Runs in parallel (default: all cores)");
  app.add_flag("--viewpoints", viewpoints, "Also write DIR/viewpoints.csv (every viewpoint)");
  std::vector<std::string> hypotheses_args;
  app.add_option("--hypotheses-at",
                 hypotheses_args,
                 "Also write DIR/hypotheses.csv: every hypothesis of every scheme at these "
                 "viewpoints (comma-separated seqs), where it puts the robot against the truth "
                 "and what it matches");
  reloc::pipeline::Oracles oracles;
  reloc::pipeline::AddOracleOption(app, &oracles);
  bool bench = false;
  app.add_flag("--bench",
               bench,
               "Instead: one run of the scenario (its change ratio and seed), every stage's cost "
               "per viewpoint, median and p99, beside the paper's");
  return reloc::RunMain("reloc-eval", app, argc, argv, [&] {
    const reloc::config::Scenario base = scenario.Load();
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
      Relocator::Preference preference;
      if (!reloc::relocator::ParsePreference(p, &preference)) {
        throw reloc::ConfigError("--preferences: unknown rule '" + p +
                                 "' (wilson, ratio, significance)");
      }
      preferences.push_back(preference);
    }
    if (preferences.empty()) preferences.push_back(base.relocator().preference());
    std::vector<Relocator::FeatureChoice> choices;
    for (const auto& c : SplitList(feature_args)) {
      Relocator::FeatureChoice choice;
      if (!reloc::relocator::ParseFeatureChoice(c, &choice)) {
        throw reloc::ConfigError("--feature-choices: unknown '" + c + "' (cursor, nearest)");
      }
      choices.push_back(choice);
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
          // A repeated --schemes / --preferences / --feature-choices value: once only.
          const bool seen = std::any_of(
              variants.begin(), variants.end(), [&](const Variant& v) { return v.label == label; });
          if (!seen) variants.push_back({label, scheme, preference, choice});
        }
      }
    }
    std::vector<std::uint64_t> seeds;
    for (const auto& s : SplitList(seed_args)) seeds.push_back(std::stoull(s));
    if (seeds.empty()) seeds.push_back(base.seed());
    std::vector<std::uint32_t> nps;
    for (const auto& s : SplitList(np_args)) {
      const long long np = std::stoll(s);
      if (np < 1 || np > 100000000) throw reloc::ConfigError("--np: each must be in [1, 1e8]");
      nps.push_back(static_cast<std::uint32_t>(np));
    }
    if (nps.empty()) nps.push_back(base.relocator().pairs_per_viewpoint());
    for (const double r : ratios) {
      if (!(r >= 0.0 && r <= 1.0)) throw reloc::ConfigError("--ratios: each must be in [0, 1]");
    }

    const std::vector<std::uint32_t> robots = RobotsToRun(base, SplitList(robot_args));
    std::set<std::uint64_t> hypotheses_at;
    for (const auto& s : SplitList(hypotheses_args)) {
      if (s.find_first_not_of("0123456789") != std::string::npos || s.size() > 18) {
        throw reloc::ConfigError("--hypotheses-at: '" + s + "' is not a viewpoint seq");
      }
      hypotheses_at.insert(std::stoull(s));
    }
    if (!hypotheses_at.empty() && out_dir.empty()) {
      throw reloc::ConfigError("--hypotheses-at needs --out (it writes DIR/hypotheses.csv)");
    }

    if (bench) return Bench(base, variants);

    std::vector<RunSpec> specs;
    for (const double r : ratios)
      for (const auto seed : seeds)
        for (const auto np : nps)
          for (const auto robot : robots) specs.push_back({r, seed, np, robot});
    std::vector<RunResult> results(specs.size());
    std::atomic<std::size_t> next{0}, finished{0};
    std::mutex print;
    const auto start = Clock::now();
    auto worker = [&] {
      for (std::size_t i = next++; i < specs.size(); i = next++) {
        results[i] = Run(base, specs[i], variants, oracles, viewpoints, hypotheses_at);
        const std::size_t done = ++finished;
        std::lock_guard<std::mutex> lock(print);
        const double elapsed = std::chrono::duration<double>(Clock::now() - start).count();
        const int filled = static_cast<int>(30.0 * done / specs.size());
        std::fprintf(stderr,
                     "\rreloc-eval [%-30s] %zu/%zu runs, %.0f s, about %.0f s left",
                     std::string(filled, '#').c_str(),
                     done,
                     specs.size(),
                     elapsed,
                     elapsed / done * (specs.size() - done));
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
        "mean_generation_ms,mean_seif_ms,hypotheses_final,features_final,pairs_total,"
        "relocated_at_s,error_after_median_m,error_after_p90_m,robot";
    std::ostringstream csv;
    csv << std::setprecision(10) << header << '\n';
    std::printf("%6s %5s %22s %7s %9s %8s %8s %15s %8s %8s %9s %5s\n",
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
                "hyps",
                "robot");
    for (const auto& run : results) {
      for (const auto& scheme : run.schemes) {
        const auto& r = scheme.summary;
        const char* state = reloc::ToString(r.final_state);
        csv << run.spec.change_ratio << ',' << run.spec.seed << ',' << r.scheme << ','
            << run.spec.np << ',' << r.goal_error_m << ',' << scheme.goal_error_raw_m << ','
            << r.goal_heading_error_rad << ',' << r.relocated_at << ',' << r.state_relocated_at
            << ',' << state << ',' << r.mean_ms << ',' << r.p99_ms << ',' << r.mean_generation_ms
            << ',' << run.mean_seif_ms << ',' << r.hypotheses_final << ',' << r.features_final
            << ',' << r.pairs_total << ',' << r.relocated_at_s << ',' << r.error_after_median_m
            << ',' << r.error_after_p90_m << ',' << run.spec.robot << '\n';
        std::printf("%6.2f %5llu %22s %7u %9.3f %8lld %8lld %15s %8.3f %8.3f %9llu %5u\n",
                    run.spec.change_ratio,
                    static_cast<unsigned long long>(run.spec.seed),
                    r.scheme.c_str(),
                    run.spec.np,
                    r.goal_error_m,
                    static_cast<long long>(r.relocated_at),
                    static_cast<long long>(r.state_relocated_at),
                    state,
                    r.mean_ms,
                    r.p99_ms,
                    static_cast<unsigned long long>(r.hypotheses_final),
                    run.spec.robot);
      }
    }
    if (!out_dir.empty()) {
      std::filesystem::create_directories(out_dir);
      std::ofstream(out_dir + "/results.csv") << csv.str();
      WriteSummary(out_dir + "/summary.md", results, argc, argv);
      if (viewpoints) {
        std::ofstream v(out_dir + "/viewpoints.csv");
        v << reloc::evaluation::RunRecord::CsvHeader("change_ratio,seed,np,robot,") << '\n';
        for (const auto& run : results) v << run.viewpoint_rows;
      }
      if (!hypotheses_at.empty()) {
        std::ofstream h(out_dir + "/hypotheses.csv");
        h << "change_ratio,seed,np,robot," << reloc::evaluation::HypothesesCsvHeader() << '\n';
        for (const auto& run : results) h << run.hypothesis_rows;
      }
      // The figure is the plotting script's (scripts/sweep runs both).
      std::cerr << "reloc-eval: " << out_dir << "/results.csv, summary.md"
                << (viewpoints ? ", viewpoints.csv" : "")
                << (hypotheses_at.empty() ? "" : ", hypotheses.csv")
                << " (the figure: tools/plots/plot_sweep.py " << out_dir << ")\n";
    }
    return 0;
  });
}
