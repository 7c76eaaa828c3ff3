#include "reloc/node/relocator_stage.h"

#include <spdlog/spdlog.h>

#include <chrono>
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
  RelocatorStage(const RelocatorStageOptions& options, RelocatorCore* core)
      : options_(options),
        core_(core),
        participant_(options.name, options.common.domain, DdsSettingsOf(options.common)),
        run_info_(participant_, topics::kRunInfo, QosPreset::kLatched, &wakeup_),
        global_map_(participant_, topics::kGlobalMap, QosPreset::kLatched, &wakeup_),
        local_map_(participant_, topics::kLocalMap, QosPreset::kStream, &wakeup_),
        estimate_(participant_, topics::kEstimate, QosPreset::kStream),
        acks_(participant_, options.name),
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
      const double waited = SecondsSince(run_start_);
      if (core_->has_map() || waited >= options_.map_wait_s) {
        if (!core_->has_map()) {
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
    core_->Reset(info.seed());
    tracker_ = SequenceTracker(1);
    decoder_.Reset();
    ready_sent_ = false;
    replay_early_ = true;
    last_seq_ = 0;
    published_ = 0;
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

  void ApplyMap(const GlobalMap& map) {
    spdlog::info(
        "global map whole: {} landmarks, {:.2f} s after its first part came, {:.2f} s after the "
        "run began",
        map.landmarks.size(),
        first_part_at_ ? SecondsSince(*first_part_at_) : 0.0,
        SecondsSince(run_start_));
    first_part_at_.reset();
    std::string why;
    if (!core_->SetGlobalMap(map, &why)) {
      ++maps_refused_;
      spdlog::warn("global map refused ({} landmarks): {}; waiting for a usable one",
                   map.landmarks.size(),
                   why);
    }
  }

  void Handle(const msg::LocalMap& m) {
    const std::uint64_t seq = m.header().seq();
    // Every map goes through the decoder, also one dropped below as repeated or older: a
    // restarted SEIF replays its new map's first viewpoints, and the deltas after them need them.
    LocalMap whole;
    const auto decoded = decoder_.Apply(FromIdl(m), DeltaOf(m), &whole);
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
    if (!LocalMapDecoder::Whole(decoded)) {
      // A delta on a map not held (joined late, a map lost): this viewpoint's estimate says
      // no-hypothesis, so that every consumer still gets one, until a whole map comes.
      if (undecoded_++ == 0) {
        spdlog::warn(
            "local map {}: {}; estimates say no-hypothesis until a whole map comes (further ones "
            "counted)",
            seq,
            decoded == LocalMapDecoder::Result::kNoBase ? "a delta on a map not held"
                                                        : "a delta that does not fit the map held");
      }
      Estimate none;
      none.stamp = FromIdl(m.header());
      none.state = RelocationState::kNoHypothesis;
      Publish(none, seq);
      return;
    }
    const std::optional<Estimate> estimate = core_->Process(whole);
    if (!estimate) return;
    Publish(*estimate, seq);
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

  void Publish(const Estimate& estimate, std::uint64_t seq) {
    estimate_.Write(ToIdl(estimate, options_.name), [] { return !ShutdownRequested(); });
    ++published_;
    last_seq_ = seq;
    acks_.Send(*run_.run_id(), seq);
  }

  void LogStats(const char* when) const {
    if (!run_.run_id()) {
      spdlog::info("{}: no run", when);
      return;
    }
    spdlog::info(
        "{}: {} estimates published, {}; rejected: {}, {} duplicates, {} stale, {} missing local "
        "maps, {} local maps without their base, {} maps refused, {} map parts refused",
        when,
        published_,
        core_->Stats(),
        run_.Counts(),
        tracker_.duplicates(),
        tracker_.stale(),
        tracker_.missing(),
        undecoded_,
        maps_refused_,
        maps_.refused());
  }

  const RelocatorStageOptions& options_;
  RelocatorCore* const core_;
  Wakeup wakeup_;
  Participant participant_;
  Reader<msg::RunInfoPubSubType> run_info_;
  Reader<msg::GlobalMapPartPubSubType> global_map_;
  Reader<msg::LocalMapPubSubType> local_map_;
  Writer<msg::EstimatePubSubType> estimate_;
  AckSender acks_;
  RunFollower run_;
  MapAssembler maps_;
  std::vector<msg::LocalMap> early_local_;
  SequenceTracker tracker_{1};
  bool ready_sent_ = false;
  bool replay_early_ = false;
  std::uint64_t last_seq_ = 0;
  std::uint64_t published_ = 0;
  std::uint64_t maps_refused_ = 0;
  LocalMapDecoder decoder_;
  std::uint64_t undecoded_ = 0;  // local maps that were deltas on a map not held
  RelocationState last_state_ = RelocationState::kWaitingForMap;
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
  AddCommonOptions(app, options.common);
}

int RunRelocatorStage(const RelocatorStageOptions& options, RelocatorCore* core) {
  RelocatorStage stage(options, core);
  return stage.Run();
}

}  // namespace reloc::dds
