// plain-ransac-relocator: an example of a relocator written against the pipeline's topics, to
// run beside (or instead of) ransac-relocator. Its algorithm is the classic, non-incremental
// RANSAC the paper improves on: at every viewpoint it draws --hypotheses random triangles from
// the features observed at that viewpoint, matches each to congruent map triangles, scores every
// candidate on the whole local map and keeps the best one seen so far. No preemption, no memory
// of scores: a baseline, and a template for your own (docs/swapping.md).
//
// The topics' protocol (follow the newest run, assemble the latched global map from its parts,
// one estimate per local map keyed by --name, lockstep acknowledgements, repeats dropped, bad
// input counted) is the relocator-stage skeleton's (reloc/node/relocator_stage.h): a relocator
// is a RelocatorCore, what a new run, a whole global map and one local map do.

#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <chrono>
#include <optional>
#include <random>

#include "reloc/common/config_error.h"
#include "reloc/common/scenario.h"
#include "reloc/node/cli.h"
#include "reloc/node/relocator_stage.h"
#include "reloc/node/shutdown.h"
#include "reloc/relocator/incremental_ransac.h"
#include "reloc/relocator/rigid_fit.h"

namespace reloc::example {
using relocator::GlobalMapIndex;

struct Options {
  dds::RelocatorStageOptions stage;  // name, map wait, exit when done, DDS
  ScenarioOptions scenario;          // --scenario, --set
  int hypotheses = 200;              // triangles drawn per viewpoint
  config::Relocator relocator;       // the scenario's: inlier radius, triangle sides and tolerance
};

// The algorithm: no DDS in here.
class PlainRansac {
 public:
  PlainRansac(const config::Relocator& options, int hypotheses, std::uint64_t seed)
      : options_(options), hypotheses_(hypotheses), rng_(seed) {}

  void SetMap(const GlobalMap& map) { index_ = std::make_shared<GlobalMapIndex>(map, options_); }
  bool has_map() const { return index_ != nullptr; }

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

// The algorithm on the relocator-stage skeleton, which speaks the topics' protocol.
class PlainRansacCore : public dds::RelocatorCore {
 public:
  explicit PlainRansacCore(const Options& o) : o_(o) {}

  void Reset(std::uint64_t seed) override { algorithm_.emplace(o_.relocator, o_.hypotheses, seed); }

  bool SetGlobalMap(const GlobalMap& map, std::string* why) override {
    if (map.landmarks.size() < 3) {
      *why = "fewer than 3 landmarks";
      return false;
    }
    algorithm_->SetMap(map);
    return true;
  }

  bool has_map() const override { return algorithm_ && algorithm_->has_map(); }

  std::optional<Estimate> Process(const LocalMap& local) override {
    return algorithm_->Process(local);
  }

  std::string Stats() const override { return "plain RANSAC"; }

 private:
  const Options& o_;
  std::optional<PlainRansac> algorithm_;
};

}  // namespace reloc::example

int main(int argc, char** argv) {
  using namespace reloc;  // NOLINT: main only
  using example::Options;
  CLI::App app{"plain-ransac-relocator: an example relocator (classic RANSAC per viewpoint)"};
  Options o;
  o.stage.name = "plain-ransac";
  app.add_option("--name", o.stage.name, "Estimate key and lockstep consumer name")
      ->capture_default_str();
  AddScenarioOptions(app, o.scenario, " for the relocator section");
  app.add_option("--hypotheses", o.hypotheses, "Triangles drawn per viewpoint")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  dds::AddRelocatorStageOptions(app, o.stage);
  InstallShutdownHandler();
  return RunMain("plain-ransac-relocator", app, argc, argv, [&] {
    SetupCommon("plain-ransac-relocator/" + o.stage.name, o.stage.common);
    o.relocator = o.scenario.Load().relocator();
    spdlog::info(
        "plain-ransac-relocator '{}': {} triangles per viewpoint", o.stage.name, o.hypotheses);
    // One core per robot of a run.
    return dds::RunRelocatorStage(
        o.stage, [&](std::uint32_t) { return std::make_unique<example::PlainRansacCore>(o); });
  });
}
