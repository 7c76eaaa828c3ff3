#include "reloc/node/relocator_stage.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <map>
#include <memory>
#include <vector>

#include "EstimatePubSubTypes.h"
#include "GlobalMapPubSubTypes.h"
#include "LocalMapPubSubTypes.h"
#include "RunInfoPubSubTypes.h"
#include "reloc/common/local_map_delta.h"
#include "reloc/common/sequence.h"
#include "reloc/node/ack_sender.h"
#include "reloc/node/convert.h"
#include "reloc/node/endpoints.h"
#include "reloc/node/health.h"
#include "reloc/node/instance_group.h"
#include "reloc/node/keyframe_request.h"
#include "reloc/node/map_parts.h"
#include "reloc/node/run_follower.h"
#include "reloc/node/shutdown.h"
#include "reloc/node/stage_loop.h"
#include "reloc/node/topics.h"

namespace reloc::dds {
namespace {

using Clock = std::chrono::steady_clock;

double SecondsSince(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

class RelocatorStage {
 public:
  RelocatorStage(const RelocatorStageOptions& options, RelocatorCoreFactory make_core)
      : options_(options),
        make_core_(std::move(make_core)),
        participant_(options.name, options.common.domain, DdsSettingsOf(options.common)),
        run_info_(participant_, topics::kRunInfo, QosPreset::kLatched, &wakeup_),
        global_map_(participant_, topics::kGlobalMap, QosPreset::kLatched, &wakeup_),
        local_map_(participant_, topics::kLocalMap, QosPreset::kStream, &wakeup_),
        estimate_(participant_, topics::kEstimate, QosPreset::kStream),
        keyframes_(participant_, options.name),
        acks_(participant_, options.name),
        group_(participant_, options.name, options.instance, &wakeup_),
        on_shutdown_([this] { wakeup_.Notify(); }) {}

  int Run() {
    return RunStageLoop(wakeup_,
                        options_.exit_when_done,
                        {[this] { Poll(); },
                         [this] { return Done(); },
                         [this](const char* when) { LogStats(when); },
                         [this] {
                           acks_.WaitForAcknowledgments(std::chrono::milliseconds(2000));
                           estimate_.WaitForAcknowledgments(std::chrono::milliseconds(2000));
                         }});
  }

 private:
  // One robot's relocation: its core, and the local maps it has had.
  struct Lane {
    std::unique_ptr<RelocatorCore> core;
    SequenceTracker tracker{1};
    LocalMapDecoder decoder;
    // This instance relocates the robot (a stage scaled out shares them). Not owned, its local
    // maps are still decoded (the decoder holds the newest, for a take-over), not relocated.
    bool owned = true;
    std::uint64_t last_seq = 0;
    std::uint64_t published = 0;
    std::uint64_t undecoded = 0;  // local maps that were deltas on a map not held
    RelocationState last_state = RelocationState::kWaitingForMap;
  };

  bool Done() const {
    if (!run_.run_id() || lanes_.empty()) return false;
    // Scaled out: another instance relocates some robots; the source says when all is done.
    if (group_.scaled()) return run_.finished();
    for (const auto& [robot, lane] : lanes_) {
      // The robot's count as the source last gave it (a finished run may end one early).
      const std::uint32_t count = run_.robots().at(robot);
      if (count == 0 || lane.last_seq < count) return false;
    }
    return true;
  }

  bool HasMap() const {
    return !lanes_.empty() && std::all_of(lanes_.begin(), lanes_.end(), [](const auto& l) {
      return l.second.core->has_map();
    });
  }

  void Poll() {
    if (group_.Poll()) OnMembersChanged();
    std::vector<msg::RunInfo> infos;
    run_info_.Take(&infos);
    for (const auto& info : infos) OnRunInfo(info);
    std::vector<msg::GlobalMapPart> parts;
    global_map_.Take(&parts);
    for (const auto& part : parts) OnMapPart(part);
    if (!run_.run_id()) return;  // local maps wait in the reader until the run is known
    if (!ready_sent_ && local_map_.matched() > 0 && group_.size() >= options_.members) {
      const double waited = SecondsSince(run_start_);
      const bool has_map = HasMap();
      if (has_map || waited >= options_.map_wait_s) {
        if (!has_map) {
          spdlog::warn(
              "no usable global map after {:.1f} s: estimates say waiting-for-map until one "
              "arrives",
              waited);
        }
        // What this instance handles as the run starts (its run_info may have come before the
        // other instances were heard).
        if (group_.scaled()) OnMembersChanged("ready");
        acks_.SendReady(*run_.run_id());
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
    lanes_.clear();
    map_.reset();
    seed_ = info.seed();
    for (const auto& robot_run : run_.robots()) {
      const std::uint32_t robot = robot_run.first;
      Lane& lane = lanes_[robot];
      lane.core = make_core_(robot);
      lane.core->Reset(seed_);
    }
    if (group_.scaled()) {
      group_.Share("run begins", *run_.run_id(), lanes_, [](auto, Lane&) {});
    }
    ready_sent_ = false;
    replay_early_ = true;
    run_start_ = Clock::now();
    if (auto map = maps_.TakeWhole(*run_.run_id())) ApplyMap(*map);
  }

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

  // Every robot's relocator gets the run's map (the robots share it).
  void ApplyMap(const GlobalMap& map) {
    spdlog::info(
        "global map whole: {} landmarks, {:.2f} s after its first part came, {:.2f} s after the "
        "run began",
        map.landmarks.size(),
        first_part_at_ ? SecondsSince(*first_part_at_) : 0.0,
        SecondsSince(run_start_));
    first_part_at_.reset();
    std::string why;
    bool refused = false;
    for (auto& [robot, lane] : lanes_) {
      if (!lane.core->SetGlobalMap(map, &why)) refused = true;
      group_.Beat();
    }
    if (!refused && group_.scaled()) map_ = map;  // for a robot taken over later
    if (refused) {
      ++maps_refused_;
      spdlog::warn("global map refused ({} landmarks): {}; waiting for a usable one",
                   map.landmarks.size(),
                   why);
    }
  }

  // An admitted local map is of a robot of the run: it has a lane.
  void Handle(const msg::LocalMap& m) {
    group_.Beat();
    const std::uint32_t robot = m.header().robot();
    Lane& lane = lanes_.at(robot);
    const std::uint64_t seq = m.header().seq();
    // Every map goes through the decoder, also one dropped below as repeated or older: a
    // restarted SEIF replays its new map's first viewpoints, and the deltas after them need them.
    LocalMap whole;
    const auto decoded = lane.decoder.Apply(FromIdl(m), DeltaOf(m), lane.owned ? &whole : nullptr);
    // A map it cannot use: SEIF is asked for the robot's next one whole.
    if (LocalMapDecoder::Whole(decoded)) {
      keyframes_.Used(robot);
    } else {
      keyframes_.CannotUse(m);
    }
    switch (lane.tracker.Observe(seq)) {
      case SequenceTracker::Verdict::kDuplicate:
      case SequenceTracker::Verdict::kStale:
        spdlog::warn("{}local map {}: repeated or older than {}; dropped",
                     run_.RobotPrefix(robot),
                     seq,
                     lane.last_seq);
        return;
      case SequenceTracker::Verdict::kGap:
        spdlog::warn("{}local map {}: {} missing before it so far",
                     run_.RobotPrefix(robot),
                     seq,
                     lane.tracker.missing());
        break;
      case SequenceTracker::Verdict::kNext:
        break;
    }
    if (!lane.owned) return;  // another instance relocates this robot
    if (!LocalMapDecoder::Whole(decoded)) {
      // A delta on a map not held (joined late, a map lost): this viewpoint's estimate says
      // no-hypothesis, so that every consumer still gets one, until a whole map comes.
      if (lane.undecoded++ == 0) {
        spdlog::warn(
            "{}local map {}: {}; asked for a whole one, estimates say no-hypothesis until it "
            "comes (further ones counted)",
            run_.RobotPrefix(robot),
            seq,
            decoded == LocalMapDecoder::Result::kNoBase ? "a delta on a map not held"
                                                        : "a delta that does not fit the map held");
      }
      Estimate none;
      none.stamp = FromIdl(m.header());
      none.state = RelocationState::kNoHypothesis;
      Publish(lane, none, robot, seq);
      return;
    }
    const std::optional<Estimate> estimate = lane.core->Process(whole);
    if (!estimate) return;
    Publish(lane, *estimate, robot, seq);
    if (seq % 50 == 0 || estimate->state != lane.last_state) {
      spdlog::info(
          "{}viewpoint {}: {}, {} hypotheses, {} features, best {}/{}, robot at ({:.2f}, "
          "{:.2f}), {:.2f} ms",
          run_.RobotPrefix(robot),
          seq,
          ToString(estimate->state),
          estimate->hypotheses,
          estimate->features,
          estimate->best_inliers,
          estimate->best_scorings,
          estimate->robot_in_global.x(),
          estimate->robot_in_global.y(),
          estimate->compute_ms);
      lane.last_state = estimate->state;
    }
  }

  void Publish(Lane& lane, const Estimate& estimate, std::uint32_t robot, std::uint64_t seq) {
    estimate_.Write(ToIdl(estimate, options_.name), [] { return !ShutdownRequested(); });
    ++lane.published;
    lane.last_seq = seq;
    acks_.Send(*run_.run_id(), robot, seq);
  }

  // The live instances of this stage changed: robots move to or from this one. A robot taken over
  // starts from a fresh core on the newest local map held (its estimate and ack go out at once:
  // the instance that had it may have died before acknowledging it).
  void OnMembersChanged(const char* when = "instances changed") {
    if (!run_.run_id()) return;
    group_.Share(
        when, *run_.run_id(), lanes_, [this](auto robot, Lane& lane) { TakeOver(robot, lane); });
  }

  void TakeOver(std::uint32_t robot, Lane& lane) {
    ++taken_over_;
    lane.core = make_core_(robot);
    lane.core->Reset(seed_);
    std::string why;
    if (map_ && !lane.core->SetGlobalMap(*map_, &why)) {
      spdlog::warn("robot {}: global map refused on take-over: {}", robot, why);
    }
    lane.owned = true;
    // The newest local map received, if it decoded (else the map held is an older one).
    const LocalMap* latest = lane.decoder.held();
    const std::uint64_t newest = lane.tracker.next_expected() - 1;
    if (latest == nullptr || latest->stamp.seq != newest || newest <= lane.last_seq ||
        !ready_sent_) {
      spdlog::info("robot {}: taken over, from its next local map", robot);
      return;
    }
    spdlog::info("robot {}: taken over at viewpoint {}", robot, newest);
    if (const auto estimate = lane.core->Process(*latest)) Publish(lane, *estimate, robot, newest);
  }

  void LogStats(const char* when) const {
    if (!run_.run_id() || lanes_.empty()) {
      spdlog::info("{}: no run", when);
      return;
    }
    if (group_.scaled()) {
      spdlog::info("{}: instances {}; {} robots taken over, {} claimed by another instance too",
                   when,
                   group_.Members(),
                   taken_over_,
                   group_.contested());
    }
    for (const auto& [robot, lane] : lanes_) {
      if (group_.scaled() && lane.published == 0 && !lane.owned) continue;
      spdlog::info(
          "{}: {}{} estimates published, {}; rejected: {}, {} duplicates, {} stale, {} missing "
          "local maps, {} local maps without their base, {} maps refused, {} map parts refused",
          when,
          run_.RobotPrefix(robot),
          lane.published,
          lane.core->Stats(),
          run_.Counts(),
          lane.tracker.duplicates(),
          lane.tracker.stale(),
          lane.tracker.missing(),
          lane.undecoded,
          maps_refused_,
          maps_.refused());
    }
  }

  const RelocatorStageOptions& options_;
  const RelocatorCoreFactory make_core_;
  Wakeup wakeup_;
  Participant participant_;
  Reader<msg::RunInfoPubSubType> run_info_;
  Reader<msg::GlobalMapPartPubSubType> global_map_;
  Reader<msg::LocalMapPubSubType> local_map_;
  Writer<msg::EstimatePubSubType> estimate_;
  KeyframeAsker keyframes_;
  AckSender acks_;
  InstanceGroup group_;
  RunFollower run_;
  MapAssembler maps_;
  std::optional<GlobalMap> map_;  // scaled out: the run's map, for a robot taken over
  std::uint64_t seed_ = 0;
  std::uint64_t taken_over_ = 0;
  std::map<std::uint32_t, Lane> lanes_;  // by robot, for the current run
  std::vector<msg::LocalMap> early_local_;
  bool ready_sent_ = false;
  bool replay_early_ = false;
  std::uint64_t maps_refused_ = 0;
  Clock::time_point run_start_ = Clock::now();
  std::optional<Clock::time_point> first_part_at_;  // of the map being put together
  ShutdownCallback on_shutdown_;
};

}  // namespace

void AddRelocatorStageOptions(CLI::App& app, RelocatorStageOptions& options) {
  app.add_option("--map-wait-s",
                 options.map_wait_s,
                 "Send the ready ack without a global map after this long")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_flag("--exit-when-done",
               options.exit_when_done,
               "Exit once the run's last viewpoint is processed");
  AddInstanceOptions(app, &options.instance, &options.members);
  AddCommonOptions(app, options.common);
}

int RunRelocatorStage(const RelocatorStageOptions& options, RelocatorCoreFactory make_core) {
  RelocatorStage stage(options, std::move(make_core));
  return stage.Run();
}

}  // namespace reloc::dds
