#include "reloc/evaluation/run_collation.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include "reloc/evaluation/run_report.h"

namespace reloc::evaluation {
namespace {

Estimate At(std::uint64_t seq, double x) {
  Estimate e;
  e.stamp.seq = seq;
  e.valid = true;
  e.robot_in_global = Pose2(x, 0.0, 0.0);
  e.global_from_local = Pose2(x, 0.0, 0.0);
  e.state = RelocationState::kRelocated;
  return e;
}

std::vector<std::uint64_t> SettleAll(RunCollation* c, std::vector<bool>* complete = nullptr) {
  std::vector<std::uint64_t> seqs;
  while (const auto s = c->Settle()) {
    seqs.push_back(s->seq);
    if (complete) complete->push_back(s->complete);
  }
  return seqs;
}

TEST(RunCollation, AViewpointSettlesOnceItsTruthAndEveryEstimateArrivedInOrder) {
  RunCollation c({"hybrid", "depth-first"});
  EXPECT_EQ(c.AddEstimate("hybrid", At(2, 0.0)), RunCollation::Verdict::kRecordedAfterGap);
  EXPECT_EQ(c.AddTruth(1, Pose2()), RunCollation::Verdict::kRecorded);
  EXPECT_EQ(c.AddEstimate("hybrid", At(1, 0.0)), RunCollation::Verdict::kRepeat);
  EXPECT_TRUE(SettleAll(&c).empty());  // depth-first's first estimate is still to come
  EXPECT_EQ(c.AddEstimate("depth-first", At(1, 0.0)), RunCollation::Verdict::kRecorded);
  EXPECT_EQ(c.AddTruth(2, Pose2()), RunCollation::Verdict::kRecorded);
  std::vector<bool> complete;
  // Viewpoint 1 lacks hybrid's estimate, which can no longer come: hybrid has delivered 2.
  EXPECT_EQ(SettleAll(&c, &complete), (std::vector<std::uint64_t>{1}));
  EXPECT_EQ(complete, (std::vector<bool>{false}));
  EXPECT_EQ(c.missing("hybrid"), 1u);
  EXPECT_FALSE(c.clean());
  EXPECT_EQ(c.AddEstimate("depth-first", At(2, 0.0)), RunCollation::Verdict::kRecorded);
  complete.clear();
  EXPECT_EQ(SettleAll(&c, &complete), (std::vector<std::uint64_t>{2}));
  EXPECT_EQ(complete, (std::vector<bool>{true}));
  EXPECT_EQ(c.settled(), 2u);
}

TEST(RunCollation, RejectsNonFinitePosesOtherSchemesAndRepeatsAndCountsThem) {
  RunCollation c({"hybrid"});
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(c.AddTruth(1, Pose2(nan, 0.0, 0.0)), RunCollation::Verdict::kNonFinite);
  EXPECT_EQ(c.AddTruth(1, Pose2()), RunCollation::Verdict::kRecorded);
  EXPECT_EQ(c.AddTruth(1, Pose2()), RunCollation::Verdict::kRepeat);
  EXPECT_EQ(c.AddEstimate("hybrid", At(1, nan)), RunCollation::Verdict::kNonFinite);
  Estimate invalid = At(1, nan);
  invalid.valid = false;  // no hypothesis: its pose means nothing
  EXPECT_EQ(c.AddEstimate("hybrid", invalid), RunCollation::Verdict::kRecorded);
  EXPECT_EQ(c.AddEstimate("exhaustive", At(1, 0.0)), RunCollation::Verdict::kNotAskedFor);
  EXPECT_EQ(c.nonfinite_truths(), 1u);
  EXPECT_EQ(c.nonfinite_estimates(), 1u);
  EXPECT_EQ(c.not_asked_for(), 1u);
  EXPECT_EQ(c.repeated_truths(), 1u);
  EXPECT_EQ(SettleAll(&c), (std::vector<std::uint64_t>{1}));
  EXPECT_TRUE(c.clean());
}

TEST(RunCollation, JoiningMidRunStartsTheRecordThere) {
  RunCollation c({"hybrid"});
  EXPECT_EQ(c.AddTruth(40, Pose2()), RunCollation::Verdict::kJoined);
  EXPECT_EQ(c.AddEstimate("hybrid", At(40, 0.5)), RunCollation::Verdict::kRecorded);
  EXPECT_EQ(SettleAll(&c), (std::vector<std::uint64_t>{40}));
  EXPECT_TRUE(c.clean());  // nothing before 40 counts as missing
  EXPECT_EQ(c.record().Rows().size(), 1u);
}

TEST(RunReport, SummaryAndRecordFilesCarryEverySchemeInTheOrderAskedFor) {
  RunCollation c({"hybrid", "breadth-first"});
  for (std::uint64_t seq = 1; seq <= 3; ++seq) {
    c.AddTruth(seq, Pose2());
    c.AddEstimate("breadth-first", At(seq, 0.25));
    c.AddEstimate("hybrid", At(seq, 0.5));
  }
  RunReport report;
  report.complete = true;
  report.scenario = "unit";
  report.seed = 7;
  report.change_ratio = 0.5;
  report.viewpoints = 3;
  report.schemes = OrderedSummaries(c.record(), c.schemes(), 3);
  ASSERT_EQ(report.schemes.size(), 2u);
  EXPECT_EQ(report.schemes[0].scheme, "hybrid");
  report.missing["hybrid"] = 4;
  const auto lines = SummaryLines(report);
  ASSERT_EQ(lines.size(), 4u);
  EXPECT_NE(lines[2].find("0.500 m"), std::string::npos) << lines[2];
  EXPECT_NE(lines[2].find(" 4"), std::string::npos) << lines[2];
  EXPECT_EQ(ProgressLine(c.record(), c.schemes(), 3, 3),
            "viewpoint 3/3 | hybrid relocated 0.50 m | breadth-first relocated 0.25 m");

  const auto dir = std::filesystem::temp_directory_path() / "run_report_test";
  std::filesystem::remove_all(dir);
  WriteRunRecord(dir.string(), report, c.record());
  std::ifstream json(dir / "summary.json");
  std::stringstream text;
  text << json.rdbuf();
  EXPECT_NE(text.str().find("\"hybrid\": {\"goal_error_m\": 0.5"), std::string::npos) << text.str();
  EXPECT_NE(text.str().find("\"missing\": 4}"), std::string::npos) << text.str();
  std::ifstream csv(dir / "viewpoints.csv");
  std::size_t lines_in_csv = 0;
  for (std::string line; std::getline(csv, line);) ++lines_in_csv;
  EXPECT_EQ(lines_in_csv, 1u + 6u);  // header, 3 viewpoints x 2 schemes
  std::filesystem::remove_all(dir);
  EXPECT_THROW(WriteRunRecord("/proc/run_report_test", report, c.record()), std::exception);
}

}  // namespace
}  // namespace reloc::evaluation
