#pragma once
// The skeleton of a paired stage (the landmark-detector, SEIF): odometry and one observation
// stream in, paired by viewpoint (ViewpointPairer); one output stream out; lockstep
// acknowledgements. It owns the participant and the endpoints, follows the newest run (samples of
// a run not announced yet are kept and replayed once it is), sends ready (ack 0) once both inputs
// are matched and each viewpoint's ack once it is handled, refreshes the health file, logs its
// statistics (every 100 viewpoints, at the end, when a run replaces another) and, with
// --exit-when-done, returns once the run's last viewpoint is handled and acknowledged.
//
// A stage supplies a PairedCore: what one viewpoint makes, and the core's statistics. The
// skeleton counts the viewpoints that lacked a half; the core says what it did about them.

#include <spdlog/spdlog.h>

#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "OdometryPubSubTypes.h"
#include "RunInfoPubSubTypes.h"
#include "reloc/common/viewpoint_pairer.h"
#include "reloc/node/ack_sender.h"
#include "reloc/node/cli.h"
#include "reloc/node/convert.h"
#include "reloc/node/endpoints.h"
#include "reloc/node/health.h"
#include "reloc/node/pairing_counters.h"
#include "reloc/node/run_follower.h"
#include "reloc/node/shutdown.h"
#include "reloc/node/stage_loop.h"
#include "reloc/node/topics.h"

namespace reloc::dds {

template <class Observation, class Output>
class PairedCore {
 public:
  using Paired = typename ViewpointPairer<Observation>::Paired;
  virtual ~PairedCore() = default;
  // A new run starts: forget the last one.
  virtual void Reset() = 0;
  // One released viewpoint: both halves, or one of them after pair_timeout_s without the other.
  // Returns what to publish for it, if anything.
  virtual std::optional<Output> Handle(const Paired& viewpoint) = 0;
  // The core's part of the statistics line, e.g. "returns 10 -> static 8; rejected: 0 empty".
  virtual std::string Stats() const = 0;
};

// What a paired stage reads and writes besides odometry.
struct PairedStageStreams {
  const char* observation;   // topic (and the stream's name in messages), e.g. topics::kScan
  const char* observations;  // what the statistics call them: "scans", "features"
  const char* output;        // topic, e.g. topics::kFeatures
  const char* outputs;       // what the statistics call the outputs: "viewpoints", "local maps"
  int output_history = kStreamWriterHistory;  // samples the output writer keeps
};

template <class ObservationPubSub, class Observation, class OutputPubSub>
class PairedStage {
 public:
  using ObservationMsg = typename ObservationPubSub::type;
  using Core = PairedCore<Observation, typename OutputPubSub::type>;
  using Paired = typename Core::Paired;

  PairedStage(const StageOptions& stage,
              const CommonOptions& common,
              const PairedStageStreams& streams,
              Core* core)
      : stage_(stage),
        streams_(streams),
        core_(core),
        participant_(stage.name, common.domain, DdsSettingsOf(common)),
        run_info_(participant_, topics::kRunInfo, QosPreset::kLatched, &wakeup_),
        odometry_(participant_, topics::kOdometry, QosPreset::kStream, &wakeup_),
        observation_(participant_, streams.observation, QosPreset::kStream, &wakeup_),
        output_(participant_, streams.output, QosPreset::kStream, streams.output_history),
        acks_(participant_, stage.name),
        pairer_(stage.pair_timeout_s),
        on_shutdown_([this] { wakeup_.Notify(); }) {}

  int Run() {
    return RunStageLoop(wakeup_,
                        stage_.exit_when_done,
                        {[this] { Poll(); },
                         [this] { return Done(); },
                         [this](const char* when) { LogStats(when); },
                         [this] {
                           acks_.WaitForAcknowledgments(std::chrono::milliseconds(2000));
                           output_.WaitForAcknowledgments(std::chrono::milliseconds(2000));
                         }});
  }

 private:
  using Clock = std::chrono::steady_clock;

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
    std::vector<ObservationMsg> observations;
    observation_.Take(&observations);
    for (const auto& s : observations) {
      if (run_.Admit(s, &early_observations_, streams_.observation)) AddObservation(s);
    }
    for (const auto& viewpoint : pairer_.Release(Now())) Handle(viewpoint);
  }

  void OnRunInfo(const msg::RunInfo& info) {
    const bool replaces = run_.run_id().has_value();
    if (!run_.OnRunInfo(info)) return;
    if (replaces) LogStats("run replaced");  // what the run it replaces got and rejected
    core_->Reset();
    pairer_.Reset();
    ready_sent_ = false;
    run_.Replay(&early_odometry_, [this](const msg::Odometry& o) { AddOdometry(o); });
    run_.Replay(&early_observations_, [this](const ObservationMsg& s) { AddObservation(s); });
  }

  void AddOdometry(const msg::Odometry& o) {
    pairing_.Count(pairer_.AddOdometry(FromIdl(o), Now()), "odometry", o.header().seq());
  }
  void AddObservation(const ObservationMsg& s) {
    pairing_.Count(
        pairer_.AddObservation(FromIdl(s), Now()), streams_.observation, s.header().seq());
  }

  // Ready only once both inputs are matched: otherwise a lockstep source could start while one
  // stream is still being discovered, and its first viewpoint would wait out pair_timeout_s.
  void MaybeSendReady() {
    if (ready_sent_ || odometry_.matched() == 0 || observation_.matched() == 0) return;
    acks_.Send(*run_.run_id(), 0);
    ready_sent_ = true;
  }

  void Handle(const Paired& viewpoint) {
    if (!viewpoint.complete()) ++(viewpoint.odometry ? without_observation_ : without_odometry_);
    if (const auto output = core_->Handle(viewpoint)) {
      output_.Write(*output, [] { return !ShutdownRequested(); });
      ++published_;
    }
    if (viewpoint.seq % 100 == 0) LogStats("progress");
    acks_.Send(*run_.run_id(), viewpoint.seq);
  }

  void LogStats(const char* when) const {
    spdlog::info(
        "{}: {} {} published; {}, {}; {} duplicates, {} stale, {} reordered, {} {} without "
        "odometry, {} odometry without {}; {} samples of an unannounced run waiting",
        when,
        published_,
        streams_.outputs,
        core_->Stats(),
        run_.Counts(),
        pairing_.duplicates,
        pairing_.stale,
        pairing_.reordered,
        without_odometry_,
        streams_.observations,
        without_observation_,
        streams_.observation,
        early_odometry_.size() + early_observations_.size());
  }

  const StageOptions& stage_;
  const PairedStageStreams streams_;
  Core* const core_;
  const Clock::time_point start_ = Clock::now();
  Wakeup wakeup_;
  Participant participant_;
  Reader<msg::RunInfoPubSubType> run_info_;
  Reader<msg::OdometryPubSubType> odometry_;
  Reader<ObservationPubSub> observation_;
  Writer<OutputPubSub> output_;
  AckSender acks_;
  ViewpointPairer<Observation> pairer_;
  ShutdownCallback on_shutdown_;
  RunFollower run_;
  bool ready_sent_ = false;
  std::vector<msg::Odometry> early_odometry_;
  std::vector<ObservationMsg> early_observations_;
  PairingCounters pairing_;
  std::uint64_t published_ = 0;
  std::uint64_t without_odometry_ = 0;     // viewpoints whose odometry never came
  std::uint64_t without_observation_ = 0;  // ...whose observation never came
};

}  // namespace reloc::dds
