#pragma once
// The skeleton of a paired stage (the landmark-detector, SEIF): odometry and one observation
// stream in, paired by robot and viewpoint (a ViewpointPairer per robot); one output stream out;
// lockstep acknowledgements. It owns the participant and the endpoints, follows the newest run
// (samples of a run not announced yet are kept and replayed once it is), sends ready (ack 0) once
// both inputs are matched and each viewpoint's ack once it is handled, refreshes the health file,
// logs its statistics (every 100 viewpoints of a robot, at the end, when a run replaces another;
// one line per robot) and, with --exit-when-done, returns once every robot's last viewpoint is
// handled and acknowledged.
//
// A stage supplies a PairedCore per robot of the run (each robot's state is its own): what one
// viewpoint makes, and the core's statistics. The skeleton counts the viewpoints that lacked a
// half; the core says what it did about them.
//
// Scaled out (StageOptions::instance): the stage's instances share the robots
// (instance_group.h); every instance pairs every robot's viewpoints, and only the robot's owner
// hands them to a core. A robot taken over from an instance that left gets a fresh core, which
// starts on the newest viewpoint paired (handled and acknowledged at once: the instance that had
// it may have died before acknowledging it); for SEIF that is a new map.

#include <spdlog/spdlog.h>

#include <chrono>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "KeyframeRequestPubSubTypes.h"
#include "OdometryPubSubTypes.h"
#include "RunInfoPubSubTypes.h"
#include "reloc/common/viewpoint_pairer.h"
#include "reloc/node/ack_sender.h"
#include "reloc/node/cli.h"
#include "reloc/node/convert.h"
#include "reloc/node/endpoints.h"
#include "reloc/node/health.h"
#include "reloc/node/instance_group.h"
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
  // One released viewpoint: both halves, or one of them after pair_timeout_s without the other.
  // Returns what to publish for it, if anything.
  virtual std::optional<Output> Handle(const Paired& viewpoint) = 0;
  // The core's part of the statistics line, e.g. "returns 10 -> static 8; rejected: 0 empty".
  virtual std::string Stats() const = 0;
  // A consumer asked for the next output whole (PairedStageStreams::keyframe_requests: SEIF's
  // local map as a keyframe, idl/KeyframeRequest.idl).
  virtual void RequestWhole() {}
};

// What a paired stage reads and writes besides odometry.
struct PairedStageStreams {
  const char* observation;   // topic (and the stream's name in messages), e.g. topics::kScan
  const char* observations;  // what the statistics call them: "scans", "features"
  const char* output;        // topic, e.g. topics::kFeatures
  const char* outputs;       // what the statistics call the outputs: "viewpoints", "local maps"
  int output_history = kStreamWriterHistory;  // samples the output writer keeps
  // It reads keyframe_request and hands each request for a robot it handles to that robot's core.
  bool keyframe_requests = false;
};

template <class ObservationPubSub, class Observation, class OutputPubSub>
class PairedStage {
 public:
  using ObservationMsg = typename ObservationPubSub::type;
  using Core = PairedCore<Observation, typename OutputPubSub::type>;
  using Paired = typename Core::Paired;
  // A fresh core for one robot of a new run.
  using CoreFactory = std::function<std::unique_ptr<Core>(std::uint32_t robot)>;

  PairedStage(const StageOptions& stage,
              const CommonOptions& common,
              const PairedStageStreams& streams,
              CoreFactory make_core)
      : stage_(stage),
        streams_(streams),
        make_core_(std::move(make_core)),
        participant_(stage.name, common.domain, DdsSettingsOf(common)),
        run_info_(participant_, topics::kRunInfo, QosPreset::kLatched, &wakeup_),
        odometry_(participant_, topics::kOdometry, QosPreset::kStream, &wakeup_),
        observation_(participant_, streams.observation, QosPreset::kStream, &wakeup_),
        output_(participant_, streams.output, QosPreset::kStream, streams.output_history),
        acks_(participant_, stage.name),
        group_(participant_, stage.name, stage.instance, &wakeup_),
        on_shutdown_([this] { wakeup_.Notify(); }) {
    if (streams.keyframe_requests) {
      requests_ = std::make_unique<Reader<msg::KeyframeRequestPubSubType>>(
          participant_, topics::kKeyframeRequest, QosPreset::kStream, &wakeup_);
    }
  }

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

  // One robot's state: its core, its pairer and what they did.
  struct Lane {
    Lane(std::unique_ptr<Core> c, double pair_timeout_s)
        : core(std::move(c)), pairer(pair_timeout_s) {}
    std::unique_ptr<Core> core;
    ViewpointPairer<Observation> pairer;
    PairingCounters pairing;
    bool owned = true;             // this instance handles the robot (scaled out: one does)
    std::optional<Paired> latest;  // not owned: the newest viewpoint paired, for a take-over
    std::uint64_t handled = 0;     // the last viewpoint handled here
    std::uint64_t published = 0;
    std::uint64_t without_odometry = 0;     // viewpoints whose odometry never came
    std::uint64_t without_observation = 0;  // ...whose observation never came
  };

  double Now() const { return std::chrono::duration<double>(Clock::now() - start_).count(); }

  bool Done() const {
    if (!run_.run_id() || lanes_.empty()) return false;
    // Scaled out: another instance handles some robots; the source says when all is done.
    if (group_.scaled()) return run_.finished();
    // A robot's count as the source last gave it (a finished run may have ended one early).
    for (const auto& [robot, lane] : lanes_) {
      const std::uint32_t count = run_.robots().at(robot);
      if (count == 0 || lane.pairer.last_released() < count) return false;
    }
    return true;
  }

  void Poll() {
    if (group_.Poll()) OnMembersChanged();
    std::vector<msg::RunInfo> infos;
    run_info_.Take(&infos);
    for (const auto& info : infos) OnRunInfo(info);
    if (!run_.run_id()) return;  // samples wait in the readers until the run is known
    MaybeSendReady();
    TakeRequests();  // before the viewpoints: a request is for the next output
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
    for (auto& [robot, lane] : lanes_) {
      for (auto& viewpoint : lane.pairer.Release(Now())) {
        if (lane.owned) {
          Handle(robot, lane, viewpoint);
        } else {
          lane.latest = std::move(viewpoint);
        }
      }
    }
  }

  // Requests for a robot's next output whole: its core's, if this instance handles the robot
  // (another instance's otherwise); one of another run or robot is counted and dropped.
  void TakeRequests() {
    if (!requests_) return;
    std::vector<msg::KeyframeRequest> requests;
    requests_->Take(&requests);
    for (const auto& r : requests) {
      const auto lane = lanes_.find(r.header().robot());
      if (!run_.run_id() || r.header().run_id() != *run_.run_id() || lane == lanes_.end()) {
        if (requests_refused_++ == 0) {
          spdlog::warn(
              "a request of '{}' for robot {} of run {:016x}: not a robot of this run "
              "(further ones counted)",
              r.consumer(),
              r.header().robot(),
              r.header().run_id());
        }
        continue;
      }
      if (!lane->second.owned) continue;
      lane->second.core->RequestWhole();
      spdlog::info("{}'{}' could not use {} {}: the next one goes out whole",
                   run_.RobotPrefix(lane->first),
                   r.consumer(),
                   streams_.output,
                   r.header().seq());
    }
  }

  // The live instances of this stage changed: robots move to or from this one.
  void OnMembersChanged(const char* when = "instances changed") {
    if (!run_.run_id()) return;
    group_.Share(
        when, *run_.run_id(), lanes_, [this](auto robot, Lane& lane) { TakeOver(robot, lane); });
  }

  void TakeOver(std::uint32_t robot, Lane& lane) {
    ++taken_over_;
    lane.core = make_core_(robot);
    lane.owned = true;
    if (!lane.latest || lane.latest->seq <= lane.handled || !ready_sent_) {
      spdlog::info("robot {}: taken over, from its next viewpoint", robot);
      return;
    }
    const Paired latest = std::move(*lane.latest);
    lane.latest.reset();
    spdlog::info("robot {}: taken over at viewpoint {}", robot, latest.seq);
    Handle(robot, lane, latest);
  }

  void OnRunInfo(const msg::RunInfo& info) {
    const bool replaces = run_.run_id().has_value();
    if (!run_.OnRunInfo(info)) return;
    if (replaces) LogStats("run replaced");  // what the run it replaces got and rejected
    lanes_.clear();
    for (const auto& robot : run_.robots()) {
      lanes_.try_emplace(robot.first, make_core_(robot.first), stage_.pair_timeout_s);
    }
    if (group_.scaled()) {
      group_.Share("run begins", *run_.run_id(), lanes_, [](auto, Lane&) {});
    }
    ready_sent_ = false;
    run_.Replay(&early_odometry_, [this](const msg::Odometry& o) { AddOdometry(o); });
    run_.Replay(&early_observations_, [this](const ObservationMsg& s) { AddObservation(s); });
  }

  // Admitted samples are of a robot of the run: it has a lane.
  void AddOdometry(const msg::Odometry& o) {
    auto& lane = lanes_.at(o.header().robot());
    lane.pairing.Count(lane.pairer.AddOdometry(FromIdl(o), Now()), "odometry", o.header().seq());
  }
  void AddObservation(const ObservationMsg& s) {
    auto& lane = lanes_.at(s.header().robot());
    lane.pairing.Count(
        lane.pairer.AddObservation(FromIdl(s), Now()), streams_.observation, s.header().seq());
  }

  // Ready only once both inputs are matched: otherwise a lockstep source could start while one
  // stream is still being discovered, and its first viewpoint would wait out pair_timeout_s.
  void MaybeSendReady() {
    if (ready_sent_ || odometry_.matched() == 0 || observation_.matched() == 0 ||
        group_.size() < stage_.members) {
      return;
    }
    // What this instance handles as the run starts (its run_info may have come before the other
    // instances were heard).
    if (group_.scaled()) OnMembersChanged("ready");
    acks_.SendReady(*run_.run_id());
    ready_sent_ = true;
  }

  void Handle(std::uint32_t robot, Lane& lane, const Paired& viewpoint) {
    group_.Beat();
    if (!viewpoint.complete()) {
      ++(viewpoint.odometry ? lane.without_observation : lane.without_odometry);
    }
    if (const auto output = lane.core->Handle(viewpoint)) {
      output_.Write(*output, [] { return !ShutdownRequested(); });
      ++lane.published;
    }
    lane.handled = viewpoint.seq;
    if (viewpoint.seq % 100 == 0) LogStats("progress", robot);
    acks_.Send(*run_.run_id(), robot, viewpoint.seq);
  }

  // One line per robot (only `only`'s when given).
  void LogStats(const char* when, std::optional<std::uint32_t> only = std::nullopt) const {
    if (lanes_.empty()) {
      spdlog::info("{}: no run; {}", when, run_.Counts());
      return;
    }
    if (group_.scaled() && !only) {
      spdlog::info("{}: instances {}; {} robots taken over, {} claimed by another instance too",
                   when,
                   group_.Members(),
                   taken_over_,
                   group_.contested());
    }
    for (const auto& [robot, lane] : lanes_) {
      if (only && robot != *only) continue;
      if (group_.scaled() && lane.published == 0 && !lane.owned) continue;
      spdlog::info(
          "{}: {}{} {} published; {}, {}; {} duplicates, {} stale, {} reordered, {} {} without "
          "odometry, {} odometry without {}; {} samples of an unannounced run waiting",
          when,
          run_.RobotPrefix(robot),
          lane.published,
          streams_.outputs,
          lane.core->Stats(),
          run_.Counts(),
          lane.pairing.duplicates,
          lane.pairing.stale,
          lane.pairing.reordered,
          lane.without_odometry,
          streams_.observations,
          lane.without_observation,
          streams_.observation,
          early_odometry_.size() + early_observations_.size());
    }
  }

  const StageOptions& stage_;
  const PairedStageStreams streams_;
  const CoreFactory make_core_;
  const Clock::time_point start_ = Clock::now();
  Wakeup wakeup_;
  Participant participant_;
  Reader<msg::RunInfoPubSubType> run_info_;
  Reader<msg::OdometryPubSubType> odometry_;
  Reader<ObservationPubSub> observation_;
  Writer<OutputPubSub> output_;
  AckSender acks_;
  InstanceGroup group_;
  ShutdownCallback on_shutdown_;
  std::unique_ptr<Reader<msg::KeyframeRequestPubSubType>> requests_;
  std::uint64_t requests_refused_ = 0;
  RunFollower run_;
  std::uint64_t taken_over_ = 0;
  std::map<std::uint32_t, Lane> lanes_;  // by robot, for the current run
  bool ready_sent_ = false;
  std::vector<msg::Odometry> early_odometry_;
  std::vector<ObservationMsg> early_observations_;
};

}  // namespace reloc::dds
