#include "reloc/node/source_node.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <memory>
#include <optional>
#include <set>
#include <thread>

#include "AckPubSubTypes.h"
#include "GlobalMapPubSubTypes.h"
#include "GroundTruthPubSubTypes.h"
#include "OdometryPubSubTypes.h"
#include "RunInfoPubSubTypes.h"
#include "ScanPubSubTypes.h"
#include "reloc/common/lockstep.h"
#include "reloc/common/rng.h"
#include "reloc/common/scenario.h"
#include "reloc/node/convert.h"
#include "reloc/node/endpoints.h"
#include "reloc/node/health.h"
#include "reloc/node/lockstep_gate.h"
#include "reloc/node/map_parts.h"
#include "reloc/node/shutdown.h"
#include "reloc/node/topics.h"

namespace reloc {
namespace {

using Clock = std::chrono::steady_clock;

std::string Join(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& name : names) out += (out.empty() ? "" : ", ") + name;
  return out;
}

class SourceNode {
 public:
  SourceNode(const SourceNodeOptions& options, SourceFactory factory)
      : options_(options),
        factory_(std::move(factory)),
        source_(factory_(NewRandomId())),
        participant_(
            options.participant_name, options.common.domain, DdsSettingsOf(options.common)),
        run_info_(participant_, topics::kRunInfo, dds::QosPreset::kLatched),
        global_map_(participant_, topics::kGlobalMap, dds::QosPreset::kLatched),
        odometry_(participant_, topics::kOdometry, dds::QosPreset::kStream),
        scan_(participant_, topics::kScan, dds::QosPreset::kStream),
        ground_truth_(participant_, topics::kGroundTruth, dds::QosPreset::kStream),
        gate_(participant_,
              options.lockstep_consumers,
              options.scenario.timing().lockstep_warn_after_s()),
        on_shutdown_([this] { gate_.wakeup().Notify(); }) {}

  int Run() {
    const auto& timing = options_.scenario.timing();
    const auto n = source_->viewpoint_count();
    spdlog::info("run {:016x}: scenario '{}', seed {}, change ratio {}, {} viewpoints, mode {}",
                 source_->run_id(),
                 options_.scenario.name(),
                 options_.scenario.seed(),
                 options_.scenario.change().ratio(),
                 n,
                 TimingModeName(timing.mode()));
    spdlog::info("{}", source_->Describe());
    spdlog::info("DDS profile: {}", participant_.profile_path());

    const bool lockstep = timing.mode() == config::Timing::LOCKSTEP;
    if (lockstep && options_.resume && !Resume()) return Stopped();
    gate_.set_run(source_->run_id(), source_->viewpoint_count());
    const auto keep_trying = [] { return !ShutdownRequested(); };
    if (!run_info_.Write(ToIdl(source_->run_info(false)), keep_trying)) return 1;
    const GlobalMap map = source_->global_map();
    const std::size_t parts =
        dds::WriteMap(global_map_, map, options_.map_part_landmarks, keep_trying);
    if (parts == 0) return 1;
    spdlog::info("published run_info and global map ({} landmarks in {} parts; latched)",
                 map.landmarks.size(),
                 parts);

    if (lockstep) {
      spdlog::info("lockstep: waiting for consumers: {}", Join(gate_.book().expected()));
      if (!gate_.Await(0)) return Stopped();
    } else {
      // Realtime and free: the expected consumers, if any, start together (each one's ready ack
      // says its inputs and outputs are matched), so that none misses the first viewpoints of a
      // stream nothing else holds back (a writer keeps only its history for late joiners).
      if (!gate_.book().expected().empty()) {
        spdlog::info("waiting for the consumers to be ready: {}", Join(gate_.book().expected()));
        if (!gate_.Await(0)) return Stopped();
      }
      if (!AwaitReaders(options_.wait_readers, options_.wait_truth_readers)) return Stopped();
    }
    const auto period = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(
        timing.mode() == config::Timing::REALTIME ? 1.0 / timing.rate_hz() : 0.0));
    auto next_tick = Clock::now();
    while (!source_->done()) {
      Heartbeat();
      if (ShutdownRequested()) return Stopped();
      const SensorViewpoint viewpoint = source_->Next();
      const auto seq = viewpoint.odometry.stamp.seq;
      if (!odometry_.Write(ToIdl(viewpoint.odometry), keep_trying) ||
          !scan_.Write(ToIdl(viewpoint.scan), keep_trying) ||
          !ground_truth_.Write(ToIdl(viewpoint.truth), keep_trying)) {
        return Stopped();
      }
      spdlog::debug("viewpoint {}/{}: {} returns", seq, n, viewpoint.scan.returns.size());
      if (seq % 50 == 0 || seq == n) spdlog::info("viewpoint {}/{} published", seq, n);
      if (lockstep && !gate_.Await(seq)) return Stopped();
      if (timing.mode() == config::Timing::REALTIME) {
        next_tick += period;
        std::this_thread::sleep_until(next_tick);
      }
    }
    run_info_.Write(ToIdl(source_->run_info(true)), keep_trying);
    // Nothing is lost at the end: wait until every matched reader has every sample.
    const auto timeout = std::chrono::milliseconds(5000);
    const bool delivered =
        odometry_.WaitForAcknowledgments(timeout) && scan_.WaitForAcknowledgments(timeout) &&
        ground_truth_.WaitForAcknowledgments(timeout) && run_info_.WaitForAcknowledgments(timeout);
    if (!delivered) spdlog::warn("some readers did not acknowledge every sample within 5 s");
    spdlog::info(
        "done: {} viewpoints published; acknowledgements rejected: {} of consumers not "
        "expected, {} beyond the run's last viewpoint",
        n,
        gate_.book().unexpected_acks(),
        gate_.book().acks_beyond_run());
    return 0;
  }

 private:
  int Stopped() {
    spdlog::info("stopped by signal at viewpoint {} of {}",
                 source_->next_seq() - 1,
                 source_->viewpoint_count());
    return 1;
  }

  // Listens for the consumers' latest acknowledgements; when they are on a run, takes that run
  // over: the same run id, the source advanced past the last viewpoint they finished (the
  // simulator's draws are a function of the seed and the viewpoint, a dataset is fixed: the rest
  // is what the killed source would have published). False on shutdown.
  bool Resume() {
    spdlog::info("resume: listening {:.1f} s for the consumers' acknowledgements",
                 options_.resume_wait_s);
    const auto until = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                          std::chrono::duration<double>(options_.resume_wait_s));
    std::vector<HeardAck> heard;
    std::set<std::string> heard_from;
    bool all_heard = false;
    std::vector<msg::Ack> acks;
    while (Clock::now() < until) {
      if (ShutdownRequested()) return false;
      acks.clear();
      gate_.acks().Take(&acks);
      for (const auto& ack : acks) {
        heard.push_back(HeardAck{ack.header().run_id(), ack.consumer(), ack.header().seq()});
        heard_from.insert(ack.consumer());
      }
      // Every consumer heard: their histories are in (one more turn for stragglers). Resume
      // quickly, before a consumer's pair timeout gives up on a viewpoint cut in half.
      if (all_heard) break;
      const auto& expected = gate_.book().expected();
      all_heard = std::all_of(expected.begin(), expected.end(), [&](const std::string& name) {
        return heard_from.count(name) > 0;
      });
      Heartbeat();
      gate_.wakeup().WaitFor(std::chrono::milliseconds(100));
    }
    const std::optional<ResumePoint> point = FindResumePoint(gate_.book().expected(), heard);
    if (!point) {
      spdlog::info("resume: no consumer is on a run; starting run {:016x}", source_->run_id());
      return true;
    }
    source_ = factory_(point->run_id);
    while (source_->next_seq() <= point->last_done && !source_->done()) source_->Next();
    for (const auto& ack : heard) {
      if (ack.run_id == point->run_id) gate_.book().Record(ack.consumer, ack.seq);
    }
    spdlog::info("resume: run {:016x} continues after viewpoint {} of {}",
                 point->run_id,
                 point->last_done,
                 source_->viewpoint_count());
    return true;
  }

  // Waits for the matched readers wait_readers asks for; false on shutdown.
  bool AwaitReaders(int sensor_readers, int truth_readers) {
    if (sensor_readers == 0 && truth_readers == 0) return true;
    spdlog::info("waiting for {} reader(s) of odometry and scan, {} of ground_truth",
                 sensor_readers,
                 truth_readers);
    while (odometry_.matched() < sensor_readers || scan_.matched() < sensor_readers ||
           ground_truth_.matched() < truth_readers) {
      if (ShutdownRequested()) return false;
      Heartbeat();
      gate_.wakeup().WaitFor(std::chrono::milliseconds(50));
    }
    return true;
  }

  const SourceNodeOptions& options_;
  SourceFactory factory_;
  std::unique_ptr<SensorSource> source_;  // the simulator or a dataset player
  dds::Participant participant_;
  dds::Writer<msg::RunInfoPubSubType> run_info_;
  dds::Writer<msg::GlobalMapPartPubSubType> global_map_;
  dds::Writer<msg::OdometryPubSubType> odometry_;
  dds::Writer<msg::ScanPubSubType> scan_;
  dds::Writer<msg::GroundTruthPubSubType> ground_truth_;
  dds::LockstepGate gate_;
  ShutdownCallback on_shutdown_;
};

}  // namespace

int RunSourceNode(const SourceNodeOptions& options, SourceFactory factory) {
  SourceNode node(options, std::move(factory));
  return node.Run();
}

}  // namespace reloc
