#include "monitor.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <fstream>
#include <iomanip>
#include <map>
#include <sstream>

#include "EstimatePubSubTypes.h"
#include "FeaturesPubSubTypes.h"
#include "GlobalMapPubSubTypes.h"
#include "GroundTruthPubSubTypes.h"
#include "LocalMapPubSubTypes.h"
#include "OdometryPubSubTypes.h"
#include "RunInfoPubSubTypes.h"
#include "ScanPubSubTypes.h"
#include "reloc/common/local_map_delta.h"
#include "reloc/common/sequence.h"
#include "reloc/eval/detection_quality.h"
#include "reloc/node/ack_sender.h"
#include "reloc/node/convert.h"
#include "reloc/node/endpoints.h"
#include "reloc/node/health.h"
#include "reloc/node/keyframe_request.h"
#include "reloc/node/map_parts.h"
#include "reloc/node/shutdown.h"
#include "reloc/node/topics.h"

namespace reloc::monitor {
namespace {

using Clock = std::chrono::steady_clock;

// One stream's sequence bookkeeping, restricted to the current run.
struct StreamBook {
  const char* name;
  SequenceTracker tracker;
  std::uint64_t foreign = 0;       // samples of another run
  std::uint64_t other_robots = 0;  // samples of a robot not watched

  // True when the sample is the next one of this run's robot (gaps are accepted and counted).
  bool Accept(std::uint64_t run_id, std::uint32_t robot, const msg::Header& header) {
    if (header.run_id() != run_id) {
      ++foreign;
      return false;
    }
    if (header.robot() != robot) {
      ++other_robots;
      return false;
    }
    const auto verdict = tracker.Observe(header.seq());
    if (verdict == SequenceTracker::Verdict::kGap) {
      spdlog::warn("{}: gap before seq {}", name, header.seq());
    } else if (verdict == SequenceTracker::Verdict::kDuplicate ||
               verdict == SequenceTracker::Verdict::kStale) {
      spdlog::warn("{}: {} seq {}",
                   name,
                   verdict == SequenceTracker::Verdict::kDuplicate ? "duplicate" : "out-of-order",
                   header.seq());
      return false;
    }
    return true;
  }
  std::uint64_t last() const { return tracker.next_expected() - 1; }
  bool clean() const {
    return tracker.missing() == 0 && tracker.duplicates() == 0 && tracker.stale() == 0;
  }
  std::string Json() const {
    std::ostringstream out;
    out << "{\"accepted\": " << tracker.accepted() << ", \"missing\": " << tracker.missing()
        << ", \"duplicates\": " << tracker.duplicates() << ", \"out_of_order\": " << tracker.stale()
        << ", \"other_runs\": " << foreign << "}";
    return out.str();
  }
};

class Monitor {
 public:
  explicit Monitor(const MonitorOptions& options)
      : options_(options),
        participant_(
            "topic-monitor/" + options.name, options.common.domain, DdsSettingsOf(options.common)),
        run_info_(participant_, topics::kRunInfo, dds::QosPreset::kLatched, &wakeup_),
        global_map_(participant_, topics::kGlobalMap, dds::QosPreset::kLatched, &wakeup_),
        odometry_(participant_, topics::kOdometry, dds::QosPreset::kStream, &wakeup_),
        scan_(participant_, topics::kScan, dds::QosPreset::kStream, &wakeup_),
        ground_truth_(participant_, topics::kGroundTruth, dds::QosPreset::kStream, &wakeup_),
        on_shutdown_([this] { wakeup_.Notify(); }) {
    odometry_.set_latency_log(&latency_["odometry"]);
    scan_.set_latency_log(&latency_["scan"]);
    ground_truth_.set_latency_log(&latency_["ground_truth"]);
    if (options.features) {
      features_ = std::make_unique<dds::Reader<msg::FeaturesPubSubType>>(
          participant_, topics::kFeatures, dds::QosPreset::kStream, &wakeup_);
      features_->set_latency_log(&latency_["features"]);
    }
    if (options.local_map) {
      local_map_ = std::make_unique<dds::Reader<msg::LocalMapPubSubType>>(
          participant_, topics::kLocalMap, dds::QosPreset::kStream, &wakeup_);
      local_map_->set_latency_log(&latency_["local_map"]);
      keyframes_ = std::make_unique<dds::KeyframeAsker>(participant_, options.name);
    }
    if (options.ack) {
      acks_ = std::make_unique<dds::AckSender>(participant_, options.name);
    }
    if (!options.estimates.empty()) {
      estimate_ = std::make_unique<dds::Reader<msg::EstimatePubSubType>>(
          participant_, topics::kEstimate, dds::QosPreset::kStream, &wakeup_);
      estimate_->set_latency_log(&latency_["estimate"]);
      for (const auto& name : options.estimates) {
        estimate_books_.emplace(
            name, EstimateBook{StreamBook{name.c_str(), SequenceTracker(1)}, msg::Estimate()});
      }
    }
  }

  int Run() {
    const auto start = Clock::now();
    const auto deadline = start + std::chrono::duration_cast<Clock::duration>(
                                      std::chrono::duration<double>(options_.timeout_s));
    bool complete = false;
    while (!ShutdownRequested() && Clock::now() < deadline) {
      Poll();
      if (options_.map_only ? map_size_.has_value() : Complete()) {
        complete = true;
        break;
      }
      Heartbeat();
      wakeup_.WaitFor(std::chrono::milliseconds(200));
    }
    elapsed_s_ = std::chrono::duration<double>(Clock::now() - start).count();
    if (!complete) {
      spdlog::error("{} after {:.1f} s: {} of {} viewpoints complete",
                    ShutdownRequested() ? "stopped" : "timed out",
                    elapsed_s_,
                    done_,
                    expected_viewpoints_);
    }
    const bool clean = odometry_book_.clean() && scan_book_.clean() && truth_book_.clean() &&
                       (!features_ || features_book_.clean()) &&
                       (!local_map_ || local_map_book_.clean()) && EstimatesClean();
    if (acks_) acks_->WaitForAcknowledgments(std::chrono::milliseconds(2000));
    WriteSummary(complete, clean);
    for (const auto& [topic, log] : latency_) {
      if (log.count() == 0) continue;
      spdlog::info("latency {}: p50 {:.0f} us, p99 {:.0f} us ({} samples; {:.1f} viewpoints/s)",
                   topic,
                   log.QuantileUs(0.5),
                   log.QuantileUs(0.99),
                   log.count(),
                   elapsed_s_ > 0 ? static_cast<double>(done_) / elapsed_s_ : 0.0);
    }
    if (complete && !options_.map_only) {
      spdlog::info(
          "all {} viewpoints arrived: {} returns in all, {} from moving objects; "
          "missing {}, duplicated {}, out of order {}",
          done_,
          returns_,
          moving_returns_,
          odometry_book_.tracker.missing() + scan_book_.tracker.missing() +
              truth_book_.tracker.missing(),
          odometry_book_.tracker.duplicates() + scan_book_.tracker.duplicates() +
              truth_book_.tracker.duplicates(),
          odometry_book_.tracker.stale() + scan_book_.tracker.stale() +
              truth_book_.tracker.stale());
      for (const auto& [name, book] : estimate_books_) {
        const auto& e = book.last;
        spdlog::info("estimate '{}': {} at viewpoint {}, robot at ({:.2f}, {:.2f}), error {:.3f} m",
                     name,
                     StateName(e.state()),
                     e.header().seq(),
                     e.robot_in_global().x_m(),
                     e.robot_in_global().y_m(),
                     ErrorOf(e));
      }
      if (features_) {
        spdlog::info(
            "features: precision {:.5f}, recall {:.5f}, {} of {} moving-object returns "
            "passed (viewpoints 2..{})",
            quality_.precision(),
            quality_.recall(),
            quality_.moving_emitted,
            quality_.moving_returns,
            done_);
      }
    }
    return complete && clean ? 0 : 1;
  }

  bool StageStreamsMatched() const {
    return (!features_ || features_->matched() > 0) && (!local_map_ || local_map_->matched() > 0) &&
           (!estimate_ || estimate_->matched() >= static_cast<int>(options_.estimates.size()));
  }

 private:
  void Poll() {
    std::vector<msg::RunInfo> infos;
    run_info_.Take(&infos);
    for (const auto& info : infos) OnRunInfo(info);
    if (!run_id_) return;  // stream samples wait in the readers until the run is known

    std::vector<msg::GlobalMapPart> parts;
    global_map_.Take(&parts);
    // A new run's map may come before its run_info, in parts in any order: the assembler keeps
    // them by run until this run's is whole.
    for (const auto& part : parts) {
      if (const auto why = maps_.Add(part); !why.empty()) {
        if (maps_.refused() == 1) {
          spdlog::warn("global map part refused: {} (further ones counted)", why);
        }
      } else if (part.header().run_id() == *run_id_) {
        map_parts_ = part.part_count();
      }
    }
    if (!map_size_) {
      if (auto map = maps_.TakeWhole(*run_id_)) {
        map_size_ = map->landmarks.size();
        spdlog::info("global map: {} landmarks in {} parts, in [{}, {}] x [{}, {}]",
                     map->landmarks.size(),
                     map_parts_,
                     map->mapped_area.min_x_m,
                     map->mapped_area.max_x_m,
                     map->mapped_area.min_y_m,
                     map->mapped_area.max_y_m);
      }
    }
    if (options_.map_only) return;
    // Ready once the map is in and every stage stream it watches has a writer: a source that
    // waits for this ready cannot outrun a reader still being matched.
    if (acks_ && !ready_sent_ && map_size_ && StageStreamsMatched()) {
      SendAck(0);
      ready_sent_ = true;
    }

    std::vector<msg::Odometry> odometry;
    odometry_.Take(&odometry);
    for (const auto& o : odometry) odometry_book_.Accept(*run_id_, robot_, o.header());
    std::vector<msg::Scan> scans;
    scan_.Take(&scans);
    for (const auto& s : scans) {
      if (scan_book_.Accept(*run_id_, robot_, s.header())) returns_ += s.returns().size();
    }
    std::vector<msg::GroundTruth> truths;
    ground_truth_.Take(&truths);
    for (const auto& t : truths) {
      if (!truth_book_.Accept(*run_id_, robot_, t.header())) continue;
      if (estimate_) true_poses_[t.header().seq()] = FromIdl(t.robot_in_world());
      for (const auto& r : t.returns()) moving_returns_ += r.object_id() >= 0 ? 1 : 0;
      last_truth_ = t;
      if (features_) truths_by_seq_[t.header().seq()] = FromIdl(t);
    }
    if (features_) TakeFeatures();

    std::uint64_t now_done =
        std::min({odometry_book_.last(), scan_book_.last(), truth_book_.last()});
    if (features_) now_done = std::min(now_done, features_book_.last());
    if (local_map_) {
      std::vector<msg::LocalMap> local_maps;
      local_map_->Take(&local_maps);
      for (auto& m : local_maps) {
        if (!local_map_book_.Accept(*run_id_, robot_, m.header())) continue;
        AddLocalMap(m);
        last_local_map_ = std::move(m);
      }
      now_done = std::min(now_done, local_map_book_.last());
    }
    if (estimate_) {
      std::vector<msg::Estimate> estimates;
      estimate_->Take(&estimates);
      for (auto& e : estimates) {
        const auto it = estimate_books_.find(e.scheme());
        if (it == estimate_books_.end()) {
          ++estimates_unexpected_;
          continue;
        }
        if (it->second.book.Accept(*run_id_, robot_, e.header())) it->second.last = std::move(e);
      }
      for (const auto& [name, book] : estimate_books_)
        now_done = std::min(now_done, book.book.last());
    }
    if (now_done > done_) {
      done_ = now_done;
      if (acks_ && ready_sent_) SendAck(done_);
      if (done_ % options_.progress_every == 0 || done_ == expected_viewpoints_) {
        const auto& pose = last_truth_.robot_in_world();
        spdlog::info("viewpoint {}/{}: {} returns, robot at ({:.1f}, {:.1f})",
                     done_,
                     expected_viewpoints_,
                     last_truth_.returns().size(),
                     pose.x_m(),
                     pose.y_m());
      }
    }
  }

  // The whole map (deltas applied) and the sample's size on the wire, at a few viewpoints.
  // (`m` is not changed: Fast DDS's size provider takes a pointer to non-const.)
  void AddLocalMap(msg::LocalMap& m) {
    LocalMap whole;
    const auto result = local_map_decoder_.Apply(FromIdl(m), DeltaOf(m), &whole);
    if (LocalMapDecoder::Whole(result)) {
      keyframes_->Used(m.header().robot());
    } else {
      keyframes_->CannotUse(m);  // joined late: SEIF is asked for a whole one
    }
    // -1: a delta on a map not held (joined late).
    last_local_map_features_ =
        LocalMapDecoder::Whole(result) ? static_cast<long long>(whole.features.size()) : -1;
    msg::LocalMapPubSubType type;
    const std::uint64_t bytes = type.getSerializedSizeProvider(&m)();
    local_map_bytes_total_ += bytes;
    local_map_bytes_max_ = std::max(local_map_bytes_max_, bytes);
    // Per viewpoint around 50, 400 and 5000: the mean over the 16 viewpoints up to each.
    for (const std::uint64_t at : {50, 400, 5000}) {
      if (m.header().seq() + 16 > at && m.header().seq() <= at) {
        local_map_bytes_at_[at].first += bytes;
        ++local_map_bytes_at_[at].second;
      }
    }
  }

  // Scores each viewpoint's features once its ground truth is here (the streams are independent,
  // so either may come first).
  void TakeFeatures() {
    std::vector<msg::Features> features;
    features_->Take(&features);
    for (const auto& f : features) {
      if (features_book_.Accept(*run_id_, robot_, f.header()))
        pending_features_[f.header().seq()] = f;
    }
    for (auto it = pending_features_.begin(); it != pending_features_.end();) {
      const auto truth = truths_by_seq_.find(it->first);
      if (truth == truths_by_seq_.end()) break;
      if (it->first > 1) {
        const auto& indices = it->second.scan_indices();
        quality_.Add(truth->second, std::vector<std::size_t>(indices.begin(), indices.end()));
      }
      truths_by_seq_.erase(truths_by_seq_.begin(), std::next(truth));
      it = pending_features_.erase(it);
    }
  }

  void OnRunInfo(const msg::RunInfo& info) {
    if (run_id_ && *run_id_ == info.header().run_id()) return;  // the same run, e.g. finished
    if (run_id_) {
      spdlog::warn("a new run {:016x} replaces run {:016x}: counting starts again",
                   info.header().run_id(),
                   *run_id_);
      ResetRunState();
    }
    run_id_ = info.header().run_id();
    // One robot of the run is watched: --robot, or the first.
    robot_ = options_.robot.value_or(info.robots().empty() ? 1 : info.robots()[0].robot());
    std::uint32_t robot_viewpoints = 0;
    for (const auto& r : info.robots()) {
      if (r.robot() == robot_) robot_viewpoints = r.viewpoint_count();
    }
    if (info.robots().size() > 1) {
      spdlog::info("the run has {} robots: watching robot {}", info.robots().size(), robot_);
      if (acks_) {
        spdlog::error(
            "--ack in a run of several robots: the monitor watches one robot and cannot "
            "acknowledge the others' viewpoints");
      }
    }
    expected_viewpoints_ = options_.viewpoints.value_or(robot_viewpoints);
    spdlog::info("run {:016x}: scenario '{}', seed {}, change ratio {}, {} viewpoints ({})",
                 *run_id_,
                 info.scenario_name(),
                 info.seed(),
                 info.change_ratio(),
                 info.viewpoint_count(),
                 info.mode());
  }

  bool Complete() const {
    return run_id_ && expected_viewpoints_ > 0 && done_ >= expected_viewpoints_;
  }

  void SendAck(std::uint64_t seq) {
    if (seq == 0) {
      acks_->SendReady(*run_id_);
    } else {
      acks_->Send(*run_id_, robot_, seq);
    }
  }

  void WriteSummary(bool complete, bool clean) const {
    if (options_.summary_path.empty()) return;
    std::ofstream out(options_.summary_path);
    out << "{\"name\": \"" << options_.name << "\", \"complete\": " << (complete ? "true" : "false")
        << ", \"clean\": " << (clean ? "true" : "false") << ", \"run_id\": " << run_id_.value_or(0)
        << ", \"viewpoints_expected\": " << expected_viewpoints_
        << ", \"viewpoints_complete\": " << done_
        << ", \"global_map_landmarks\": " << (map_size_ ? static_cast<long long>(*map_size_) : -1)
        << ", \"global_map_parts\": " << map_parts_
        << ", \"global_map_parts_refused\": " << maps_.refused() << ", \"returns\": " << returns_
        << ", \"moving_returns\": " << moving_returns_ << ", \"elapsed_s\": " << elapsed_s_
        << ", \"odometry\": " << odometry_book_.Json() << ", \"scan\": " << scan_book_.Json()
        << ", \"ground_truth\": " << truth_book_.Json();
    if (local_map_) {
      const auto& robot = last_local_map_.robot_in_local();
      out << ", \"local_map\": " << local_map_book_.Json()
          << ", \"last_local_map\": {\"seq\": " << last_local_map_.header().seq()
          << ", \"landmarks\": " << last_local_map_features_
          << ", \"delta\": " << (last_local_map_.delta() ? "true" : "false")
          << ", \"observed\": " << last_local_map_.observed_ids().size()
          << ", \"robot_x_m\": " << std::setprecision(17) << robot.x_m()
          << ", \"robot_y_m\": " << robot.y_m() << ", \"robot_theta_rad\": " << robot.theta_rad()
          << std::setprecision(6) << "}";
      out << ", \"local_map_bytes\": {\"mean\": "
          << (local_map_book_.tracker.accepted() > 0
                  ? local_map_bytes_total_ / local_map_book_.tracker.accepted()
                  : 0)
          << ", \"max\": " << local_map_bytes_max_;
      for (const auto& [at, sum] : local_map_bytes_at_) {
        out << ", \"at_" << at << "\": " << sum.first / std::max<std::uint64_t>(sum.second, 1);
      }
      out << "}";
    }
    if (estimate_) {
      out << ", \"estimates_unexpected\": " << estimates_unexpected_ << ", \"estimates\": {";
      bool first = true;
      for (const auto& [name, book] : estimate_books_) {
        const auto& e = book.last;
        out << (first ? "" : ", ") << "\"" << name << "\": {\"stream\": " << book.book.Json()
            << ", \"seq\": " << e.header().seq() << ", \"state\": \"" << StateName(e.state())
            << "\", \"valid\": " << (e.valid() ? "true" : "false") << std::setprecision(17)
            << ", \"x_m\": " << e.robot_in_global().x_m()
            << ", \"y_m\": " << e.robot_in_global().y_m()
            << ", \"theta_rad\": " << e.robot_in_global().theta_rad()
            << ", \"error_m\": " << ErrorOf(e) << std::setprecision(6)
            << ", \"hypotheses\": " << e.hypotheses() << ", \"features\": " << e.features()
            << ", \"best_inliers\": " << e.best_inliers()
            << ", \"best_scorings\": " << e.best_scorings() << "}";
        first = false;
      }
      out << "}";
    }
    if (features_) {
      out << ", \"features\": " << features_book_.Json()
          << ", \"detector\": {\"precision\": " << quality_.precision()
          << ", \"recall\": " << quality_.recall()
          << ", \"moving_leak\": " << quality_.moving_leak()
          << ", \"emitted\": " << quality_.emitted
          << ", \"static_returns\": " << quality_.static_returns
          << ", \"moving_returns\": " << quality_.moving_returns
          << ", \"viewpoints_scored\": " << quality_.viewpoints << "}";
    }
    out << ", \"latency_us\": {";
    bool first_topic = true;
    for (const auto& [topic, log] : latency_) {
      out << (first_topic ? "" : ", ") << "\"" << topic << "\": {\"count\": " << log.count()
          << ", \"p50\": " << log.QuantileUs(0.5) << ", \"p99\": " << log.QuantileUs(0.99) << "}";
      first_topic = false;
    }
    out << "}}\n";
  }

  const MonitorOptions& options_;
  dds::Wakeup wakeup_;
  dds::Participant participant_;
  // Delivery latency per topic (reception minus source time), declared before the readers.
  std::map<std::string, dds::LatencyLog> latency_;
  dds::Reader<msg::RunInfoPubSubType> run_info_;
  dds::Reader<msg::GlobalMapPartPubSubType> global_map_;
  dds::Reader<msg::OdometryPubSubType> odometry_;
  dds::Reader<msg::ScanPubSubType> scan_;
  dds::Reader<msg::GroundTruthPubSubType> ground_truth_;
  std::unique_ptr<dds::Reader<msg::FeaturesPubSubType>> features_;
  std::unique_ptr<dds::Reader<msg::LocalMapPubSubType>> local_map_;
  std::unique_ptr<dds::KeyframeAsker> keyframes_;  // with local_map_
  std::unique_ptr<dds::AckSender> acks_;
  ShutdownCallback on_shutdown_;

  struct EstimateBook {
    StreamBook book;
    msg::Estimate last;
  };
  std::unique_ptr<dds::Reader<msg::EstimatePubSubType>> estimate_;
  std::map<std::string, EstimateBook> estimate_books_;

  static const char* StateName(msg::RelocationState state) {
    switch (state) {
      case msg::RelocationState::WAITING_FOR_MAP:
        return "waiting-for-map";
      case msg::RelocationState::NO_HYPOTHESIS:
        return "no-hypothesis";
      case msg::RelocationState::CANDIDATE:
        return "candidate";
      case msg::RelocationState::RELOCATED:
        return "relocated";
    }
    return "unknown";
  }
  // Distance of the estimate's robot from the true robot at its viewpoint (-1: unknown).
  double ErrorOf(const msg::Estimate& e) const {
    const auto it = true_poses_.find(e.header().seq());
    if (!e.valid() || it == true_poses_.end()) return -1.0;
    return (FromIdl(e.robot_in_global()).translation() - it->second.translation()).norm();
  }
  bool EstimatesClean() const {
    for (const auto& [name, book] : estimate_books_) {
      if (!book.book.clean()) return false;
    }
    return true;
  }

  // Everything below run_id_ belongs to one run (ResetRunState).
  void ResetRunState() {
    map_size_.reset();
    map_parts_ = 0;
    ready_sent_ = false;
    done_ = returns_ = moving_returns_ = 0;
    last_truth_ = msg::GroundTruth();
    odometry_book_ = StreamBook{"odometry", SequenceTracker(1)};
    scan_book_ = StreamBook{"scan", SequenceTracker(1)};
    truth_book_ = StreamBook{"ground_truth", SequenceTracker(1)};
    features_book_ = StreamBook{"features", SequenceTracker(1)};
    local_map_book_ = StreamBook{"local_map", SequenceTracker(1)};
    last_local_map_ = msg::LocalMap();
    local_map_decoder_.Reset();
    last_local_map_features_ = -1;
    local_map_bytes_total_ = local_map_bytes_max_ = 0;
    local_map_bytes_at_.clear();
    truths_by_seq_.clear();
    pending_features_.clear();
    quality_ = eval::DetectionQuality();
    for (auto& [name, book] : estimate_books_) {
      book = EstimateBook{StreamBook{name.c_str(), SequenceTracker(1)}, msg::Estimate()};
    }
    true_poses_.clear();
    estimates_unexpected_ = 0;
  }

  dds::MapAssembler maps_;
  std::uint32_t map_parts_ = 0;
  std::optional<std::uint64_t> run_id_;
  std::optional<std::size_t> map_size_;
  std::uint32_t expected_viewpoints_ = 0;
  bool ready_sent_ = false;
  std::uint64_t done_ = 0;
  std::uint64_t returns_ = 0;
  std::uint64_t moving_returns_ = 0;
  msg::GroundTruth last_truth_;
  double elapsed_s_ = 0.0;
  StreamBook odometry_book_{"odometry", SequenceTracker(1)};
  StreamBook scan_book_{"scan", SequenceTracker(1)};
  StreamBook truth_book_{"ground_truth", SequenceTracker(1)};
  StreamBook features_book_{"features", SequenceTracker(1)};
  StreamBook local_map_book_{"local_map", SequenceTracker(1)};
  msg::LocalMap last_local_map_;
  LocalMapDecoder local_map_decoder_;
  long long last_local_map_features_ = -1;  // of the whole map (-1: not known)
  std::uint64_t local_map_bytes_total_ = 0, local_map_bytes_max_ = 0;
  // Viewpoint -> serialized bytes and local maps of the 16 viewpoints up to it.
  std::map<std::uint64_t, std::pair<std::uint64_t, std::uint64_t>> local_map_bytes_at_;
  std::map<std::uint64_t, GroundTruth> truths_by_seq_;
  std::map<std::uint64_t, msg::Features> pending_features_;
  eval::DetectionQuality quality_;
  std::map<std::uint64_t, Pose2> true_poses_;  // with --estimates: truth per viewpoint
  std::uint64_t estimates_unexpected_ = 0;     // estimates of relocators not asked for
  std::uint32_t robot_ = 1;                    // the robot of the run watched
};

}  // namespace

void AddMonitorOptions(CLI::App& app, MonitorOptions& options) {
  app.add_option("--name", options.name, "Consumer name (in lockstep acknowledgements)")
      ->capture_default_str();
  app.add_flag("--ack", options.ack, "Acknowledge each complete viewpoint (lockstep consumer)");
  app.add_flag(
      "--features", options.features, "Also wait for features and score them against ground truth");
  app.add_flag("--local-map",
               options.local_map,
               "Also wait for local_map (SEIF) of every viewpoint and report the last one");
  app.add_option("--estimates",
                 options.estimates,
                 "Also wait for the estimates of these relocators (names, e.g. hybrid) and report "
                 "their errors against ground truth");
  app.add_flag("--map-only", options.map_only, "Exit once the global map has arrived");
  app.add_option(
      "--viewpoints", options.viewpoints, "Viewpoints to wait for (default: run_info's count)");
  app.add_option(
      "--robot", options.robot, "The robot of a run of several to watch (default: the first)");
  app.add_option("--timeout-s", options.timeout_s, "Give up after this many seconds")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--progress-every", options.progress_every, "Print every N viewpoints")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--summary", options.summary_path, "Write a JSON summary to this file");
  AddCommonOptions(app, options.common);
}

int RunMonitor(const MonitorOptions& options) {
  Monitor monitor(options);
  return monitor.Run();
}

}  // namespace reloc::monitor
