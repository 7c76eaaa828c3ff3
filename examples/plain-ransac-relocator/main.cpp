// plain-ransac-relocator: an example of a relocator written against the pipeline's topics, to
// run beside (or instead of) ransac-relocator. Its algorithm is the classic, non-incremental
// RANSAC the paper improves on: at every viewpoint it draws --hypotheses random triangles from
// the features observed at that viewpoint, matches each to congruent map triangles, scores every
// candidate on the whole local map and keeps the best one seen so far. No preemption, no memory
// of scores: a baseline, and a template for your own (docs/swapping.md).
//
// What a relocator must do on the topics (the same as ransac-relocator):
//   run_info (latched)   follow the newest run (RunFollower); reset per-run state on a new one
//   global_map (latched, in parts) assemble it (dds::MapAssembler) and index it (here with the
//                    project's GlobalMapIndex)
//   local_map (stream)   one per viewpoint, the whole local map; drop repeats (SequenceTracker)
//   estimate (stream)    one per local map, keyed by this relocator's --name
//   ack                  in lockstep: ready (seq 0) once the map is in, then each viewpoint done

#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <optional>
#include <random>

#include "EstimatePubSubTypes.h"
#include "GlobalMapPubSubTypes.h"
#include "LocalMapPubSubTypes.h"
#include "RunInfoPubSubTypes.h"
#include "reloc/common/config_error.h"
#include "reloc/common/scenario.h"
#include "reloc/common/sequence.h"
#include "reloc/node/ack_sender.h"
#include "reloc/node/cli.h"
#include "reloc/node/convert.h"
#include "reloc/node/endpoints.h"
#include "reloc/node/health.h"
#include "reloc/node/map_parts.h"
#include "reloc/node/run_follower.h"
#include "reloc/node/shutdown.h"
#include "reloc/node/topics.h"
#include "reloc/relocator/incremental_ransac.h"
#include "reloc/relocator/rigid_fit.h"

namespace reloc::example {
using relocator::GlobalMapIndex;

struct Options {
  CommonOptions common;
  std::string name = "plain-ransac";
  ScenarioOptions scenario;  // --scenario, --set
  int hypotheses = 200;      // triangles drawn per viewpoint
  bool exit_when_done = false;
  config::Relocator relocator;  // the scenario's: inlier radius, triangle sides and tolerance
};

// The algorithm: no DDS in here.
class PlainRansac {
 public:
  PlainRansac(const config::Relocator& options, int hypotheses, std::uint64_t seed)
      : options_(options), hypotheses_(hypotheses), rng_(seed) {}

  void SetMap(const GlobalMap& map) { index_ = std::make_shared<GlobalMapIndex>(map, options_); }

  Estimate Process(const LocalMap& local) {
    const auto start = std::chrono::steady_clock::now();
    Estimate out;
    out.stamp = local.stamp;
    out.features = local.features.size();
    if (index_ == nullptr) return out;  // waiting-for-map
    std::vector<Eigen::Vector2d> observed;
    for (const auto& f : local.features) {
      for (const auto id : local.observed_ids) {
        if (f.id == id && f.position_m.allFinite()) observed.push_back(f.position_m);
      }
    }
    if (local.map_id != map_id_) best_.reset();  // the mapper started over: a new frame
    map_id_ = local.map_id;
    // Keep the best hypothesis, but score it again on this viewpoint's (larger) local map.
    if (best_) best_->inliers = Score(local, best_->psi);
    std::vector<relocator::TriangleMatch> matches;
    for (int i = 0; i < hypotheses_ && observed.size() >= 3; ++i) {
      std::uniform_int_distribution<std::size_t> pick(0, observed.size() - 1);
      const std::array<Eigen::Vector2d, 3> tri = {
          observed[pick(rng_)], observed[pick(rng_)], observed[pick(rng_)]};
      matches.clear();
      index_->MatchTriangle(tri, &matches);
      for (const auto& m : matches) {
        std::vector<Eigen::Vector2d> to;
        for (const int l : m.landmarks) to.push_back(index_->grid.points()[l]);
        Pose2 psi;
        if (!relocator::FitRigid2d(
                std::vector<Eigen::Vector2d>(tri.begin(), tri.end()), to, &psi)) {
          continue;
        }
        ++out.new_hypotheses;
        const std::uint32_t inliers = Score(local, psi);
        if (!best_ || inliers > best_->inliers) best_ = Best{psi, inliers};
      }
    }
    out.hypotheses = out.new_hypotheses;
    if (best_) {
      out.valid = true;
      out.global_from_local = out.raw_global_from_local = best_->psi;
      out.robot_in_global = best_->psi * local.robot_in_local;
      out.best_inliers = best_->inliers;
      out.best_scorings = static_cast<std::uint32_t>(local.features.size());
      out.best_ratio = local.features.empty()
                           ? 0.0
                           : static_cast<double>(best_->inliers) / local.features.size();
      // A plain rule: at least 30 features and half of the local map agree.
      out.state = best_->inliers >= 30 && out.best_ratio >= 0.5 ? RelocationState::kRelocated
                                                                : RelocationState::kCandidate;
    } else {
      out.state = RelocationState::kNoHypothesis;
    }
    out.compute_ms =
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    return out;
  }

 private:
  struct Best {
    Pose2 psi;
    std::uint32_t inliers = 0;
  };

  std::uint32_t Score(const LocalMap& local, const Pose2& psi) const {
    std::uint32_t inliers = 0;
    for (const auto& f : local.features) {
      const Eigen::Vector2d g = psi * f.position_m;
      if (index_->grid.AnyWithin(g.x(), g.y())) ++inliers;
    }
    return inliers;
  }

  config::Relocator options_;
  int hypotheses_;
  std::mt19937_64 rng_;
  std::shared_ptr<GlobalMapIndex> index_;
  std::optional<Best> best_;
  std::uint64_t map_id_ = 0;
};

// The node: the topics' protocol around the algorithm.
class Node {
 public:
  explicit Node(const Options& o)
      : o_(o),
        participant_(o.name, o.common.domain, DdsSettingsOf(o.common)),
        run_info_(participant_, topics::kRunInfo, dds::QosPreset::kLatched, &wakeup_),
        global_map_(participant_, topics::kGlobalMap, dds::QosPreset::kLatched, &wakeup_),
        local_map_(participant_, topics::kLocalMap, dds::QosPreset::kStream, &wakeup_),
        estimate_(participant_, topics::kEstimate, dds::QosPreset::kStream),
        acks_(participant_, o.name),
        on_shutdown_([this] { wakeup_.Notify(); }) {}

  int Run() {
    spdlog::info("plain-ransac-relocator '{}': {} triangles per viewpoint", o_.name, o_.hypotheses);
    while (!ShutdownRequested()) {
      Poll();
      if (o_.exit_when_done && run_.run_id() && last_seq_ >= run_.viewpoint_count() &&
          run_.viewpoint_count() > 0) {
        estimate_.WaitForAcknowledgments(std::chrono::milliseconds(2000));
        acks_.WaitForAcknowledgments(std::chrono::milliseconds(2000));
        return 0;
      }
      Heartbeat();
      wakeup_.WaitFor(std::chrono::milliseconds(100));
    }
    return 0;
  }

 private:
  void Poll() {
    std::vector<msg::RunInfo> infos;
    run_info_.Take(&infos);
    for (const auto& info : infos) {
      if (!run_.OnRunInfo(info)) continue;
      algorithm_.emplace(o_.relocator, o_.hypotheses, info.seed());
      tracker_ = SequenceTracker(1);
      ready_ = false;
      has_map_for_run_ = false;
      last_seq_ = 0;
    }
    // The map comes in parts (any order, before or after run_info); the assembler keeps them by
    // run until one is whole.
    std::vector<msg::GlobalMapPart> parts;
    global_map_.Take(&parts);
    for (const auto& part : parts) {
      if (const auto why = maps_.Add(part); !why.empty() && maps_.refused() == 1) {
        spdlog::warn("global map part refused: {} (further ones not logged)", why);
      }
    }
    if (!run_.run_id()) return;
    if (!has_map_for_run_) {
      if (auto map = maps_.TakeWhole(*run_.run_id())) {
        algorithm_->SetMap(*map);
        has_map_for_run_ = true;
        spdlog::info("global map: {} landmarks", map->landmarks.size());
      }
    }
    if (!ready_ && has_map_for_run_) {
      acks_.Send(*run_.run_id(), 0);
      ready_ = true;
    }
    if (!ready_) return;
    std::vector<msg::LocalMap> local;
    local_map_.Take(&local);
    for (const auto& m : local) {
      if (m.header().run_id() != *run_.run_id()) continue;
      const auto verdict = tracker_.Observe(m.header().seq());
      if (verdict == SequenceTracker::Verdict::kDuplicate ||
          verdict == SequenceTracker::Verdict::kStale) {
        continue;
      }
      const Estimate e = algorithm_->Process(FromIdl(m));
      estimate_.Write(ToIdl(e, o_.name), [] { return !ShutdownRequested(); });
      acks_.Send(*run_.run_id(), m.header().seq());
      last_seq_ = m.header().seq();
      if (last_seq_ % 50 == 0) {
        spdlog::info("viewpoint {}: {}, best {} inliers, robot at ({:.2f}, {:.2f})",
                     last_seq_,
                     ToString(e.state),
                     e.best_inliers,
                     e.robot_in_global.x(),
                     e.robot_in_global.y());
      }
    }
  }

  const Options& o_;
  dds::Wakeup wakeup_;
  dds::Participant participant_;
  dds::Reader<msg::RunInfoPubSubType> run_info_;
  dds::Reader<msg::GlobalMapPartPubSubType> global_map_;
  dds::Reader<msg::LocalMapPubSubType> local_map_;
  dds::Writer<msg::EstimatePubSubType> estimate_;
  dds::AckSender acks_;
  dds::RunFollower run_;
  SequenceTracker tracker_{1};
  std::optional<PlainRansac> algorithm_;
  dds::MapAssembler maps_;
  bool has_map_for_run_ = false;
  bool ready_ = false;
  std::uint64_t last_seq_ = 0;
  ShutdownCallback on_shutdown_;
};

}  // namespace reloc::example

int main(int argc, char** argv) {
  using namespace reloc;  // NOLINT: main only
  using example::Node;
  using example::Options;
  CLI::App app{"plain-ransac-relocator: an example relocator (classic RANSAC per viewpoint)"};
  Options o;
  app.add_option("--name", o.name, "Estimate key and lockstep consumer name")
      ->capture_default_str();
  AddScenarioOptions(app, o.scenario, " for the relocator section");
  app.add_option("--hypotheses", o.hypotheses, "Triangles drawn per viewpoint")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  app.add_flag("--exit-when-done", o.exit_when_done, "Exit after the run's last viewpoint");
  AddCommonOptions(app, o.common);
  InstallShutdownHandler();
  return RunMain("plain-ransac-relocator", app, argc, argv, [&] {
    SetupCommon("plain-ransac-relocator/" + o.name, o.common);
    o.relocator = o.scenario.Load().relocator();
    Node node(o);
    return node.Run();
  });
}
