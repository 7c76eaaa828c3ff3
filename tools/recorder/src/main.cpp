// recorder: writes every sample of a run of the pipeline to one file (reloc/node/recording.h;
// docs/recording.md), with the scenario the stages ran with embedded. A lockstep
// consumer (--name, default "recorder"): it acknowledges a viewpoint once that viewpoint's
// odometry, scan and ground truth are on disk, so that the source waits for it; the other
// streams are reliable and follow. It closes the file once the run's last viewpoint is recorded
// on every stream it has seen a writer of (and, with --schemes, those schemes' estimates), on a
// signal, or after --timeout-s.
#include <google/protobuf/text_format.h>
#include <spdlog/spdlog.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <set>
#include <sstream>

#include "reloc/app/logging.h"
#include "reloc/common/config_error.h"
#include "reloc/common/scenario.h"
#include "reloc/node/ack_sender.h"
#include "reloc/node/cli.h"
#include "reloc/node/endpoints.h"
#include "reloc/node/recording.h"
#include "reloc/node/run_follower.h"
#include "reloc/node/sample_file.h"
#include "reloc/node/shutdown.h"
#include "reloc/node/stage_loop.h"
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
};

template <class PubSubType>
struct Stream {
  Stream(dds::Participant& p, const char* topic, dds::RecordingTag t, dds::Wakeup* w)
      : reader(p, topic, dds::QosPreset::kStream, w), tag(t) {}
  dds::Reader<PubSubType> reader;
  dds::RecordingTag tag;
  std::vector<typename PubSubType::type> early;
  std::uint64_t last_seq = 0;
  bool seen = false;
};

class Recorder {
 public:
  explicit Recorder(const RecorderOptions& o)
      : options_(o),
        participant_("recorder/" + o.name, o.common.domain, DdsSettingsOf(o.common)),
        run_info_(participant_, topics::kRunInfo, dds::QosPreset::kLatched, &wakeup_),
        global_map_(participant_, topics::kGlobalMap, dds::QosPreset::kLatched, &wakeup_),
        odometry_(participant_, topics::kOdometry, dds::kTagOdometry, &wakeup_),
        scan_(participant_, topics::kScan, dds::kTagScan, &wakeup_),
        truth_(participant_, topics::kGroundTruth, dds::kTagGroundTruth, &wakeup_),
        features_(participant_, topics::kFeatures, dds::kTagFeatures, &wakeup_),
        local_map_(participant_, topics::kLocalMap, dds::kTagLocalMap, &wakeup_),
        estimates_(participant_, topics::kEstimate, dds::QosPreset::kStream, &wakeup_),
        acks_(participant_, o.name),
        on_shutdown_([this] { wakeup_.Notify(); }) {
    if (o.scenario.settings.empty()) {
      std::ifstream in(o.scenario.File());
      std::ostringstream text;
      text << in.rdbuf();
      scenario_text_ = text.str();
    } else {
      // The scenario the stages ran with is the file with the settings applied: embed that one.
      google::protobuf::TextFormat::PrintToString(o.scenario.Load(), &scenario_text_);
    }
  }

  int Run() {
    const bool done = dds::RunUntilDone(
        wakeup_,
        options_.timeout_s,
        [this] { Poll(); },
        [this] { return Done(); },
        [] { return std::string(); });
    if (file_) {
      file_->Flush();
      spdlog::info("{}: {} records{}", path_, records_, done ? "" : " (the run is not complete)");
    }
    acks_.WaitForAcknowledgments(std::chrono::milliseconds(2000));
    return done ? 0 : 1;
  }

 private:
  template <class PubSubType>
  void Record(dds::RecordingTag tag, const typename PubSubType::type& sample) {
    if (!file_) return;
    if (!file_->Write<PubSubType>(tag, sample)) {
      throw std::runtime_error(path_ + ": " + file_->error());
    }
    ++records_;
  }

  void Poll() {
    std::vector<msg::RunInfo> infos;
    run_info_.Take(&infos);
    for (const auto& info : infos) {
      if (run_.OnRunInfo(info)) StartRun(info);
      if (run_.run_id() && info.header().run_id() == *run_.run_id()) {
        Record<msg::RunInfoPubSubType>(dds::kTagRunInfo, info);
        finished_ = finished_ || info.finished();
      }
    }
    std::vector<msg::GlobalMapPart> parts;
    global_map_.Take(&parts);
    for (const auto& m : parts) {
      if (run_.Admit(m, &early_maps_, "global_map"))
        Record<msg::GlobalMapPartPubSubType>(dds::kTagGlobalMapPart, m);
    }
    if (!run_.run_id()) return;
    if (!ready_sent_ && odometry_.reader.matched() > 0 && scan_.reader.matched() > 0) {
      acks_.Send(*run_.run_id(), 0);
      ready_sent_ = true;
    }
    Drain(odometry_, "odometry");
    Drain(scan_, "scan");
    Drain(truth_, "ground_truth");
    Drain(features_, "features");
    Drain(local_map_, "local_map");
    std::vector<msg::Estimate> estimates;
    estimates_.Take(&estimates);
    for (const auto& e : estimates) {
      if (run_.Admit(e, &early_estimates_, "estimate")) AcceptEstimate(e);
    }
    // Acknowledge what is on disk: the sensor streams of every viewpoint up to `done`.
    const std::uint64_t done = std::min(
        {odometry_.last_seq, scan_.last_seq, truth_.seen ? truth_.last_seq : scan_.last_seq});
    if (done > acked_) {
      file_->Flush();
      for (std::uint64_t seq = acked_ + 1; seq <= done; ++seq) acks_.Send(*run_.run_id(), seq);
      acked_ = done;
    }
  }

  template <class PubSubType>
  void Drain(Stream<PubSubType>& stream, const char* topic) {
    std::vector<typename PubSubType::type> samples;
    stream.reader.Take(&samples);
    for (const auto& s : samples) {
      if (run_.Admit(s, &stream.early, topic)) Accept(stream, s);
    }
  }

  template <class PubSubType>
  void Accept(Stream<PubSubType>& stream, const typename PubSubType::type& s) {
    Record<PubSubType>(stream.tag, s);
    stream.seen = true;
    stream.last_seq = std::max(stream.last_seq, static_cast<std::uint64_t>(s.header().seq()));
  }

  void AcceptEstimate(const msg::Estimate& e) {
    Record<msg::EstimatePubSubType>(dds::kTagEstimate, e);
    last_estimate_[e.scheme()] = std::max(last_estimate_[e.scheme()], e.header().seq());
  }

  template <class PubSubType>
  void ReplayEarly(Stream<PubSubType>& stream) {
    run_.Replay(&stream.early,
                [this, &stream](const typename PubSubType::type& s) { Accept(stream, s); });
  }

  void StartRun(const msg::RunInfo& info) {
    std::filesystem::create_directories(options_.out_dir);
    std::ostringstream name;
    name << options_.out_dir << "/" << info.scenario_name() << "-" << std::hex
         << info.header().run_id() << ".relocrec";
    path_ = name.str();
    file_ = std::make_unique<dds::SampleFileWriter>(path_, false);
    if (!file_->ok()) throw ConfigError(file_->error());
    const std::string format = dds::kRecordingFormat;
    file_->WriteRecord(dds::kTagFormat,
                       reinterpret_cast<const unsigned char*>(format.data()),
                       static_cast<std::uint32_t>(format.size()));
    file_->WriteRecord(dds::kTagScenario,
                       reinterpret_cast<const unsigned char*>(scenario_text_.data()),
                       static_cast<std::uint32_t>(scenario_text_.size()));
    records_ = 0;
    acked_ = 0;
    ready_sent_ = false;
    finished_ = false;
    last_estimate_.clear();
    for (auto* s : {&odometry_.last_seq,
                    &scan_.last_seq,
                    &truth_.last_seq,
                    &features_.last_seq,
                    &local_map_.last_seq}) {
      *s = 0;
    }
    spdlog::info("recording run {:016x} ('{}', {} viewpoints) to {}",
                 info.header().run_id(),
                 info.scenario_name(),
                 info.viewpoint_count(),
                 path_);
    run_.Replay(&early_maps_, [this](const msg::GlobalMapPart& m) {
      Record<msg::GlobalMapPartPubSubType>(dds::kTagGlobalMapPart, m);
    });
    ReplayEarly(odometry_);
    ReplayEarly(scan_);
    ReplayEarly(truth_);
    ReplayEarly(features_);
    ReplayEarly(local_map_);
    run_.Replay(&early_estimates_, [this](const msg::Estimate& e) { AcceptEstimate(e); });
  }

  bool Done() const {
    if (!run_.run_id() || !finished_) return false;
    const std::uint64_t n = run_.viewpoint_count();
    auto complete = [n](bool matched, bool seen, std::uint64_t last) {
      return !(matched || seen) || last >= n;
    };
    if (!complete(true, true, odometry_.last_seq) || !complete(true, true, scan_.last_seq) ||
        !complete(truth_.reader.matched() > 0, truth_.seen, truth_.last_seq) ||
        !complete(features_.reader.matched() > 0, features_.seen, features_.last_seq) ||
        !complete(local_map_.reader.matched() > 0, local_map_.seen, local_map_.last_seq)) {
      return false;
    }
    for (const auto& s : options_.schemes) {
      const auto it = last_estimate_.find(s);
      if (it == last_estimate_.end() || it->second < n) return false;
    }
    return true;
  }

  const RecorderOptions& options_;
  dds::Wakeup wakeup_;
  dds::Participant participant_;
  dds::Reader<msg::RunInfoPubSubType> run_info_;
  dds::Reader<msg::GlobalMapPartPubSubType> global_map_;
  Stream<msg::OdometryPubSubType> odometry_;
  Stream<msg::ScanPubSubType> scan_;
  Stream<msg::GroundTruthPubSubType> truth_;
  Stream<msg::FeaturesPubSubType> features_;
  Stream<msg::LocalMapPubSubType> local_map_;
  dds::Reader<msg::EstimatePubSubType> estimates_;
  dds::AckSender acks_;
  dds::RunFollower run_;
  std::vector<msg::GlobalMapPart> early_maps_;
  std::vector<msg::Estimate> early_estimates_;
  std::map<std::string, std::uint64_t> last_estimate_;
  std::string scenario_text_;
  std::string path_;
  std::unique_ptr<dds::SampleFileWriter> file_;
  std::uint64_t records_ = 0;
  std::uint64_t acked_ = 0;
  bool ready_sent_ = false;
  bool finished_ = false;
  ShutdownCallback on_shutdown_;
};

}  // namespace
}  // namespace reloc

int main(int argc, char** argv) {
  reloc::InstallShutdownHandler();
  CLI::App app{"recorder: every sample of a pipeline run to one file, the scenario embedded"};
  reloc::RecorderOptions options;
  app.add_option("--out", options.out_dir, "Folder for the recording (SCENARIO-RUNID.relocrec)")
      ->required();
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
