// player: publishes a recording (tools/recorder; reloc/node/recording.h) back onto the
// pipeline's topics from a chosen stage onward, so that a stage can be evaluated on a run
// without re-running what comes before it:
//   --from sensors     run_info, global_map, odometry, scan, ground_truth: what the simulator or
//                      the dataset player published (the source node: lockstep, realtime, free)
//   --from local-map   run_info, global_map, ground_truth, local_map: a relocator's inputs, for
//                      a new relocator without the simulator, detector and SEIF
// In lockstep (the default) it waits for every --expect consumer per viewpoint, as a source
// does; replayed in lockstep, the stages downstream give the live run's results. A recording
// damaged or cut short is played up to its last whole viewpoint (the damage's offset is logged).
// A fleet's recording plays every robot of it (each up to its own last whole viewpoint).
// --print-scenario writes the embedded scenario, for the stages' --scenario.
#include <spdlog/spdlog.h>

#include <chrono>
#include <iostream>

#include "GlobalMapPubSubTypes.h"
#include "GroundTruthPubSubTypes.h"
#include "LocalMapPubSubTypes.h"
#include "RunInfoPubSubTypes.h"
#include "reloc/app/logging.h"
#include "reloc/common/config_error.h"
#include "reloc/common/rng.h"
#include "reloc/common/scenario.h"
#include "reloc/node/cli.h"
#include "reloc/node/convert.h"
#include "reloc/node/endpoints.h"
#include "reloc/node/health.h"
#include "reloc/node/lockstep_gate.h"
#include "reloc/node/recording.h"
#include "reloc/node/shutdown.h"
#include "reloc/node/source_node.h"
#include "reloc/node/topics.h"

namespace reloc {
namespace {

using RecordedRobot = std::map<std::uint64_t, dds::RecordedViewpoint>;

// The viewpoints 1..n of a robot that hold `has` (consecutive from the first: a recording cut
// short ends at its last whole viewpoint).
template <class Has>
std::uint32_t WholeViewpoints(const RecordedRobot& viewpoints, const Has& has) {
  std::uint32_t n = 0;
  for (std::uint64_t seq = 1;; ++seq) {
    const auto it = viewpoints.find(seq);
    if (it == viewpoints.end() || !has(it->second)) break;
    n = static_cast<std::uint32_t>(seq);
  }
  return n;
}

// The run's robots (run_info's) and each one's whole viewpoints; a robot without any is left out
// (logged).
template <class Has>
std::map<std::uint32_t, std::uint32_t> PlayableRobots(const dds::Recording& r, const Has& has) {
  std::map<std::uint32_t, std::uint32_t> playable;
  for (const auto& run : r.run_info->robots()) {
    const auto it = r.robots.find(run.robot());
    const std::uint32_t n = it == r.robots.end() ? 0 : WholeViewpoints(it->second, has);
    if (n == 0) {
      spdlog::warn("robot {}: no whole viewpoint recorded, not played", run.robot());
      continue;
    }
    spdlog::info("robot {}: {} of {} viewpoints whole", run.robot(), n, run.viewpoint_count());
    playable[run.robot()] = n;
  }
  return playable;
}

// One robot's recorded sensors as a source: the source node publishes them as the simulator
// would.
class RecordingSource : public SensorSource {
 public:
  RecordingSource(const dds::Recording& r,
                  std::uint32_t robot,
                  std::uint32_t count,
                  std::uint64_t run_id)
      : recording_(r),
        viewpoints_(r.robots.at(robot)),
        robot_(robot),
        count_(count),
        run_id_(run_id) {
    poses_.push_back(Pose2());
    for (std::uint64_t seq = 1; seq <= count_; ++seq) {
      poses_.push_back(FromIdl(viewpoints_.at(seq).truth->robot_in_world()));
    }
  }
  std::uint64_t run_id() const override { return run_id_; }
  std::uint32_t robot() const override { return robot_; }
  GlobalMap global_map() const override {
    GlobalMap map = *recording_.global_map;
    map.stamp.run_id = run_id_;
    return map;
  }
  RunInfo run_info(bool finished) const override {
    RunInfo info = FromIdl(*recording_.run_info);
    info.stamp.run_id = run_id_;
    info.viewpoint_count = count_;
    info.robots = {RobotRun{robot(), count_}};
    info.finished = finished;
    return info;
  }
  std::uint32_t viewpoint_count() const override { return count_; }
  std::uint64_t next_seq() const override { return next_; }
  SensorViewpoint Next() override {
    const auto& v = viewpoints_.at(next_++);
    SensorViewpoint out{FromIdl(*v.odometry), FromIdl(*v.scan), FromIdl(*v.truth)};
    out.odometry.stamp.run_id = out.scan.stamp.run_id = out.truth.stamp.run_id = run_id_;
    return out;
  }
  const std::vector<Pose2>& true_poses() const override { return poses_; }
  std::map<int, Eigen::Vector2d> world_landmarks() const override { return {}; }
  std::string Describe() const override {
    return "recording: " + std::to_string(count_) + " viewpoints of run " +
           std::to_string(recording_.run_info->header().run_id());
  }

 private:
  const dds::Recording& recording_;
  const RecordedRobot& viewpoints_;
  std::uint32_t robot_;
  std::uint32_t count_;
  std::uint64_t run_id_;
  std::vector<Pose2> poses_;
  std::uint64_t next_ = 1;
};

// --from local-map: the relocators' inputs, viewpoint by viewpoint, in lockstep: every robot's
// viewpoint seq (robots in turn), then all of them acknowledged, then seq + 1.
int PlayLocalMaps(const dds::Recording& r,
                  const std::map<std::uint32_t, std::uint32_t>& robots,
                  const SourceNodeOptions& options) {
  dds::Participant participant("player", options.common.domain, DdsSettingsOf(options.common));
  dds::Writer<msg::RunInfoPubSubType> run_info(
      participant, topics::kRunInfo, dds::QosPreset::kLatched);
  dds::Writer<msg::GlobalMapPartPubSubType> global_map(
      participant, topics::kGlobalMap, dds::QosPreset::kLatched);
  dds::Writer<msg::GroundTruthPubSubType> truth(
      participant, topics::kGroundTruth, dds::QosPreset::kStream);
  dds::Writer<msg::LocalMapPubSubType> local_map(
      participant, topics::kLocalMap, dds::QosPreset::kStream, dds::kLocalMapWriterHistory);
  dds::LockstepGate gate(
      participant, options.lockstep_consumers, options.scenario.timing().lockstep_warn_after_s());
  ShutdownCallback on_shutdown([&] { gate.wakeup().Notify(); });
  const std::uint64_t run_id = NewRandomId();
  gate.set_run(run_id, robots);
  const auto keep_trying = [] { return !ShutdownRequested(); };
  msg::RunInfo info = *r.run_info;
  info.header().run_id(run_id);
  info.robots().clear();
  std::uint32_t count = 0, last = 0;
  for (const auto& [robot, n] : robots) {
    msg::RobotRun played;
    played.robot(robot);
    played.viewpoint_count(n);
    info.robots().push_back(played);
    count += n;
    last = std::max(last, n);
  }
  info.viewpoint_count(count);
  info.finished(false);
  GlobalMap map = *r.global_map;
  map.stamp.run_id = run_id;
  if (!run_info.Write(info, keep_trying) ||
      dds::WriteMap(global_map, map, options.map_part_landmarks, keep_trying) == 0) {
    return 1;
  }
  spdlog::info("run {:016x}: {} local maps; waiting for {}",
               run_id,
               count,
               fmt::join(gate.book().expected(), ", "));
  if (!gate.AwaitReady()) return 1;
  for (std::uint64_t seq = 1; seq <= last; ++seq) {
    for (const auto& [robot, n] : robots) {
      if (seq > n) continue;
      auto v = r.robots.at(robot).at(seq);
      v.truth->header().run_id(run_id);
      v.local_map->header().run_id(run_id);
      if (!truth.Write(*v.truth, keep_trying) || !local_map.Write(*v.local_map, keep_trying))
        return 1;
    }
    if (seq % 50 == 0 || seq == last) spdlog::info("viewpoint {}/{} published", seq, last);
    for (const auto& [robot, n] : robots) {
      if (seq <= n && !gate.Await(robot, seq)) return 1;
    }
  }
  info.finished(true);
  run_info.Write(info, keep_trying);
  local_map.WaitForAcknowledgments(std::chrono::milliseconds(5000));
  truth.WaitForAcknowledgments(std::chrono::milliseconds(5000));
  spdlog::info("done: {} viewpoints published", count);
  return 0;
}

}  // namespace
}  // namespace reloc

int main(int argc, char** argv) {
  reloc::InstallShutdownHandler();
  CLI::App app{"player: a recording published back onto DDS from a chosen stage onward"};
  std::string path, from = "sensors", mode;
  std::vector<std::string> expect;
  bool print_scenario = false;
  reloc::SourceNodeOptions options;
  options.participant_name = "player";
  app.add_option("--recording", path, "The recording (the recorder's .mcap file, or an older .relocrec)")->required();
  app.add_option(
         "--from", from, "sensors (the source's topics) or local-map (a relocator's inputs)")
      ->check(CLI::IsMember({"sensors", "local-map"}))
      ->capture_default_str();
  app.add_option("--expect", expect, "Lockstep consumers to wait for (comma-separated)")
      ->delimiter(',');
  app.add_option("--mode", mode, "--from sensors: lockstep (default), realtime or free")
      ->check(CLI::IsMember({"lockstep", "realtime", "free"}));
  app.add_flag("--print-scenario", print_scenario, "Print the embedded scenario and exit");
  reloc::AddCommonOptions(app, options.common);
  return reloc::RunMain("player", app, argc, argv, [&] {
    reloc::SetupCommon("player", options.common);
    const reloc::dds::Recording recording = reloc::dds::ReadRecording(path);
    if (print_scenario) {
      std::cout << recording.scenario_text;
      return 0;
    }
    if (!recording.damage.empty()) spdlog::warn("{}", recording.damage);
    if (recording.undecodable > 0) {
      spdlog::warn("{} records not understood, skipped", recording.undecodable);
    }
    if (!recording.run_info || !recording.global_map) {
      throw reloc::ConfigError(path + ": no run_info or global_map recorded");
    }
    options.scenario = reloc::ParseScenarioText(recording.scenario_text, path + " (embedded)");
    if (!mode.empty()) {
      options.scenario.mutable_timing()->set_mode(mode == "free" ? reloc::config::Timing::FREE
                                                  : mode == "realtime"
                                                      ? reloc::config::Timing::REALTIME
                                                      : reloc::config::Timing::LOCKSTEP);
    }
    options.lockstep_consumers = expect;
    const bool lockstep = options.scenario.timing().mode() == reloc::config::Timing::LOCKSTEP;
    if ((lockstep || from == "local-map") && expect.empty()) {
      throw reloc::ConfigError("lockstep needs the consumers to wait for: --expect NAME,...");
    }
    spdlog::info("{}: {} records of {} robot(s), for --from {}",
                 path,
                 recording.records,
                 recording.run_info->robots().size(),
                 from);
    const auto robots =
        from == "sensors"
            ? reloc::PlayableRobots(recording,
                                    [](const reloc::dds::RecordedViewpoint& v) {
                                      return v.odometry && v.scan && v.truth;
                                    })
            : reloc::PlayableRobots(recording, [](const reloc::dds::RecordedViewpoint& v) {
                return v.local_map && v.truth;
              });
    if (robots.empty()) {
      throw reloc::ConfigError(path + ": no whole viewpoint to play from " + from);
    }
    if (from == "local-map") return reloc::PlayLocalMaps(recording, robots, options);
    return reloc::RunSourceNode(options, [&](std::uint64_t run_id) {
      reloc::Fleet fleet;
      for (const auto& [robot, count] : robots) {
        fleet.push_back(std::make_unique<reloc::RecordingSource>(recording, robot, count, run_id));
      }
      return fleet;
    });
  });
}
