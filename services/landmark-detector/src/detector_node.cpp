#include "reloc/detector/detector_node.h"

#include <spdlog/spdlog.h>

#include <chrono>

#include "FeaturesPubSubTypes.h"
#include "OdometryPubSubTypes.h"
#include "RunInfoPubSubTypes.h"
#include "ScanPubSubTypes.h"
#include "reloc/common/viewpoint_pairer.h"
#include "reloc/detector/detector.h"
#include "reloc/node/ack_sender.h"
#include "reloc/node/convert.h"
#include "reloc/node/endpoints.h"
#include "reloc/node/health.h"
#include "reloc/node/pairing_counters.h"
#include "reloc/node/run_follower.h"
#include "reloc/node/shutdown.h"
#include "reloc/node/topics.h"

namespace reloc::detector {
namespace {

using Clock = std::chrono::steady_clock;
using ScanPairer = ViewpointPairer<Scan>;

struct NodeCounters {
  std::uint64_t scans_without_odometry = 0;
  std::uint64_t odometry_without_scan = 0;
  std::uint64_t published = 0;
};

class DetectorNode {
 public:
  explicit DetectorNode(const DetectorNodeOptions& options)
      : options_(options),
        participant_(options.stage.name, options.common.domain, DdsSettingsOf(options.common)),
        run_info_(participant_, topics::kRunInfo, dds::QosPreset::kLatched, &wakeup_),
        odometry_(participant_, topics::kOdometry, dds::QosPreset::kStream, &wakeup_),
        scan_(participant_, topics::kScan, dds::QosPreset::kStream, &wakeup_),
        features_(participant_, topics::kFeatures, dds::QosPreset::kStream),
        acks_(participant_, options.stage.name),
        detector_(options.scenario.detector(), options.scenario.laser()),
        pairer_(options.stage.pair_timeout_s),
        on_shutdown_([this] { wakeup_.Notify(); }) {}

  int Run() {
    spdlog::info(
        "landmark-detector '{}': min_sightings {}, speed threshold {} m/s, gating {} m, "
        "track lifetime {} viewpoints",
        options_.stage.name,
        options_.scenario.detector().min_sightings(),
        options_.scenario.detector().speed_threshold_mps(),
        options_.scenario.detector().gating_distance_m(),
        options_.scenario.detector().track_lifetime_viewpoints());
    while (!ShutdownRequested()) {
      Poll();
      if (options_.stage.exit_when_done && Done()) {
        LogStats("done");
        acks_.WaitForAcknowledgments(std::chrono::milliseconds(2000));
        features_.WaitForAcknowledgments(std::chrono::milliseconds(2000));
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
    MaybeSendReady();

    std::vector<msg::Odometry> odometry;
    odometry_.Take(&odometry);
    for (const auto& o : odometry) {
      if (run_.Admit(o, &early_odometry_, "odometry")) AddOdometry(o);
    }
    std::vector<msg::Scan> scans;
    scan_.Take(&scans);
    for (const auto& s : scans) {
      if (run_.Admit(s, &early_scans_, "scan")) AddScan(s);
    }
    for (const auto& viewpoint : pairer_.Release(Now())) Handle(viewpoint);
  }

  void OnRunInfo(const msg::RunInfo& info) {
    const bool replaces = run_.run_id().has_value();
    if (!run_.OnRunInfo(info)) return;
    if (replaces) LogStats("run replaced");  // what the run it replaces got and rejected
    detector_.Reset();
    pairer_.Reset();
    ready_sent_ = false;
    run_.Replay(&early_odometry_, [this](const msg::Odometry& o) { AddOdometry(o); });
    run_.Replay(&early_scans_, [this](const msg::Scan& s) { AddScan(s); });
  }

  void AddOdometry(const msg::Odometry& o) {
    pairing_.Count(pairer_.AddOdometry(FromIdl(o), Now()), "odometry", o.header().seq());
  }
  void AddScan(const msg::Scan& s) {
    pairing_.Count(pairer_.AddObservation(FromIdl(s), Now()), "scan", s.header().seq());
  }

  // Ready (ack 0) only once both inputs are matched: otherwise a lockstep source could start while
  // one stream is still being discovered, and its first viewpoint would wait out pair_timeout_s.
  void MaybeSendReady() {
    if (ready_sent_ || odometry_.matched() == 0 || scan_.matched() == 0) return;
    SendAck(0);
    ready_sent_ = true;
  }

  void Handle(const ScanPairer::Paired& viewpoint) {
    if (viewpoint.complete()) {
      const Detection detection = detector_.Process(*viewpoint.odometry, *viewpoint.observation);
      if (detection.rejected > 0) {
        spdlog::warn("scan seq {}: {} invalid return(s) rejected (NaN, infinite or out of range)",
                     viewpoint.seq,
                     detection.rejected);
      }
      Features features;
      features.stamp = viewpoint.observation->stamp;
      features.max_range_m = viewpoint.observation->max_range_m;
      for (const std::size_t i : detection.static_indices) {
        features.returns.push_back(viewpoint.observation->returns[i]);
        features.scan_indices.push_back(static_cast<std::uint32_t>(i));
      }
      features_.Write(ToIdl(features), [] { return !ShutdownRequested(); });
      ++counters_.published;
      spdlog::debug("viewpoint {}: {} static, {} moving, {} held",
                    viewpoint.seq,
                    detection.static_indices.size(),
                    detection.moving,
                    detection.held);
      if (viewpoint.seq % 100 == 0) LogStats("progress");
    } else if (viewpoint.odometry) {
      ++counters_.odometry_without_scan;
      spdlog::warn("viewpoint {}: scan never arrived; tracks moved by its odometry only",
                   viewpoint.seq);
      detector_.Coast(*viewpoint.odometry);
    } else {
      ++counters_.scans_without_odometry;
      spdlog::warn("viewpoint {}: odometry never arrived; scan dropped and tracks reset",
                   viewpoint.seq);
      detector_.Reset();
    }
    SendAck(viewpoint.seq);
  }

  void SendAck(std::uint64_t seq) { acks_.Send(*run_.run_id(), seq); }

  void LogStats(const char* when) const {
    const auto& s = detector_.stats();
    spdlog::info(
        "{}: {} viewpoints published; returns {} -> static {}, moving {}, held {}; "
        "rejected: {} non-finite, {} out of range, {} bad odometry, {} empty scans, {}; "
        "{} duplicates, {} stale, {} reordered, {} scans without odometry, {} odometry "
        "without scan; {} samples of an unannounced run waiting",
        when,
        counters_.published,
        s.returns,
        s.emitted,
        s.moving,
        s.held,
        s.rejected_nonfinite,
        s.rejected_range,
        s.rejected_odometry,
        s.empty_scans,
        run_.Counts(),
        pairing_.duplicates,
        pairing_.stale,
        pairing_.reordered,
        counters_.scans_without_odometry,
        counters_.odometry_without_scan,
        early_odometry_.size() + early_scans_.size());
  }

  const DetectorNodeOptions& options_;
  const Clock::time_point start_ = Clock::now();
  dds::Wakeup wakeup_;
  dds::Participant participant_;
  dds::Reader<msg::RunInfoPubSubType> run_info_;
  dds::Reader<msg::OdometryPubSubType> odometry_;
  dds::Reader<msg::ScanPubSubType> scan_;
  dds::Writer<msg::FeaturesPubSubType> features_;
  dds::AckSender acks_;
  LandmarkDetector detector_;
  ScanPairer pairer_;
  ShutdownCallback on_shutdown_;
  dds::RunFollower run_;
  bool ready_sent_ = false;
  std::vector<msg::Odometry> early_odometry_;
  std::vector<msg::Scan> early_scans_;
  NodeCounters counters_;
  PairingCounters pairing_;
};

}  // namespace

int RunDetectorNode(const DetectorNodeOptions& options) {
  DetectorNode node(options);
  return node.Run();
}

}  // namespace reloc::detector
