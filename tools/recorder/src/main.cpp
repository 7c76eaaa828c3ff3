// recorder: writes every sample of a run of the pipeline to one MCAP file (reloc/node/recording.h;
// docs/recording.md), with the scenario the stages ran with embedded. A lockstep
// consumer (--name, default "recorder"): it acknowledges a viewpoint once that viewpoint's
// odometry, scan and ground truth are in the recording, so that the source waits for it (a
// chunk goes to disk once it holds --chunk-kib or has been open for a second); the other
// streams are reliable and follow. It closes the file once the run's last viewpoint is recorded
// on every stream it has seen a writer of (and, with --schemes, those schemes' estimates), on a
// signal, or after --timeout-s.
#include <google/protobuf/text_format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <memory>
#include <sstream>

#include "reloc/app/logging.h"
#include "reloc/common/config_error.h"
#include "reloc/common/scenario.h"
#include "reloc/node/cli.h"
#include "reloc/node/collector.h"
#include "reloc/node/live_scene.h"
#include "reloc/node/recording.h"
#include "reloc/node/shutdown.h"
#include "reloc/node/topics.h"

namespace reloc {
namespace {

struct RecorderOptions {
  CommonOptions common;
  std::string out_dir;
  ScenarioOptions scenario;  // --scenario, --set: as the stages ran with
  std::string name = "recorder";
  std::vector<std::string> schemes;
  double timeout_s = 0.0;
  std::string compression = "zstd";
  std::size_t chunk_kib = 1024;
  bool no_viz = false;
};

// A chunk open longer than this is written out: a recorder killed loses at most that much.
constexpr auto kChunkOpenAtMost = std::chrono::seconds(1);

// What the recorder knows of one stream of the run.
struct StreamProgress {
  explicit StreamProgress(dds::RecordingTag t) : tag(t) {}
  dds::RecordingTag tag;
  std::map<std::uint32_t, std::uint64_t> last_seq;  // by robot
  bool seen = false;
  std::uint64_t Last(std::uint32_t robot) const {
    const auto it = last_seq.find(robot);
    return it == last_seq.end() ? 0 : it->second;
  }
  std::function<int()> matched;  // writers of the stream
};

class Recorder {
 public:
  explicit Recorder(const RecorderOptions& o)
      : options_(o), stage_("recorder/" + o.name, o.common, o.name) {
    if (o.scenario.settings.empty()) {
      std::ifstream in(o.scenario.File());
      std::ostringstream text;
      text << in.rdbuf();
      scenario_text_ = text.str();
    } else {
      // The scenario the stages ran with is the file with the settings applied: embed that one.
      google::protobuf::TextFormat::PrintToString(o.scenario.Load(), &scenario_text_);
    }
    stage_.Follow<msg::GlobalMapPartPubSubType>(
        topics::kGlobalMap, dds::QosPreset::kLatched, [this](const msg::GlobalMapPart& m) {
          Record<msg::GlobalMapPartPubSubType>(dds::kTagGlobalMapPart, m);
          RecordViz(live_.OnMapPart(m));
        });
    Follow<msg::OdometryPubSubType>(topics::kOdometry, &odometry_, true);
    Follow<msg::ScanPubSubType>(topics::kScan, &scan_, true);
    Follow<msg::GroundTruthPubSubType>(
        topics::kGroundTruth, &truth_, false, [this](const msg::GroundTruth& t) {
          RecordViz(live_.OnTruth(t));
        });
    Follow<msg::FeaturesPubSubType>(topics::kFeatures, &features_);
    Follow<msg::LocalMapPubSubType>(
        topics::kLocalMap, &local_map_, false, [this](const msg::LocalMap& m) {
          live_.OnLocalMap(m);
        });
    stage_.Follow<msg::EstimatePubSubType>(
        topics::kEstimate, dds::QosPreset::kStream, [this](const msg::Estimate& e) {
          Record<msg::EstimatePubSubType>(dds::kTagEstimate, e);
          RecordViz(live_.OnEstimate(e));
          auto& last = last_estimate_[e.scheme()][e.header().robot()];
          last = std::max(last, e.header().seq());
        });
  }

  int Run() {
    const bool done = stage_.Run(options_.timeout_s,
                                 {[this](const msg::RunInfo& info, bool starts) {
                                    if (starts) StartRun(info);
                                    Record<msg::RunInfoPubSubType>(dds::kTagRunInfo, info);
                                  },
                                  [this] { Acknowledge(); },
                                  [this] { return Done(); },
                                  [] { return std::string(); }});
    if (file_) {
      if (!file_->Close()) spdlog::error("{}", file_->error());
      spdlog::info("{}: {} samples{}", path_, records_, done ? "" : " (the run is not complete)");
    }
    stage_.Flush();
    return done ? 0 : 1;
  }

 private:
  // `also`: what else to do with each sample once it is recorded.
  template <class PubSubType>
  void Follow(const char* topic,
              StreamProgress* stream,
              bool needed_for_ready = false,
              std::function<void(const typename PubSubType::type&)> also = nullptr) {
    const auto& reader = stage_.Follow<PubSubType>(
        topic,
        dds::QosPreset::kStream,
        [this, stream, also](const typename PubSubType::type& s) {
          Record<PubSubType>(stream->tag, s);
          if (also) also(s);
          stream->seen = true;
          auto& last = stream->last_seq[s.header().robot()];
          last = std::max(last, std::uint64_t{s.header().seq()});
        },
        needed_for_ready);
    stream->matched = [&reader] { return reader.matched(); };
  }

  template <class PubSubType>
  void Record(dds::RecordingTag tag, const typename PubSubType::type& sample) {
    if (!file_) return;
    if (!file_->Write<PubSubType>(tag, sample)) {
      throw std::runtime_error(file_->error().empty() ? path_ + ": a sample that does not serialize"
                                                      : file_->error());
    }
    ++records_;
    if (std::chrono::steady_clock::now() - chunk_opened_ >= kChunkOpenAtMost) CloseChunk();
  }

  void RecordViz(const std::vector<viz::VizMessage>& messages) {
    if (!file_) return;
    for (const auto& m : messages) {
      if (!file_->WriteViz(m)) throw std::runtime_error(file_->error());
    }
  }

  void CloseChunk() {
    if (!file_->CloseChunk()) throw std::runtime_error(file_->error());
    chunk_opened_ = std::chrono::steady_clock::now();
  }

  // Acknowledges what is recorded: each robot's sensor streams of every viewpoint up to `done`.
  void Acknowledge() {
    if (!file_) return;
    for (const auto& [robot, count] : stage_.run().robots()) {
      const std::uint64_t done = std::min({odometry_.Last(robot),
                                           scan_.Last(robot),
                                           truth_.seen ? truth_.Last(robot) : scan_.Last(robot)});
      auto& acked = acked_[robot];
      if (done <= acked) continue;
      for (std::uint64_t seq = acked + 1; seq <= done; ++seq) stage_.Acknowledge(robot, seq);
      acked = done;
    }
  }

  void StartRun(const msg::RunInfo& info) {
    std::filesystem::create_directories(options_.out_dir);
    std::ostringstream name;
    name << options_.out_dir << "/" << info.scenario_name() << "-" << std::hex
         << info.header().run_id() << ".mcap";
    path_ = name.str();
    live_.Reset();
    if (file_ && !file_->Close()) spdlog::error("{}", file_->error());
    mcap::WriterOptions mcap_options;
    mcap_options.library = "reloc recorder";
    mcap_options.compression = *mcap::ParseCompression(options_.compression);
    mcap_options.chunk_bytes = options_.chunk_kib * 1024;
    file_ = std::make_unique<dds::RecordingWriter>(path_, scenario_text_, mcap_options);
    if (!file_->ok()) throw ConfigError(file_->error());
    chunk_opened_ = std::chrono::steady_clock::now();
    records_ = 0;
    acked_.clear();
    last_estimate_.clear();
    for (auto* s : {&odometry_, &scan_, &truth_, &features_, &local_map_}) s->last_seq.clear();
    spdlog::info("recording run {:016x} ('{}', {} viewpoints) to {}",
                 info.header().run_id(),
                 info.scenario_name(),
                 info.viewpoint_count(),
                 path_);
  }

  // The run is finished and its last viewpoint recorded on every stream that has a writer or has
  // delivered (and, with --schemes, from those schemes).
  bool Done() const {
    const auto& run = stage_.run();
    if (!run.run_id() || !run.finished()) return false;
    for (const auto& [robot, n] : run.robots()) {
      for (const auto* s : {&odometry_, &scan_, &truth_, &features_, &local_map_}) {
        const bool required = s == &odometry_ || s == &scan_ || s->seen || s->matched() > 0;
        if (required && s->Last(robot) < n) return false;
      }
      for (const auto& s : options_.schemes) {
        const auto it = last_estimate_.find(s);
        if (it == last_estimate_.end()) return false;
        const auto last = it->second.find(robot);
        if (last == it->second.end() || last->second < n) return false;
      }
    }
    return true;
  }

  const RecorderOptions& options_;
  dds::Collector stage_;
  StreamProgress odometry_{dds::kTagOdometry};
  StreamProgress scan_{dds::kTagScan};
  StreamProgress truth_{dds::kTagGroundTruth};
  StreamProgress features_{dds::kTagFeatures};
  StreamProgress local_map_{dds::kTagLocalMap};
  std::map<std::string, std::map<std::uint32_t, std::uint64_t>> last_estimate_;  // by robot
  // The local maps of the run recorded (a recording replays from its local maps only from a whole
  // one of each robot on: a recorder that joined late asks SEIF for one) and the visualization.
  dds::LiveScene live_{stage_.participant(), "recorder/" + options_.name, !options_.no_viz};
  std::string scenario_text_;
  std::string path_;
  std::unique_ptr<dds::RecordingWriter> file_;
  std::chrono::steady_clock::time_point chunk_opened_;
  std::uint64_t records_ = 0;
  std::map<std::uint32_t, std::uint64_t> acked_;  // by robot
};

}  // namespace
}  // namespace reloc

int main(int argc, char** argv) {
  reloc::InstallShutdownHandler();
  CLI::App app{"recorder: every sample of a pipeline run to one file, the scenario embedded"};
  reloc::RecorderOptions options;
  app.add_option("--out", options.out_dir, "Folder for the recording (SCENARIO-RUNID.mcap)")
      ->required();
  app.add_option("--compression", options.compression, "Chunk compression")
      ->check(CLI::IsMember({"zstd", "none"}))
      ->capture_default_str();
  app.add_flag("--no-viz",
               options.no_viz,
               "Leave out the visualization channels (Foxglove's schemas: maps, poses, paths, "
               "hypotheses; docs/recording.md)");
  app.add_option("--chunk-kib",
                 options.chunk_kib,
                 "Write a chunk once it holds this many KiB (before compression)")
      ->check(CLI::Range(std::size_t{1}, std::size_t{1} << 20))
      ->capture_default_str();
  reloc::AddScenarioOptions(
      app, options.scenario, " the stages run with, embedded in the recording");
  app.add_option("--name", options.name, "Lockstep consumer name")->capture_default_str();
  app.add_option("--schemes",
                 options.schemes,
                 "Also wait for these relocators' last estimates before closing (comma-separated)")
      ->delimiter(',');
  app.add_option("--timeout-s", options.timeout_s, "Give up after this long (0: never)")
      ->check(CLI::NonNegativeNumber);
  reloc::AddCommonOptions(app, options.common);
  return reloc::RunMain("recorder", app, argc, argv, [&] {
    reloc::SetupCommon("recorder", options.common);
    options.scenario.Load();  // the one embedded: valid
    reloc::Recorder recorder(options);
    return recorder.Run();
  });
}
