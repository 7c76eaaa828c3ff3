#include "reloc/evaluation/evaluator_node.h"

#include <spdlog/spdlog.h>

#include <memory>

#include "EstimatePubSubTypes.h"
#include "GroundTruthPubSubTypes.h"
#include "record_journal.h"
#include "reloc/evaluation/run_collation.h"
#include "reloc/evaluation/run_report.h"
#include "reloc/node/collector.h"
#include "reloc/node/convert.h"
#include "reloc/node/topics.h"

namespace reloc::evaluation {
namespace {

class Evaluator {
 public:
  explicit Evaluator(const EvaluatorOptions& options)
      : options_(options), stage_("evaluator/" + options.name, options.common, options.name) {
    stage_.Follow<msg::GroundTruthPubSubType>(
        topics::kGroundTruth,
        dds::QosPreset::kStream,
        [this](const msg::GroundTruth& t) { AddTruth(t); },
        /*needed_for_ready=*/true);
    stage_.Follow<msg::EstimatePubSubType>(topics::kEstimate,
                                           dds::QosPreset::kStream,
                                           [this](const msg::Estimate& e) { AddEstimate(e); });
    if (!options_.out_dir.empty()) {
      journal_ = std::make_unique<RecordJournal>(options_.out_dir + "/journal.bin");
    }
  }

  int Run() {
    spdlog::info("evaluator '{}': waiting for the estimates of {}",
                 options_.name,
                 fmt::join(options_.schemes, ", "));
    const bool complete =
        stage_.Run(options_.timeout_s,
                   {[this](const msg::RunInfo& info, bool starts) {
                      if (starts) StartRun(info);
                    },
                    [this] { Advance(); },
                    [this] { return Done(); },
                    [this] { return fmt::format(" at viewpoint {}", collation_.settled()); }});
    Finish(complete);
    stage_.Flush();
    return complete && collation_.clean() ? 0 : 1;
  }

 private:
  const dds::RunFollower& run() const { return stage_.run(); }

  bool Done() const {
    return run().run_id() && run().viewpoint_count() > 0 &&
           collation_.settled() >= run().viewpoint_count();
  }

  void StartRun(const msg::RunInfo& info) {
    if (followed_any_) LogRejections("run replaced");
    followed_any_ = true;
    info_ = info;
    collation_ = RunCollation(options_.schemes);
    if (journal_) {
      journal_->Begin(
          info,
          [this](const msg::GroundTruth& t) { AddTruth(t); },
          [this](const msg::Estimate& e) { AddEstimate(e); });
    }
  }

  void AddTruth(const msg::GroundTruth& t) {
    const std::uint64_t seq = t.header().seq();
    switch (collation_.AddTruth(seq, FromIdl(t.robot_in_world()))) {
      case RunCollation::Verdict::kNonFinite:
        if (collation_.nonfinite_truths() == 1) {
          spdlog::warn("ground_truth seq {}: non-finite pose rejected (further ones counted)", seq);
        }
        return;
      case RunCollation::Verdict::kRepeat:
        return;
      case RunCollation::Verdict::kJoined:
        spdlog::warn("joined at viewpoint {}: earlier viewpoints are not in this record", seq);
        break;
      default:
        break;
    }
    if (journal_) journal_->Add(t);
  }

  void AddEstimate(const msg::Estimate& e) {
    switch (collation_.AddEstimate(e.scheme(), FromIdl(e))) {
      case RunCollation::Verdict::kNotAskedFor:
        if (collation_.not_asked_for() == 1) {
          spdlog::warn("estimates of '{}': not asked for, ignored", e.scheme());
        }
        return;
      case RunCollation::Verdict::kNonFinite:
        if (collation_.nonfinite_estimates() == 1) {
          spdlog::warn(
              "{} estimate seq {}: valid with a non-finite pose, rejected (further ones counted)",
              e.scheme(),
              e.header().seq());
        }
        return;
      case RunCollation::Verdict::kRepeat:
        return;
      case RunCollation::Verdict::kRecordedAfterGap:
        spdlog::warn("{}: estimates missing before viewpoint {} ({} so far)",
                     e.scheme(),
                     e.header().seq(),
                     collation_.missing(e.scheme()));
        break;
      default:
        break;
    }
    if (journal_) journal_->Add(e);
  }

  // Acknowledges every viewpoint settled, in order; nothing before it is journaled.
  void Advance() {
    if (journal_) journal_->Flush();
    while (const auto settled = collation_.Settle()) {
      if (!settled->complete) {
        spdlog::warn("viewpoint {}: recorded incomplete (samples missing)", settled->seq);
      }
      stage_.Acknowledge(settled->seq);
      if (settled->seq % options_.progress_every == 0 || settled->seq == run().viewpoint_count()) {
        spdlog::info(
            "{}",
            ProgressLine(
                collation_.record(), options_.schemes, settled->seq, run().viewpoint_count()));
      }
    }
  }

  void LogRejections(const char* when) const {
    spdlog::info(
        "{}: rejected: {}, {} non-finite truths, {} valid estimates with a non-finite "
        "pose, {} estimates of schemes not asked for, {} repeated or older truths",
        when,
        run().Counts(),
        collation_.nonfinite_truths(),
        collation_.nonfinite_estimates(),
        collation_.not_asked_for(),
        collation_.repeated_truths());
  }

  void Finish(bool complete) {
    if (!run().run_id()) return;
    RunReport report;
    report.complete = complete;
    report.run_id = *run().run_id();
    report.scenario = info_.scenario_name();
    report.seed = info_.seed();
    report.change_ratio = info_.change_ratio();
    report.viewpoints = run().viewpoint_count();
    report.truth_missing = collation_.truth_missing();
    report.schemes =
        OrderedSummaries(collation_.record(), options_.schemes, run().viewpoint_count());
    for (const auto& name : options_.schemes) report.missing[name] = collation_.missing(name);
    for (const auto& line : SummaryLines(report)) spdlog::info("{}", line);
    for (const auto& s : options_.schemes) {
      const bool seen = std::any_of(report.schemes.begin(),
                                    report.schemes.end(),
                                    [&](const SchemeSummary& x) { return x.scheme == s; });
      if (!seen) spdlog::warn("{}: no estimate arrived", s);
    }
    LogRejections("summary");
    if (options_.out_dir.empty()) return;
    WriteRunRecord(options_.out_dir, report, collation_.record());
    spdlog::info("record written to {}", options_.out_dir);
  }

  const EvaluatorOptions& options_;
  dds::Collector stage_;
  msg::RunInfo info_;
  RunCollation collation_{{}};
  bool followed_any_ = false;
  std::unique_ptr<RecordJournal> journal_;  // with --out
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
