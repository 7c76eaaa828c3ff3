#include "reloc/relocator/relocator_node.h"

#include <spdlog/spdlog.h>

#include <chrono>
#include <optional>

#include "EstimatePubSubTypes.h"
#include "GlobalMapPubSubTypes.h"
#include "LocalMapPubSubTypes.h"
#include "RunInfoPubSubTypes.h"
#include "reloc/common/config_error.h"
#include "reloc/common/scenario.h"
#include "reloc/common/sequence.h"
#include "reloc/node/ack_sender.h"
#include "reloc/node/convert.h"
#include "reloc/node/endpoints.h"
#include "reloc/node/health.h"
#include "reloc/node/map_parts.h"
#include "reloc/node/run_follower.h"
#include "reloc/node/sample_limits.h"
#include "reloc/node/shutdown.h"
#include "reloc/node/topics.h"
#include "reloc/relocator/incremental_ransac.h"

namespace reloc::relocator {
namespace {

using Clock = std::chrono::steady_clock;

class RelocatorNode {
 public:
  explicit RelocatorNode(const RelocatorNodeOptions& options)
      : options_(options),
        participant_(options.name, options.common.domain, DdsSettingsOf(options.common)),
        run_info_(participant_, topics::kRunInfo, dds::QosPreset::kLatched, &wakeup_),
        global_map_(participant_, topics::kGlobalMap, dds::QosPreset::kLatched, &wakeup_),
        local_map_(participant_, topics::kLocalMap, dds::QosPreset::kStream, &wakeup_),
        estimate_(participant_, topics::kEstimate, dds::QosPreset::kStream),
        acks_(participant_, options.name),
        on_shutdown_([this] { wakeup_.Notify(); }) {}

  int Run() {
    const auto& r = options_.scenario.relocator();
    spdlog::info(
        "ransac-relocator '{}': scheme {}, N_p {}{}, preference {}, inlier radius {} m, {} "
        "triples per new feature, tolerance {} m",
        options_.name,
        SchemeName(r.scheme()),
        r.pairs_per_viewpoint(),
        r.time_budget_ms() > 0 ? fmt::format(" (time budget {} ms)", r.time_budget_ms()) : "",
        PreferenceName(r.preference()),
        r.inlier_radius_m(),
        r.triples_per_feature(),
        r.triangle_tolerance_m());
    while (!ShutdownRequested()) {
      Poll();
      if (options_.exit_when_done && Done()) {
        LogStats("done");
        acks_.WaitForAcknowledgments(std::chrono::milliseconds(2000));
        estimate_.WaitForAcknowledgments(std::chrono::milliseconds(2000));
        return 0;
      }
      Heartbeat();
      wakeup_.WaitFor(std::chrono::milliseconds(100));
    }
    LogStats("stopped");
    return 0;
  }

 private:
  bool Done() const {
    return run_.run_id() && run_.viewpoint_count() > 0 && last_seq_ >= run_.viewpoint_count();
  }

  void Poll() {
    std::vector<msg::RunInfo> infos;
    run_info_.Take(&infos);
    for (const auto& info : infos) OnRunInfo(info);
    std::vector<msg::GlobalMapPart> parts;
    global_map_.Take(&parts);
    for (const auto& part : parts) OnMapPart(part);
    if (!run_.run_id()) return;  // local maps wait in the reader until the run is known
    if (!ready_sent_ && local_map_.matched() > 0) {
      const double waited = std::chrono::duration<double>(Clock::now() - run_start_).count();
      if (relocator_->has_map() || waited >= options_.map_wait_s) {
        if (!relocator_->has_map()) {
          spdlog::warn(
              "no usable global map after {:.1f} s: estimates say waiting-for-map until one "
              "arrives",
              waited);
        }
        acks_.Send(*run_.run_id(), 0);
        ready_sent_ = true;
      }
    }
    if (!ready_sent_) return;
    // Local maps of this run that came before its run_info, once, when the run is ready. (Not
    // whenever some are kept: those of a run not announced yet would be rejected as another
    // run's while this one goes on, and that run would lose its first viewpoints.)
    if (replay_early_) {
      replay_early_ = false;
      run_.Replay(&early_local_, [this](const msg::LocalMap& e) { Handle(e); });
    }
    std::vector<msg::LocalMap> local;
    local_map_.Take(&local);
    for (const auto& m : local) {
      if (run_.Admit(m, &early_local_, "local_map")) Handle(m);
    }
  }

  void OnRunInfo(const msg::RunInfo& info) {
    const bool replaces = run_.run_id().has_value();
    if (!run_.OnRunInfo(info)) return;
    if (replaces) LogStats("run replaced");  // what the run it replaces got and rejected
    relocator_.emplace(options_.scenario.relocator(), info.seed());
    tracker_ = SequenceTracker(1);
    ready_sent_ = false;
    replay_early_ = true;
    last_seq_ = 0;
    published_ = 0;
    run_start_ = Clock::now();
    if (auto map = maps_.TakeWhole(*run_.run_id())) ApplyMap(*map);
  }

  // Parts of the global map come in any order, before or after their run's run_info: the
  // assembler keeps them by run until the map is whole.
  void OnMapPart(const msg::GlobalMapPart& part) {
    if (!first_part_at_) first_part_at_ = Clock::now();
    const auto restarts = maps_.restarts();
    if (const auto why = maps_.Add(part); !why.empty()) {
      if (maps_.refused() == 1) {
        spdlog::warn("global map part refused: {} (further ones counted)", why);
      }
      return;
    }
    if (maps_.restarts() != restarts) {
      spdlog::warn("global map part {} of run {:016x} starts its map again: {}",
                   part.part(),
                   part.header().run_id(),
                   maps_.last_restart());
    }
    if (!run_.run_id() || part.header().run_id() != *run_.run_id()) return;
    if (auto map = maps_.TakeWhole(*run_.run_id())) ApplyMap(*map);
  }

  void ApplyMap(const GlobalMap& map) {
    std::string why;
    const auto now = Clock::now();
    spdlog::info(
        "global map whole: {} landmarks, {:.2f} s after its first part came, {:.2f} s after the "
        "run began",
        map.landmarks.size(),
        std::chrono::duration<double>(now - first_part_at_.value_or(now)).count(),
        std::chrono::duration<double>(now - run_start_).count());
    first_part_at_.reset();
    if (!relocator_->SetGlobalMap(map, &why)) {
      ++maps_refused_;
      spdlog::warn("global map refused ({} landmarks): {}; waiting for a usable one",
                   map.landmarks.size(),
                   why);
      return;
    }
    const auto* index = relocator_->map_index();
    spdlog::info(
        "global map: {} landmarks in the mapped area, {} indexed, chance rate {:.4f}, built in "
        "{:.1f} ms",
        index->grid.size(),
        index->Describe(),
        index->chance_rate,
        index->build_ms);
  }

  void Handle(const msg::LocalMap& m) {
    const std::uint64_t seq = m.header().seq();
    switch (tracker_.Observe(seq)) {
      case SequenceTracker::Verdict::kDuplicate:
      case SequenceTracker::Verdict::kStale:
        spdlog::warn("local map {}: repeated or older than {}; dropped", seq, last_seq_);
        return;
      case SequenceTracker::Verdict::kGap:
        spdlog::warn("local map {}: {} missing before it so far", seq, tracker_.missing());
        break;
      case SequenceTracker::Verdict::kNext:
        break;
    }
    const auto restarts = relocator_->stats().local_map_restarts;
    const std::optional<Estimate> estimate = relocator_->Process(reloc::FromIdl(m));
    if (relocator_->stats().local_map_restarts != restarts) {
      spdlog::warn(
          "viewpoint {}: a new local map {:016x} (the mapper started over): relocation "
          "starts over",
          seq,
          m.map_id());
    }
    if (!estimate) return;  // the tracker above already turned repeats away
    estimate_.Write(ToIdl(*estimate, options_.name), [] { return !ShutdownRequested(); });
    ++published_;
    last_seq_ = seq;
    acks_.Send(*run_.run_id(), seq);
    if (seq % 50 == 0 || estimate->state != last_state_) {
      spdlog::info(
          "viewpoint {}: {}, {} hypotheses, {} features, best {}/{}, robot at ({:.2f}, {:.2f}), "
          "{:.2f} ms",
          seq,
          ToString(estimate->state),
          estimate->hypotheses,
          estimate->features,
          estimate->best_inliers,
          estimate->best_scorings,
          estimate->robot_in_global.x(),
          estimate->robot_in_global.y(),
          estimate->compute_ms);
      last_state_ = estimate->state;
    }
  }

  void LogStats(const char* when) const {
    if (!relocator_) {
      spdlog::info("{}: no run", when);
      return;
    }
    const auto& s = relocator_->stats();
    spdlog::info(
        "{}: {} estimates published, {} hypotheses from {} triples, {} pairs scored; rejected: {}, "
        "{} duplicates, {} stale, {} missing local maps, {} non-finite "
        "features, {} vanished features, {} duplicate feature ids, {} maps refused, {} map parts "
        "refused; {} draws without an informative pair",
        when,
        published_,
        s.hypotheses,
        s.triples,
        s.pairs_scored,
        run_.Counts(),
        tracker_.duplicates(),
        tracker_.stale(),
        tracker_.missing(),
        s.non_finite_features,
        s.vanished_features,
        s.duplicate_feature_ids,
        maps_refused_,
        maps_.refused(),
        s.unscorable_draws);
  }

  const RelocatorNodeOptions& options_;
  dds::Wakeup wakeup_;
  dds::Participant participant_;
  dds::Reader<msg::RunInfoPubSubType> run_info_;
  dds::Reader<msg::GlobalMapPartPubSubType> global_map_;
  dds::Reader<msg::LocalMapPubSubType> local_map_;
  dds::Writer<msg::EstimatePubSubType> estimate_;
  dds::AckSender acks_;
  dds::RunFollower run_;
  std::optional<IncrementalRansac> relocator_;
  dds::MapAssembler maps_;
  std::vector<msg::LocalMap> early_local_;
  SequenceTracker tracker_{1};
  bool ready_sent_ = false;
  bool replay_early_ = false;
  std::uint64_t last_seq_ = 0;
  std::uint64_t published_ = 0;
  std::uint64_t maps_refused_ = 0;
  RelocationState last_state_ = RelocationState::kWaitingForMap;
  Clock::time_point run_start_ = Clock::now();
  std::optional<Clock::time_point> first_part_at_;  // of the map being put together
  ShutdownCallback on_shutdown_;
};

}  // namespace

int RunRelocatorNode(const RelocatorNodeOptions& options) {
  RelocatorNode node(options);
  return node.Run();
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
                 cli.node.name,
                 "Estimate key and lockstep consumer name (default: the scheme, e.g. hybrid)");
  app.add_option("--map-wait-s",
                 cli.node.map_wait_s,
                 "Send the ready ack without a global map after this long")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_flag("--exit-when-done",
               cli.node.exit_when_done,
               "Exit once the run's last viewpoint is processed");
  AddCommonOptions(app, cli.node.common);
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
  if (cli.node.name.empty()) cli.node.name = SchemeName(r->scheme());
}

}  // namespace reloc::relocator
