#include "reloc/node/source_node.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <map>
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
#include "reloc/common/config_error.h"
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

std::map<std::uint32_t, std::uint32_t> RobotsOf(const Fleet& fleet) {
  std::map<std::uint32_t, std::uint32_t> robots;
  for (const auto& source : fleet) robots[source->robot()] = source->viewpoint_count();
  return robots;
}

class SourceNode {
 public:
  SourceNode(const SourceNodeOptions& options, SourceFactory factory)
      : options_(options),
        factory_(std::move(factory)),
        fleet_(MakeFleet(NewRandomId())),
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
    const RunInfo info = FleetRunInfo(fleet_, false);
    spdlog::info(
        "run {:016x}: scenario '{}', seed {}, change ratio {}, {} viewpoints of {} robot(s), "
        "mode {}{}",
        info.stamp.run_id,
        options_.scenario.name(),
        options_.scenario.seed(),
        options_.scenario.change().ratio(),
        info.viewpoint_count,
        fleet_.size(),
        TimingModeName(timing.mode()),
        timing.mode() == config::Timing::LOCKSTEP && timing.lockstep_window() > 1
            ? fmt::format(" ({} viewpoints in flight a robot)", timing.lockstep_window())
            : std::string());
    for (const auto& source : fleet_)
      spdlog::info("robot {}: {}", source->robot(), source->Describe());
    spdlog::info("DDS profile: {}", participant_.profile_path());

    const bool lockstep = timing.mode() == config::Timing::LOCKSTEP;
    gate_.set_run(fleet_.front()->run_id(), RobotsOf(fleet_));
    if (lockstep && options_.resume && !Resume()) return Stopped();
    const auto keep_trying = [] { return !ShutdownRequested(); };
    if (!run_info_.Write(ToIdl(FleetRunInfo(fleet_, false)), keep_trying)) return 1;
    const GlobalMap map = fleet_.front()->global_map();
    const std::size_t parts =
        dds::WriteMap(global_map_, map, options_.map_part_landmarks, keep_trying);
    if (parts == 0) return 1;
    spdlog::info("published run_info and global map ({} landmarks in {} parts; latched)",
                 map.landmarks.size(),
                 parts);

    if (lockstep) {
      spdlog::info("lockstep: waiting for consumers: {}", Join(gate_.book().expected()));
      if (!gate_.AwaitReady()) return Stopped();
    } else {
      // Realtime and free: the expected consumers, if any, start together (each one's ready ack
      // says its inputs and outputs are matched), so that none misses the first viewpoints of a
      // stream nothing else holds back (a writer keeps only its history for late joiners).
      if (!gate_.book().expected().empty()) {
        spdlog::info("waiting for the consumers to be ready: {}", Join(gate_.book().expected()));
        if (!gate_.AwaitReady()) return Stopped();
      }
      if (!AwaitReaders(options_.wait_readers, options_.wait_truth_readers)) return Stopped();
    }
    const bool published = lockstep ? PublishLockstep() : PublishTimed();
    if (!published) return Stopped();
    run_info_.Write(ToIdl(FleetRunInfo(fleet_, true)), keep_trying);
    // Nothing is lost at the end: wait until every matched reader has every sample.
    const auto timeout = std::chrono::milliseconds(5000);
    const bool delivered =
        odometry_.WaitForAcknowledgments(timeout) && scan_.WaitForAcknowledgments(timeout) &&
        ground_truth_.WaitForAcknowledgments(timeout) && run_info_.WaitForAcknowledgments(timeout);
    if (!delivered) spdlog::warn("some readers did not acknowledge every sample within 5 s");
    spdlog::info(
        "done: {} viewpoints published; acknowledgements rejected: {} of consumers not "
        "expected, {} beyond the run's last viewpoint, {} of a robot not in the run",
        info.viewpoint_count,
        gate_.book().unexpected_acks(),
        gate_.book().acks_beyond_run(),
        gate_.book().unknown_robot_acks());
    return 0;
  }

 private:
  Fleet MakeFleet(std::uint64_t run_id) {
    Fleet fleet = factory_(run_id);
    if (fleet.empty()) throw ConfigError("the source has no robot to play");
    std::set<std::uint32_t> robots;
    for (const auto& source : fleet) {
      if (!robots.insert(source->robot()).second) {
        throw ConfigError("robot " + std::to_string(source->robot()) + " played twice");
      }
    }
    return fleet;
  }

  // One viewpoint of one robot on the sensor topics; false on shutdown.
  bool Publish(SensorSource& source) {
    const auto keep_trying = [] { return !ShutdownRequested(); };
    const SensorViewpoint viewpoint = source.Next();
    const auto seq = viewpoint.odometry.stamp.seq;
    if (!odometry_.Write(ToIdl(viewpoint.odometry), keep_trying) ||
        !scan_.Write(ToIdl(viewpoint.scan), keep_trying) ||
        !ground_truth_.Write(ToIdl(viewpoint.truth), keep_trying)) {
      return false;
    }
    const auto n = source.viewpoint_count();
    spdlog::debug("robot {} viewpoint {}/{}: {} returns",
                  source.robot(),
                  seq,
                  n,
                  viewpoint.scan.returns.size());
    if (seq % 50 == 0 || seq == n) {
      if (fleet_.size() == 1) {
        spdlog::info("viewpoint {}/{} published", seq, n);
      } else {
        spdlog::info("robot {}: viewpoint {}/{} published", source.robot(), seq, n);
      }
    }
    return true;
  }

  // The viewpoint of `source` whose acknowledgement by every consumer lets its next one out: its
  // last one, or with a window of W viewpoints in flight (timing.lockstep_window) the one W - 1
  // before it; 0 (ready) for its first W.
  std::uint64_t Needed(const SensorSource& source) const {
    const std::uint64_t window = options_.scenario.timing().lockstep_window();
    return source.next_seq() > window ? source.next_seq() - window : 0;
  }

  // Each robot's next viewpoint once its viewpoint Needed is acknowledged by every consumer,
  // robots in turn; false on shutdown.
  bool PublishLockstep() {
    const auto all_done = [this] {
      return std::all_of(fleet_.begin(), fleet_.end(), [](const auto& s) { return s->done(); });
    };
    while (!all_done()) {
      Heartbeat();
      if (ShutdownRequested()) return false;
      bool any = false;
      for (auto& source : fleet_) {
        if (source->done() || !gate_.Acknowledged(source->robot(), Needed(*source))) continue;
        if (!Publish(*source)) return false;
        any = true;
      }
      if (any) continue;
      const bool moved = gate_.AwaitUntil(
          [&] {
            return std::any_of(fleet_.begin(), fleet_.end(), [this](const auto& s) {
              return !s->done() && gate_.Acknowledged(s->robot(), Needed(*s));
            });
          },
          [&] {
            std::string waits;
            for (const auto& s : fleet_) {
              if (s->done()) continue;
              const auto needed = Needed(*s);
              waits += fmt::format("{}robot {} viewpoint {} still waits for: {}",
                                   waits.empty() ? "" : "; ",
                                   s->robot(),
                                   needed,
                                   Join(gate_.book().Missing(s->robot(), needed)));
            }
            return waits;
          });
      if (!moved) return false;
    }
    // Every robot's last viewpoint acknowledged too: the run is finished only then.
    for (const auto& source : fleet_) {
      if (!gate_.Await(source->robot(), source->viewpoint_count())) return false;
    }
    return true;
  }

  // Realtime and free: every robot's next viewpoint, at rate_hz or as fast as the readers take
  // them; false on shutdown.
  bool PublishTimed() {
    const auto& timing = options_.scenario.timing();
    const auto period = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(
        timing.mode() == config::Timing::REALTIME ? 1.0 / timing.rate_hz() : 0.0));
    auto next_tick = Clock::now();
    bool any = true;
    while (any) {
      any = false;
      Heartbeat();
      if (ShutdownRequested()) return false;
      for (auto& source : fleet_) {
        if (source->done()) continue;
        if (!Publish(*source)) return false;
        any = true;
      }
      if (any && timing.mode() == config::Timing::REALTIME) {
        next_tick += period;
        std::this_thread::sleep_until(next_tick);
      }
    }
    return true;
  }

  int Stopped() {
    std::string where;
    for (const auto& s : fleet_) {
      where += fmt::format("{}robot {} at viewpoint {} of {}",
                           where.empty() ? "" : ", ",
                           s->robot(),
                           s->next_seq() - 1,
                           s->viewpoint_count());
    }
    spdlog::info("stopped by signal: {}", where);
    return 1;
  }

  // Listens for the consumers' latest acknowledgements; when they are on a run, takes that run
  // over: the same run id, each robot's source advanced past the last viewpoint they finished of
  // it (the simulator's draws are a function of the seed and the viewpoint, a dataset is fixed:
  // the rest is what the killed source would have published). False on shutdown.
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
        heard.push_back(HeardAck{
            ack.header().run_id(), ack.consumer(), ack.header().seq(), ack.header().robot()});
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
      spdlog::info("resume: no consumer is on a run; starting run {:016x}",
                   fleet_.front()->run_id());
      return true;
    }
    fleet_ = MakeFleet(point->run_id);
    gate_.set_run(point->run_id, RobotsOf(fleet_));
    for (auto& source : fleet_) {
      const auto done = point->last_done.find(source->robot());
      const std::uint64_t last = done == point->last_done.end() ? 0 : done->second;
      while (source->next_seq() <= last && !source->done()) source->Next();
      spdlog::info("resume: run {:016x}, robot {} continues after viewpoint {} of {}",
                   point->run_id,
                   source->robot(),
                   last,
                   source->viewpoint_count());
    }
    for (const auto& ack : ResumeAcks(gate_.book().expected(), heard, *point)) {
      gate_.book().Record(ack.consumer, ack.robot, ack.seq);
    }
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
  Fleet fleet_;  // the simulator's robots, a dataset player's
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

RunInfo FleetRunInfo(const Fleet& fleet, bool finished) {
  RunInfo info = fleet.front()->run_info(finished);
  info.robots.clear();
  info.viewpoint_count = 0;
  for (const auto& [robot, count] : RobotsOf(fleet)) {
    info.robots.push_back(RobotRun{robot, count});
    info.viewpoint_count += count;
  }
  return info;
}

int RunSourceNode(const SourceNodeOptions& options, SourceFactory factory) {
  SourceNode node(options, std::move(factory));
  return node.Run();
}

}  // namespace reloc
