#include "reloc/seif/seif_node.h"

#include <spdlog/spdlog.h>

#include <chrono>

#include "FeaturesPubSubTypes.h"
#include "LocalMapPubSubTypes.h"
#include "OdometryPubSubTypes.h"
#include "RunInfoPubSubTypes.h"
#include "reloc/common/rng.h"
#include "reloc/common/scenario.h"
#include "reloc/common/viewpoint_pairer.h"
#include "reloc/node/ack_sender.h"
#include "reloc/node/convert.h"
#include "reloc/node/endpoints.h"
#include "reloc/node/health.h"
#include "reloc/node/pairing_counters.h"
#include "reloc/node/run_follower.h"
#include "reloc/node/shutdown.h"
#include "reloc/node/topics.h"
#include "reloc/seif/local_mapper.h"

namespace reloc::seif {
namespace {

using Clock = std::chrono::steady_clock;
using FeaturePairer = ViewpointPairer<Features>;

class SeifNode {
 public:
  explicit SeifNode(const SeifNodeOptions& options)
      : options_(options),
        participant_(options.stage.name, options.common.domain, DdsSettingsOf(options.common)),
        run_info_(participant_, topics::kRunInfo, dds::QosPreset::kLatched, &wakeup_),
        odometry_(participant_, topics::kOdometry, dds::QosPreset::kStream, &wakeup_),
        features_(participant_, topics::kFeatures, dds::QosPreset::kStream, &wakeup_),
        local_map_(
            participant_, topics::kLocalMap, dds::QosPreset::kStream, dds::kLocalMapWriterHistory),
        acks_(participant_, options.stage.name),
        mapper_(options.scenario.seif(), options.scenario.laser()),
        pairer_(options.stage.pair_timeout_s),
        on_shutdown_([this] { wakeup_.Notify(); }) {}

  int Run() {
    spdlog::info("seif '{}': {} active landmarks at most, association gate {}",
                 options_.stage.name,
                 options_.scenario.seif().max_active_landmarks(),
                 options_.scenario.seif().association_chi2());
    while (!ShutdownRequested()) {
      Poll();
      if (options_.stage.exit_when_done && Done()) {
        LogStats("done");
        acks_.WaitForAcknowledgments(std::chrono::milliseconds(2000));
        local_map_.WaitForAcknowledgments(std::chrono::milliseconds(2000));
        return 0;
      }
      Heartbeat();
      wakeup_.WaitFor(std::chrono::milliseconds(100));
    }
    LogStats("stopped");
    return 0;
  }

 private:
  double Now() const { return std::chrono::duration<double>(Clock::now() - start_).count(); }

  bool Done() const {
    return run_.run_id() && run_.viewpoint_count() > 0 &&
           pairer_.last_released() >= run_.viewpoint_count();
  }

  void Poll() {
    std::vector<msg::RunInfo> infos;
    run_info_.Take(&infos);
    for (const auto& info : infos) OnRunInfo(info);
    if (!run_.run_id()) return;  // samples wait in the readers until the run is known
    if (!ready_sent_ && odometry_.matched() > 0 && features_.matched() > 0) {
      acks_.Send(*run_.run_id(), 0);
      ready_sent_ = true;
    }
    std::vector<msg::Odometry> odometry;
    odometry_.Take(&odometry);
    for (const auto& o : odometry) {
      if (run_.Admit(o, &early_odometry_, "odometry")) AddOdometry(o);
    }
    std::vector<msg::Features> features;
    features_.Take(&features);
    for (const auto& f : features) {
      if (run_.Admit(f, &early_features_, "features")) AddFeatures(f);
    }
    for (const auto& viewpoint : pairer_.Release(Now())) Handle(viewpoint);
  }

  void OnRunInfo(const msg::RunInfo& info) {
    const bool replaces = run_.run_id().has_value();
    if (!run_.OnRunInfo(info)) return;
    if (replaces) LogStats("run replaced");  // what the run it replaces got and rejected
    mapper_ = LocalMapper(options_.scenario.seif(), options_.scenario.laser());
    map_id_ = NewRandomId();  // a new map: consumers start over on it
    pairer_.Reset();
    ready_sent_ = false;
    run_.Replay(&early_odometry_, [this](const msg::Odometry& o) { AddOdometry(o); });
    run_.Replay(&early_features_, [this](const msg::Features& f) { AddFeatures(f); });
  }

  void AddOdometry(const msg::Odometry& o) {
    pairing_.Count(pairer_.AddOdometry(FromIdl(o), Now()), "odometry", o.header().seq());
  }
  void AddFeatures(const msg::Features& f) {
    pairing_.Count(pairer_.AddObservation(FromIdl(f), Now()), "features", f.header().seq());
  }

  // Every viewpoint gets a local map, also one whose features or odometry never came: the
  // relocator and the evaluator see no gap, only a viewpoint that observed nothing.
  void Handle(const FeaturePairer::Paired& viewpoint) {
    LocalMapUpdate update;
    if (viewpoint.complete()) {
      update = mapper_.Process(*viewpoint.odometry, *viewpoint.observation);
    } else if (viewpoint.odometry) {
      ++features_missing_;
      spdlog::warn("viewpoint {}: features never arrived; the robot moved by odometry only",
                   viewpoint.seq);
      update = mapper_.Coast(*viewpoint.odometry);
    } else {
      ++odometry_missing_;
      spdlog::warn(
          "viewpoint {}: odometry never arrived; its features are dropped and the last step is "
          "predicted again with the lost-step noise",
          viewpoint.seq);
      StampedSeq stamp;
      stamp.seq = viewpoint.seq;
      if (viewpoint.observation) stamp = viewpoint.observation->stamp;
      update = mapper_.LoseStep(stamp);
    }
    LocalMap map = ToLocalMap(update);
    map.map_id = map_id_;
    local_map_.Write(ToIdl(map), [] { return !ShutdownRequested(); });
    ++published_;
    if (viewpoint.seq % 100 == 0) LogStats("progress");
    acks_.Send(*run_.run_id(), viewpoint.seq);
  }

  void LogStats(const char* when) const {
    const auto& s = mapper_.stats();
    spdlog::info(
        "{}: {} local maps published, {} landmarks; {} associations, {} landmarks created, {} "
        "provisional dropped, {} lost steps; rejected: {} returns, {} odometry, {}, "
        "{} duplicates, {} stale, {} reordered, {} features without odometry, {} "
        "odometry without features",
        when,
        published_,
        mapper_.filter().landmark_count(),
        s.associations,
        s.landmarks_created,
        s.provisional_dropped,
        s.lost_steps,
        s.rejected_returns,
        s.rejected_odometry,
        run_.Counts(),
        pairing_.duplicates,
        pairing_.stale,
        pairing_.reordered,
        odometry_missing_,
        features_missing_);
  }

  const SeifNodeOptions& options_;
  const Clock::time_point start_ = Clock::now();
  dds::Wakeup wakeup_;
  dds::Participant participant_;
  dds::Reader<msg::RunInfoPubSubType> run_info_;
  dds::Reader<msg::OdometryPubSubType> odometry_;
  dds::Reader<msg::FeaturesPubSubType> features_;
  dds::Writer<msg::LocalMapPubSubType> local_map_;
  dds::AckSender acks_;
  LocalMapper mapper_;
  std::uint64_t map_id_ = NewRandomId();  // new whenever this process starts a map
  FeaturePairer pairer_;
  ShutdownCallback on_shutdown_;
  dds::RunFollower run_;
  bool ready_sent_ = false;
  std::vector<msg::Odometry> early_odometry_;
  std::vector<msg::Features> early_features_;
  std::uint64_t published_ = 0;
  PairingCounters pairing_;
  std::uint64_t odometry_missing_ = 0;
  std::uint64_t features_missing_ = 0;
};

}  // namespace

int RunSeifNode(const SeifNodeOptions& options) {
  SeifNode node(options);
  return node.Run();
}

void AddSeifOptions(CLI::App& app, SeifCli& cli) {
  AddScenarioOptions(app, cli.scenario, " for the seif and laser sections");
  AddStageOptions(app, cli.node.stage);
  AddCommonOptions(app, cli.node.common);
}

void ApplySeifOptions(SeifCli& cli) { cli.node.scenario = cli.scenario.Load(); }

}  // namespace reloc::seif
