#include "reloc/seif/seif_node.h"

#include <spdlog/spdlog.h>

#include <utility>

#include "FeaturesPubSubTypes.h"
#include "LocalMapPubSubTypes.h"
#include "reloc/common/local_map_delta.h"
#include "reloc/common/rng.h"
#include "reloc/node/convert.h"
#include "reloc/node/paired_stage.h"
#include "reloc/node/topics.h"
#include "reloc/seif/local_mapper.h"

namespace reloc::seif {
namespace {

// SEIF on the paired-stage skeleton: features and their odometry in, the local map out. Every
// viewpoint gets a local map, also one whose features or odometry never came: the relocator and
// the evaluator see no gap, only a viewpoint that observed nothing. One per robot of a run, each
// with a map of its own (a new map id: consumers start over on it).
class SeifCore : public dds::PairedCore<Features, msg::LocalMap> {
 public:
  SeifCore(const config::Scenario& scenario, std::uint32_t keyframe_every, std::uint32_t robot)
      : robot_(robot), mapper_(scenario.seif(), scenario.laser()), encoder_(keyframe_every) {}

  std::optional<msg::LocalMap> Handle(const Paired& viewpoint) override {
    LocalMapUpdate update;
    if (viewpoint.complete()) {
      update = mapper_.Process(*viewpoint.odometry, *viewpoint.observation);
    } else if (viewpoint.odometry) {
      spdlog::warn("viewpoint {}: features never arrived; the robot moved by odometry only",
                   viewpoint.seq);
      update = mapper_.Coast(*viewpoint.odometry);
    } else {
      spdlog::warn(
          "viewpoint {}: odometry never arrived; its features are dropped and the last step is "
          "predicted again with the lost-step noise",
          viewpoint.seq);
      StampedSeq stamp;
      stamp.seq = viewpoint.seq;
      stamp.robot = robot_;
      if (viewpoint.observation) stamp = viewpoint.observation->stamp;
      update = mapper_.LoseStep(stamp);
    }
    LocalMap map = ToLocalMap(update);
    map.map_id = map_id_;
    LocalMap sent;
    LocalMapDelta delta;
    encoder_.Encode(std::move(map), &sent, &delta);
    ++(delta.delta ? deltas_ : keyframes_);
    return ToIdl(sent, delta);
  }

  void RequestWhole() override {
    encoder_.RequestKeyframe();
    ++requested_;
  }

  std::string Stats() const override {
    const auto& s = mapper_.stats();
    return fmt::format(
        "{} landmarks; {} associations, {} landmarks created, {} provisional dropped, {} lost "
        "steps, {} returns of landmarks not yet confirmed static; local maps sent {} whole ({} "
        "asked for), {} as deltas; rejected: {} returns, {} odometry",
        mapper_.filter().landmark_count(),
        s.associations,
        s.landmarks_created,
        s.provisional_dropped,
        s.lost_steps,
        s.unconfirmed_returns,
        keyframes_,
        requested_,
        deltas_,
        s.rejected_returns,
        s.rejected_odometry);
  }

 private:
  const std::uint32_t robot_;
  LocalMapper mapper_;
  std::uint64_t map_id_ = NewRandomId();  // new whenever this process starts a map
  LocalMapEncoder encoder_;
  std::uint64_t keyframes_ = 0, deltas_ = 0, requested_ = 0;
};

}  // namespace

int RunSeifNode(const SeifNodeOptions& options) {
  spdlog::info("seif '{}': {} active landmarks at most, association gate {}",
               options.stage.name,
               options.scenario.seif().max_active_landmarks(),
               options.scenario.seif().association_chi2());
  dds::PairedStage<msg::FeaturesPubSubType, Features, msg::LocalMapPubSubType> stage(
      options.stage,
      options.common,
      {topics::kFeatures,
       "features",
       topics::kLocalMap,
       "local maps",
       dds::kLocalMapWriterHistory,
       true},
      [&](std::uint32_t robot) {
        return std::make_unique<SeifCore>(options.scenario, options.keyframe_every, robot);
      });
  return stage.Run();
}

void AddSeifOptions(CLI::App& app, SeifCli& cli) {
  AddScenarioOptions(app, cli.scenario, " for the seif and laser sections");
  AddStageOptions(app, cli.node.stage);
  app.add_option("--keyframe-every",
                 cli.node.keyframe_every,
                 "Also send the local map whole every N viewpoints (1: always whole; 0: only at a "
                 "map's start and when a consumer asks, keyframe_request)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  AddCommonOptions(app, cli.node.common);
}

void ApplySeifOptions(SeifCli& cli) { cli.node.scenario = cli.scenario.Load(); }

}  // namespace reloc::seif
