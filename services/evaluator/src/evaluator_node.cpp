#include "reloc/evaluation/evaluator_node.h"

#include <spdlog/spdlog.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <optional>
#include <sstream>

#include "EstimatePubSubTypes.h"
#include "GroundTruthPubSubTypes.h"
#include "RunInfoPubSubTypes.h"
#include "record_journal.h"
#include "reloc/common/sequence.h"
#include "reloc/evaluation/run_record.h"
#include "reloc/node/ack_sender.h"
#include "reloc/node/convert.h"
#include "reloc/node/endpoints.h"
#include "reloc/node/run_follower.h"
#include "reloc/node/shutdown.h"
#include "reloc/node/stage_loop.h"
#include "reloc/node/topics.h"

namespace reloc::evaluation {
namespace {


class Evaluator {
 public:
  explicit Evaluator(const EvaluatorOptions& options)
      : options_(options),
        participant_(
            "evaluator/" + options.name, options.common.domain, DdsSettingsOf(options.common)),
        run_info_(participant_, topics::kRunInfo, dds::QosPreset::kLatched, &wakeup_),
        truth_(participant_, topics::kGroundTruth, dds::QosPreset::kStream, &wakeup_),
        estimates_(participant_, topics::kEstimate, dds::QosPreset::kStream, &wakeup_),
        acks_(participant_, options.name),
        on_shutdown_([this] { wakeup_.Notify(); }) {
    if (!options_.out_dir.empty()) {
      journal_ = std::make_unique<RecordJournal>(options_.out_dir + "/journal.bin");
    }
  }

  int Run() {
    spdlog::info("evaluator '{}': waiting for the estimates of {}",
                 options_.name,
                 fmt::join(options_.schemes, ", "));
    const bool complete = dds::RunUntilDone(
        wakeup_,
        options_.timeout_s,
        [this] { Poll(); },
        [this] { return Done(); },
        [this] { return fmt::format(" at viewpoint {}", acked_); });
    Finish(complete);
    acks_.WaitForAcknowledgments(std::chrono::milliseconds(2000));
    return complete && Clean() ? 0 : 1;
  }

 private:
  bool Done() const {
    return run_.run_id() && run_.viewpoint_count() > 0 && acked_ >= run_.viewpoint_count();
  }
  bool Clean() const {
    for (const auto& [name, t] : trackers_) {
      if (t.missing() > 0) return false;
    }
    return truth_tracker_.missing() == 0;
  }

  void Poll() {
    std::vector<msg::RunInfo> infos;
    run_info_.Take(&infos);
    for (const auto& info : infos) OnRunInfo(info);
    if (!run_.run_id()) return;
    if (!ready_sent_ && truth_.matched() > 0) {
      acks_.Send(*run_.run_id(), 0);
      ready_sent_ = true;
    }
    std::vector<msg::GroundTruth> truths;
    truth_.Take(&truths);
    for (const auto& t : truths) {
      if (!run_.Admit(t, &early_truth_, "ground_truth")) continue;
      AddTruth(t);
    }
    std::vector<msg::Estimate> estimates;
    estimates_.Take(&estimates);
    for (const auto& e : estimates) {
      if (!run_.Admit(e, &early_estimates_, "estimate")) continue;
      AddEstimate(e);
    }
    Advance();
  }

  void OnRunInfo(const msg::RunInfo& info) {
    const bool replaces = run_.run_id().has_value();
    if (!run_.OnRunInfo(info)) return;
    if (replaces) LogRejections("run replaced");
    record_ = RunRecord();
    info_ = info;
    trackers_.clear();
    for (const auto& s : options_.schemes) trackers_.emplace(s, SequenceTracker(1));
    truth_tracker_ = SequenceTracker(1);
    have_.clear();
    acked_ = 0;
    ready_sent_ = false;
    unexpected_ = 0;
    nonfinite_truths_ = 0;
    nonfinite_estimates_ = 0;
    if (journal_) {
      journal_->Begin(
          info,
          [this](const msg::GroundTruth& t) { AddTruth(t); },
          [this](const msg::Estimate& e) { AddEstimate(e); });
    }
    run_.Replay(&early_truth_, [this](const msg::GroundTruth& t) { AddTruth(t); });
    run_.Replay(&early_estimates_, [this](const msg::Estimate& e) { AddEstimate(e); });
  }

  void AddTruth(const msg::GroundTruth& t) {
    if (!FromIdl(t.robot_in_world()).IsFinite()) {
      if (nonfinite_truths_++ == 0) {
        spdlog::warn("ground_truth seq {}: non-finite pose rejected (further ones counted)",
                     t.header().seq());
      }
      return;
    }
    if (truth_tracker_.accepted() == 0 && acked_ == 0 && t.header().seq() > 1) {
      // Joined mid-run (a restart past the writers' history): record from here on.
      acked_ = t.header().seq() - 1;
      truth_tracker_ = SequenceTracker(t.header().seq());
      for (auto& [name, tracker] : trackers_) tracker = SequenceTracker(t.header().seq());
      spdlog::warn("joined at viewpoint {}: earlier viewpoints are not in this record",
                   t.header().seq());
    }
    const auto verdict = truth_tracker_.Observe(t.header().seq());
    if (verdict == SequenceTracker::Verdict::kDuplicate ||
        verdict == SequenceTracker::Verdict::kStale) {
      return;
    }
    record_.AddTruth(t.header().seq(), FromIdl(t.robot_in_world()));
    ++have_[t.header().seq()];
    if (journal_) journal_->Add(t);
  }

  void AddEstimate(const msg::Estimate& e) {
    const auto tracker = trackers_.find(e.scheme());
    if (tracker == trackers_.end()) {
      if (unexpected_++ == 0) spdlog::warn("estimates of '{}': not asked for, ignored", e.scheme());
      return;
    }
    if (e.valid() &&
        !(FromIdl(e.global_from_local()).IsFinite() && FromIdl(e.robot_in_global()).IsFinite())) {
      if (nonfinite_estimates_++ == 0) {
        spdlog::warn(
            "{} estimate seq {}: valid with a non-finite pose, rejected (further ones "
            "counted)",
            e.scheme(),
            e.header().seq());
      }
      return;
    }
    const auto verdict = tracker->second.Observe(e.header().seq());
    if (verdict == SequenceTracker::Verdict::kGap) {
      spdlog::warn("{}: estimates missing before viewpoint {} ({} so far)",
                   e.scheme(),
                   e.header().seq(),
                   tracker->second.missing());
    }
    // A repeat (a restarted relocator resends a few) leaves the record as it was (the first
    // stays) and is not counted again.
    const bool fresh =
        verdict == SequenceTracker::Verdict::kNext || verdict == SequenceTracker::Verdict::kGap;
    record_.AddEstimate(e.scheme(), FromIdl(e));
    if (!fresh) return;
    ++have_[e.header().seq()];
    if (journal_) journal_->Add(e);
  }

  // Acknowledges, in order, every viewpoint whose truth and estimates have all arrived, or whose
  // missing parts can no longer come: every stream has delivered a later viewpoint (streams are
  // reliable and ordered, so a gap stays a gap; the trackers count it as missing).
  void Advance() {
    const std::size_t needed = 1 + options_.schemes.size();
    if (journal_) journal_->Flush();  // nothing is acknowledged before it is journaled
    while (true) {
      const std::uint64_t next = acked_ + 1;
      const auto it = have_.find(next);
      const bool complete = it != have_.end() && it->second >= needed;
      bool passed = truth_tracker_.next_expected() > next;
      for (const auto& [name, t] : trackers_) passed = passed && t.next_expected() > next;
      if (!complete && !passed) break;
      if (!complete) spdlog::warn("viewpoint {}: recorded incomplete (samples missing)", next);
      ++acked_;
      if (it != have_.end()) have_.erase(it);
      acks_.Send(*run_.run_id(), acked_);
      if (acked_ % options_.progress_every == 0 || acked_ == run_.viewpoint_count()) {
        Progress();
      }
    }
  }

  void Progress() const {
    std::ostringstream line;
    line << "viewpoint " << acked_ << "/" << run_.viewpoint_count();
    for (const auto& s : options_.schemes) {
      const auto row = record_.Latest(s);
      line << " | " << s << " ";
      if (!row) {
        line << "-";
      } else if (std::isfinite(row->error_m)) {
        line << ToString(row->estimate.state) << " " << fmt::format("{:.2f}", row->error_m) << " m";
      } else {
        line << ToString(row->estimate.state);
      }
    }
    spdlog::info("{}", line.str());
  }

  void LogRejections(const char* when) const {
    spdlog::info(
        "{}: rejected: {}, {} non-finite truths, {} valid estimates with a non-finite "
        "pose, {} estimates of schemes not asked for, {} repeated or older truths",
        when,
        run_.Counts(),
        nonfinite_truths_,
        nonfinite_estimates_,
        unexpected_,
        truth_tracker_.duplicates() + truth_tracker_.stale());
  }

  void Finish(bool complete) {
    if (!run_.run_id()) return;
    // In the order of --schemes.
    const std::vector<SchemeSummary> all = record_.Summaries(run_.viewpoint_count());
    std::vector<SchemeSummary> summaries;
    for (const auto& name : options_.schemes) {
      for (const auto& s : all) {
        if (s.scheme == name) summaries.push_back(s);
      }
    }
    spdlog::info("{} of run {:016x}: scenario '{}', seed {}, change ratio {}",
                 complete ? "summary" : "partial summary",
                 *run_.run_id(),
                 info_.scenario_name(),
                 info_.seed(),
                 info_.change_ratio());
    spdlog::info("{:>16} {:>12} {:>13} {:>16} {:>16} {:>9} {:>9} {:>11} {:>8}",
                 "scheme",
                 "goal error",
                 "under 2 m at",
                 "relocated state",
                 "final state",
                 "mean ms",
                 "p99 ms",
                 "hypotheses",
                 "missing");
    for (const auto& s : summaries) {
      spdlog::info("{:>16} {:>12} {:>13} {:>16} {:>16} {:>9.3f} {:>9.3f} {:>11} {:>8}",
                   s.scheme,
                   s.goal_error_m >= 0 ? fmt::format("{:.3f} m", s.goal_error_m) : "none",
                   s.relocated_at > 0 ? std::to_string(s.relocated_at) : "never",
                   s.state_relocated_at > 0 ? std::to_string(s.state_relocated_at) : "never",
                   ToString(s.final_state),
                   s.mean_ms,
                   s.p99_ms,
                   s.hypotheses_final,
                   trackers_.at(s.scheme).missing());
    }
    for (const auto& s : options_.schemes) {
      const bool seen = std::any_of(summaries.begin(),
                                    summaries.end(),
                                    [&](const SchemeSummary& x) { return x.scheme == s; });
      if (!seen) spdlog::warn("{}: no estimate arrived", s);
    }
    LogRejections("summary");
    if (options_.out_dir.empty()) return;
    std::filesystem::create_directories(options_.out_dir);
    std::ofstream csv(options_.out_dir + "/viewpoints.csv");
    std::ostringstream prefix;
    prefix << info_.change_ratio() << ',' << info_.seed() << ',';
    csv << RunRecord::CsvHeader("change_ratio,seed,") << '\n';
    for (const auto& row : record_.Rows()) csv << RunRecord::CsvLine(prefix.str(), row) << '\n';
    std::ofstream json(options_.out_dir + "/summary.json");
    json << std::setprecision(10) << "{\"complete\": " << (complete ? "true" : "false")
         << ", \"scenario\": \"" << info_.scenario_name() << "\", \"seed\": " << info_.seed()
         << ", \"change_ratio\": " << info_.change_ratio()
         << ", \"viewpoints\": " << run_.viewpoint_count()
         << ", \"truth_missing\": " << truth_tracker_.missing() << ", \"schemes\": {";
    bool first = true;
    for (const auto& s : summaries) {
      json << (first ? "" : ", ") << "\"" << s.scheme << "\": {\"goal_error_m\": " << s.goal_error_m
           << ", \"goal_heading_error_rad\": " << s.goal_heading_error_rad
           << ", \"relocated_at_viewpoint\": " << s.relocated_at
           << ", \"state_relocated_at_viewpoint\": " << s.state_relocated_at
           << ", \"final_state\": \"" << ToString(s.final_state)
           << "\", \"mean_ransac_ms\": " << s.mean_ms << ", \"p99_ransac_ms\": " << s.p99_ms
           << ", \"hypotheses_final\": " << s.hypotheses_final
           << ", \"viewpoints\": " << s.viewpoints
           << ", \"missing\": " << trackers_.at(s.scheme).missing() << "}";
      first = false;
    }
    json << "}}\n";
    spdlog::info("record written to {}", options_.out_dir);
  }

  const EvaluatorOptions& options_;
  dds::Wakeup wakeup_;
  dds::Participant participant_;
  dds::Reader<msg::RunInfoPubSubType> run_info_;
  dds::Reader<msg::GroundTruthPubSubType> truth_;
  dds::Reader<msg::EstimatePubSubType> estimates_;
  dds::AckSender acks_;
  dds::RunFollower run_;
  msg::RunInfo info_;
  RunRecord record_;
  std::map<std::string, SequenceTracker> trackers_;
  SequenceTracker truth_tracker_{1};
  std::map<std::uint64_t, std::size_t> have_;  // viewpoint -> truth + estimates arrived
  std::vector<msg::GroundTruth> early_truth_;
  std::vector<msg::Estimate> early_estimates_;
  std::uint64_t acked_ = 0;
  std::uint64_t unexpected_ = 0;
  std::uint64_t nonfinite_truths_ = 0;
  std::uint64_t nonfinite_estimates_ = 0;
  bool ready_sent_ = false;
  std::unique_ptr<RecordJournal> journal_;  // with --out
  ShutdownCallback on_shutdown_;
};

}  // namespace

void AddEvaluatorOptions(CLI::App& app, EvaluatorOptions& options) {
  app.add_option("--schemes",
                 options.schemes,
                 "Relocators (estimate keys) to record, e.g. hybrid depth-first breadth-first "
                 "(or comma-separated)")
      ->required()
      ->delimiter(',');
  app.add_option("--name", options.name, "Lockstep consumer name")->capture_default_str();
  app.add_option("--out", options.out_dir, "Write viewpoints.csv and summary.json here");
  app.add_option("--progress-every", options.progress_every, "Print every N viewpoints")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--timeout-s", options.timeout_s, "Give up after this long (0: never)")
      ->check(CLI::NonNegativeNumber);
  AddCommonOptions(app, options.common);
}

int RunEvaluator(const EvaluatorOptions& options) {
  Evaluator evaluator(options);
  return evaluator.Run();
}

}  // namespace reloc::evaluation
