#include "reloc/evaluation/evaluator_node.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <map>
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
    const bool complete = stage_.Run(options_.timeout_s,
                                     {[this](const msg::RunInfo& info, bool starts) {
                                        if (starts) StartRun(info);
                                      },
                                      [this] { Advance(); },
                                      [this] { return Done(); },
                                      [this] { return Where(); }});
    Finish(complete);
    stage_.Flush();
    const bool clean =
        std::all_of(robots_.begin(), robots_.end(), [](const auto& r) { return r.second.clean(); });
    return complete && clean ? 0 : 1;
  }

 private:
  const dds::RunFollower& run() const { return stage_.run(); }

  bool Done() const {
    if (!run().run_id() || robots_.empty()) return false;
    for (const auto& [robot, count] : run().robots()) {
      if (count == 0 || robots_.at(robot).settled() < count) return false;
    }
    return true;
  }

  // " at viewpoint N" (one robot), " at robot 1 viewpoint N, robot 2 viewpoint M" (several).
  std::string Where() const {
    std::string where;
    for (const auto& [robot, collation] : robots_) {
      where += robots_.size() == 1 ? fmt::format(" at viewpoint {}", collation.settled())
                                   : fmt::format("{} robot {} viewpoint {}",
                                                 where.empty() ? " at" : ",",
                                                 robot,
                                                 collation.settled());
    }
    return where;
  }

  void StartRun(const msg::RunInfo& info) {
    if (followed_any_) LogRejections("run replaced");
    followed_any_ = true;
    info_ = info;
    robots_.clear();
    for (const auto& [robot, count] : run().robots()) {
      robots_.emplace(robot, RunCollation(options_.schemes));
    }
    if (journal_) {
      journal_->Begin(
          info,
          [this](const msg::GroundTruth& t) { AddTruth(t); },
          [this](const msg::Estimate& e) { AddEstimate(e); });
    }
  }

  // A robot's collation; nullptr for a robot the run does not have (the run follower rejects
  // such samples; a journal replays only what it admitted).
  RunCollation* CollationOf(std::uint32_t robot) {
    const auto it = robots_.find(robot);
    return it == robots_.end() ? nullptr : &it->second;
  }

  void AddTruth(const msg::GroundTruth& t) {
    const std::uint64_t seq = t.header().seq();
    RunCollation* const of = CollationOf(t.header().robot());
    if (of == nullptr) return;
    RunCollation& collation = *of;
    switch (collation.AddTruth(seq, FromIdl(t.robot_in_world()))) {
      case RunCollation::Verdict::kNonFinite:
        if (Total(&RunCollation::nonfinite_truths) == 1) {
          spdlog::warn("ground_truth seq {}: non-finite pose rejected (further ones counted)", seq);
        }
        return;
      case RunCollation::Verdict::kRepeat:
        return;
      case RunCollation::Verdict::kJoined:
        spdlog::warn("{}joined at viewpoint {}: earlier viewpoints are not in this record",
                     run().RobotPrefix(t.header().robot()),
                     seq);
        break;
      default:
        break;
    }
    if (journal_) journal_->Add(t);
  }

  void AddEstimate(const msg::Estimate& e) {
    RunCollation* const of = CollationOf(e.header().robot());
    if (of == nullptr) return;
    RunCollation& collation = *of;
    switch (collation.AddEstimate(e.scheme(), FromIdl(e))) {
      case RunCollation::Verdict::kNotAskedFor:
        if (Total(&RunCollation::not_asked_for) == 1) {
          spdlog::warn("estimates of '{}': not asked for, ignored", e.scheme());
        }
        return;
      case RunCollation::Verdict::kNonFinite:
        if (Total(&RunCollation::nonfinite_estimates) == 1) {
          spdlog::warn(
              "{} estimate seq {}: valid with a non-finite pose, rejected (further ones counted)",
              e.scheme(),
              e.header().seq());
        }
        return;
      case RunCollation::Verdict::kRepeat:
        return;
      case RunCollation::Verdict::kRecordedAfterGap:
        spdlog::warn("{}{}: estimates missing before viewpoint {} ({} so far)",
                     run().RobotPrefix(e.header().robot()),
                     e.scheme(),
                     e.header().seq(),
                     collation.missing(e.scheme()));
        break;
      default:
        break;
    }
    if (journal_) journal_->Add(e);
  }

  // A count over every robot's collation.
  std::uint64_t Total(std::uint64_t (RunCollation::*count)() const) const {
    std::uint64_t total = 0;
    for (const auto& [robot, collation] : robots_) total += (collation.*count)();
    return total;
  }

  // Acknowledges every viewpoint settled, in order per robot; nothing before it is journaled.
  void Advance() {
    if (journal_) journal_->Flush();
    for (auto& [robot, collation] : robots_) {
      const std::uint32_t count = run().robots().at(robot);
      while (const auto settled = collation.Settle()) {
        if (!settled->complete) {
          spdlog::warn("{}viewpoint {}: recorded incomplete (samples missing)",
                       run().RobotPrefix(robot),
                       settled->seq);
        }
        stage_.Acknowledge(robot, settled->seq);
        if (settled->seq % options_.progress_every == 0 || settled->seq == count) {
          spdlog::info("{}{}",
                       run().RobotPrefix(robot),
                       ProgressLine(collation.record(), options_.schemes, settled->seq, count));
        }
      }
    }
  }

  void LogRejections(const char* when) const {
    spdlog::info(
        "{}: rejected: {}, {} non-finite truths, {} valid estimates with a non-finite "
        "pose, {} estimates of schemes not asked for, {} repeated or older truths",
        when,
        run().Counts(),
        Total(&RunCollation::nonfinite_truths),
        Total(&RunCollation::nonfinite_estimates),
        Total(&RunCollation::not_asked_for),
        Total(&RunCollation::repeated_truths));
  }

  // One report per robot: in --out itself for a run of one robot, in --out/robot-N for each of
  // several.
  void Finish(bool complete) {
    if (!run().run_id()) return;
    for (const auto& [robot, collation] : robots_) {
      const std::uint32_t count = run().robots().at(robot);
      RunReport report;
      report.complete = complete;
      report.run_id = *run().run_id();
      report.scenario = info_.scenario_name();
      report.seed = info_.seed();
      report.change_ratio = info_.change_ratio();
      report.viewpoints = count;
      report.announced_viewpoints = count;
      for (const auto& r : info_.robots()) {
        if (r.robot() == robot) report.announced_viewpoints = r.viewpoint_count();
      }
      report.truth_missing = collation.truth_missing();
      report.schemes = OrderedSummaries(collation.record(), options_.schemes, count);
      for (const auto& name : options_.schemes) report.missing[name] = collation.missing(name);
      for (const auto& line : SummaryLines(report))
        spdlog::info("{}{}", run().RobotPrefix(robot), line);
      for (const auto& s : options_.schemes) {
        const bool seen = std::any_of(report.schemes.begin(),
                                      report.schemes.end(),
                                      [&](const SchemeSummary& x) { return x.scheme == s; });
        if (!seen) spdlog::warn("{}{}: no estimate arrived", run().RobotPrefix(robot), s);
      }
      if (options_.out_dir.empty()) continue;
      const std::string dir = robots_.size() == 1
                                  ? options_.out_dir
                                  : options_.out_dir + "/robot-" + std::to_string(robot);
      WriteRunRecord(dir, report, collation.record());
      spdlog::info("{}record written to {}", run().RobotPrefix(robot), dir);
    }
    LogRejections("summary");
  }

  const EvaluatorOptions& options_;
  dds::Collector stage_;
  msg::RunInfo info_;
  std::map<std::uint32_t, RunCollation> robots_;  // by robot, for the followed run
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
