#pragma once
// Which run a stage follows: the newest run_info's. Samples of that run pass; samples of a run not
// announced yet (its run_info may come after its first samples, on another topic) are kept, up to
// kMaxEarlySamples per stream, and handed back once that run is announced; samples of an earlier
// run are rejected and counted. Every stage that consumes a sensor source's streams uses one.
// Also rejected and counted, whatever their run: a sample over the bounds of sample_limits.h, one
// of a robot the run does not have (run_info's robots), and one whose seq is not a viewpoint of
// its robot (0, or beyond that robot's viewpoint_count; a global map, the run's state, has seq 0
// and robot 0): such a seq would otherwise end the run early for the stage (everything after it
// looks stale).

#include <spdlog/spdlog.h>

#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <type_traits>
#include <vector>

#include "GlobalMap.h"
#include "RunInfo.h"
#include "reloc/node/sample_limits.h"

namespace reloc::dds {

class RunFollower {
 public:
  static constexpr std::size_t kMaxEarlySamples = 256;  // a stream writer keeps 256

  // True when `info` starts a new run: the caller resets its per-run state, then Replays.
  bool OnRunInfo(const msg::RunInfo& info) {
    if (run_id_ && *run_id_ == info.header().run_id()) {
      if (info.finished() && !finished_) Finish(info);
      finished_ = finished_ || info.finished();
      return false;
    }
    if (run_id_) {
      spdlog::warn("new run {:016x} replaces run {:016x}", info.header().run_id(), *run_id_);
    }
    run_id_ = info.header().run_id();
    finished_ = info.finished();
    known_runs_.insert(*run_id_);
    viewpoint_count_ = info.viewpoint_count();
    robots_.clear();
    for (const auto& robot : info.robots()) robots_[robot.robot()] = robot.viewpoint_count();
    spdlog::info(
        "run {:016x}: {} viewpoints of {} robot(s)", *run_id_, viewpoint_count_, robots_.size());
    return true;
  }

  // True for a sample of the current run; otherwise it is kept in `early` or rejected.
  template <class Sample>
  bool Admit(const Sample& sample, std::vector<Sample>* early, const char* stream) {
    if (const auto why = Oversized(sample); !why.empty()) {
      if (oversized_++ == 0) {
        spdlog::warn(
            "{} seq {} rejected: {} (further ones counted)", stream, sample.header().seq(), why);
      }
      return false;
    }
    const auto run = sample.header().run_id();
    if (run_id_ && run == *run_id_) return !kIsViewpoint<Sample> || InRun(sample.header(), stream);
    if (known_runs_.count(run) == 0 && early->size() < kMaxEarlySamples) {
      early->push_back(sample);
      return false;
    }
    Reject(sample.header(), stream);
    return false;
  }

  // Hands the kept samples of the current run to `add`; rejects the others.
  template <class Sample, class Add>
  void Replay(std::vector<Sample>* early, const Add& add) {
    std::vector<Sample> kept;
    kept.swap(*early);
    for (const auto& sample : kept) {
      if (sample.header().run_id() == *run_id_) {
        if (!kIsViewpoint<Sample> || InRun(sample.header(), stream_of_early_)) add(sample);
      } else {
        Reject(sample.header(), stream_of_early_);
      }
    }
  }

  const std::optional<std::uint64_t>& run_id() const { return run_id_; }
  // All robots' viewpoints together.
  std::uint32_t viewpoint_count() const { return viewpoint_count_; }
  // The run's robots and the viewpoint count of each.
  const std::map<std::uint32_t, std::uint32_t>& robots() const { return robots_; }
  // The source has said the run is finished (every viewpoint published and acknowledged).
  bool finished() const { return finished_; }
  // Robots the finished run_info ended before their announced last viewpoint (a robot that
  // disappeared mid-run: robots() now gives the viewpoints it had).
  std::uint64_t ended_early() const { return ended_early_; }
  // "robot 3: " before a line about one robot of a run of several; nothing in a run of one.
  std::string RobotPrefix(std::uint32_t robot) const {
    return robots_.size() > 1 ? fmt::format("robot {}: ", robot) : std::string();
  }
  // Samples of another run rejected.
  std::uint64_t rejected() const { return rejected_; }
  // Samples of this run whose seq is no viewpoint of it.
  std::uint64_t out_of_run() const { return out_of_run_; }
  // Samples of this run for a robot it does not have.
  std::uint64_t unknown_robot() const { return unknown_robot_; }
  // Samples over a bound of sample_limits.h.
  std::uint64_t oversized() const { return oversized_; }
  // The three counts, for a stage's log line.
  std::string Counts() const {
    return fmt::format(
        "{} of another run, {} of a robot not in the run, {} with a seq outside the run, {} "
        "oversized",
        rejected_,
        unknown_robot_,
        out_of_run_,
        oversized_);
  }

 private:
  static constexpr const char* stream_of_early_ = "early";
  // A global map (or a part of it) is the run's state, not one of its viewpoints: its seq is 0.
  template <class Sample>
  static constexpr bool kIsViewpoint =
      !std::is_same_v<Sample, msg::GlobalMap> && !std::is_same_v<Sample, msg::GlobalMapPart>;

  // A finished run_info gives each robot's viewpoints as published: fewer than announced for a
  // robot whose source stopped mid-run. Such a robot's run ends there (a stage waiting for its
  // last viewpoint would wait forever); more than announced is refused (seq bounds were the
  // announced ones).
  void Finish(const msg::RunInfo& info) {
    for (const auto& r : info.robots()) {
      const auto it = robots_.find(r.robot());
      const std::uint32_t had = r.viewpoint_count();
      if (it == robots_.end() || (it->second != 0 && had > it->second)) {
        spdlog::warn("finished run_info: robot {} with {} viewpoints ignored (announced: {})",
                     r.robot(),
                     had,
                     it == robots_.end() ? std::string("no such robot")
                                         : std::to_string(it->second));
        continue;
      }
      if (had == it->second) continue;
      if (it->second == 0) {  // a robot of unknown length: now known
        it->second = had;
        viewpoint_count_ += had;
        continue;
      }
      spdlog::warn("robot {}: the source ended it after viewpoint {} of {}: its run ends there",
                   r.robot(),
                   had,
                   it->second);
      viewpoint_count_ -= it->second - had;
      it->second = had;
      ++ended_early_;
    }
  }

  bool InRun(const msg::Header& header, const char* stream) {
    const auto robot = robots_.find(header.robot());
    if (robot == robots_.end()) {
      if (unknown_robot_++ == 0) {
        spdlog::warn("{} seq {} rejected: run {:016x} has no robot {} (further ones counted)",
                     stream,
                     header.seq(),
                     header.run_id(),
                     header.robot());
      }
      return false;
    }
    // A robot of unknown length (viewpoint_count 0) bounds seq from below only.
    const std::uint32_t last = robot->second;
    if (header.seq() >= 1 && (last == 0 || header.seq() <= last)) return true;
    if (out_of_run_++ == 0) {
      spdlog::warn(
          "{} seq {} rejected: robot {} of run {:016x} has viewpoints 1 to {} (further ones "
          "counted)",
          stream,
          header.seq(),
          header.robot(),
          header.run_id(),
          last);
    }
    return false;
  }

  void Reject(const msg::Header& header, const char* stream) {
    if (rejected_++ == 0) {
      spdlog::warn("{} seq {} of another run {:016x} rejected (further ones counted)",
                   stream,
                   header.seq(),
                   header.run_id());
    }
  }

  std::optional<std::uint64_t> run_id_;
  std::set<std::uint64_t> known_runs_;
  std::uint32_t viewpoint_count_ = 0;
  std::map<std::uint32_t, std::uint32_t> robots_;  // robot -> viewpoint count
  bool finished_ = false;
  std::uint64_t rejected_ = 0;
  std::uint64_t unknown_robot_ = 0;
  std::uint64_t out_of_run_ = 0;
  std::uint64_t oversized_ = 0;
  std::uint64_t ended_early_ = 0;
};

}  // namespace reloc::dds
