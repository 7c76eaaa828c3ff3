#include "reloc/relocator/relocator_node.h"

#include <spdlog/spdlog.h>

#include <optional>

#include "reloc/common/config_error.h"
#include "reloc/common/scenario.h"
#include "reloc/node/relocator_stage.h"
#include "reloc/relocator/incremental_ransac.h"

namespace reloc::relocator {
namespace {

// Incremental RANSAC on the relocator-stage skeleton.
class IncrementalRansacCore : public dds::RelocatorCore {
 public:
  explicit IncrementalRansacCore(const config::Relocator& options) : options_(options) {}

  void Reset(std::uint64_t seed) override { relocator_.emplace(options_, seed); }

  bool SetGlobalMap(const GlobalMap& map, std::string* why) override {
    if (!relocator_->SetGlobalMap(map, why)) return false;
    const auto* index = relocator_->map_index();
    spdlog::info(
        "global map: {} landmarks in the mapped area, {} indexed, chance rate {:.4f}, built in "
        "{:.1f} ms",
        index->grid.size(),
        index->Describe(),
        index->chance_rate,
        index->build_ms);
    return true;
  }

  bool has_map() const override { return relocator_ && relocator_->has_map(); }

  std::optional<Estimate> Process(const LocalMap& local) override {
    const auto restarts = relocator_->stats().local_map_restarts;
    std::optional<Estimate> estimate = relocator_->Process(local);
    if (relocator_->stats().local_map_restarts != restarts) {
      spdlog::warn(
          "viewpoint {}: a new local map {:016x} (the mapper started over): relocation starts "
          "over",
          local.stamp.seq,
          local.map_id);
    }
    return estimate;
  }

  std::string Stats() const override {
    if (!relocator_) return "no run";
    const auto& s = relocator_->stats();
    return fmt::format(
        "{} hypotheses from {} triples, {} pairs scored, {} draws without an informative pair, "
        "{} non-finite features, {} vanished features, {} duplicate feature ids",
        s.hypotheses,
        s.triples,
        s.pairs_scored,
        s.unscorable_draws,
        s.non_finite_features,
        s.vanished_features,
        s.duplicate_feature_ids);
  }

 private:
  const config::Relocator options_;
  std::optional<IncrementalRansac> relocator_;
};

}  // namespace

int RunRelocatorNode(const RelocatorNodeOptions& options) {
  const auto& r = options.scenario.relocator();
  spdlog::info(
      "ransac-relocator '{}': scheme {}, N_p {}{}, preference {}, inlier radius {} m, {} "
      "triples per new feature, tolerance {} m",
      options.stage.name,
      SchemeName(r.scheme()),
      r.pairs_per_viewpoint(),
      r.time_budget_ms() > 0 ? fmt::format(" (time budget {} ms)", r.time_budget_ms()) : "",
      PreferenceName(r.preference()),
      r.inlier_radius_m(),
      r.triples_per_feature(),
      r.triangle_tolerance_m());
  return dds::RunRelocatorStage(options.stage, [&](std::uint32_t) {
    return std::make_unique<IncrementalRansacCore>(options.scenario.relocator());
  });
}

void AddRelocatorOptions(CLI::App& app, RelocatorCli& cli) {
  AddScenarioOptions(app, cli.scenario, " for the relocator section");
  app.add_option("--scheme",
                 cli.scheme,
                 "Order rule: hybrid, depth-first, breadth-first, exhaustive (default: the "
                 "scenario's)");
  app.add_option("--np", cli.np, "Pairs scored per viewpoint, N_p (default: the scenario's)");
  app.add_option("--time-budget-ms",
                 cli.time_budget_ms,
                 "Score pairs until this many ms have passed (0: exactly N_p)");
  app.add_option("--preference",
                 cli.preference,
                 "Preference rule: wilson, significance or ratio (the paper's)");
  app.add_option("--feature-choice",
                 cli.feature_choice,
                 "Hybrid feature choice: cursor or nearest (the paper's)");
  app.add_option("--name",
                 cli.node.stage.name,
                 "Estimate key and lockstep consumer name (default: the scheme, e.g. hybrid)");
  dds::AddRelocatorStageOptions(app, cli.node.stage);
}

void ApplyRelocatorOptions(RelocatorCli& cli) {
  config::Scenario scenario = cli.scenario.Read();
  config::Relocator* r = scenario.mutable_relocator();
  if (!cli.scheme.empty()) {
    config::Relocator::Scheme scheme;
    if (!ParseScheme(cli.scheme, &scheme)) {
      throw ConfigError("--scheme: unknown scheme '" + cli.scheme +
                        "' (hybrid, depth-first, breadth-first, exhaustive)");
    }
    r->set_scheme(scheme);
  }
  if (cli.np > 0) r->set_pairs_per_viewpoint(cli.np);
  if (cli.time_budget_ms >= 0.0) r->set_time_budget_ms(cli.time_budget_ms);
  if (!cli.preference.empty()) {
    config::Relocator::Preference preference;
    if (!ParsePreference(cli.preference, &preference)) {
      throw ConfigError("--preference: unknown value '" + cli.preference +
                        "' (significance, wilson, ratio)");
    }
    r->set_preference(preference);
  }
  if (!cli.feature_choice.empty()) {
    config::Relocator::FeatureChoice choice;
    if (!ParseFeatureChoice(cli.feature_choice, &choice)) {
      throw ConfigError("--feature-choice: unknown value '" + cli.feature_choice +
                        "' (cursor, nearest)");
    }
    r->set_feature_choice(choice);
  }
  CheckScenario(scenario, cli.scenario.CheckedName());
  cli.node.scenario = scenario;
  if (cli.node.stage.name.empty()) cli.node.stage.name = SchemeName(r->scheme());
}

}  // namespace reloc::relocator
