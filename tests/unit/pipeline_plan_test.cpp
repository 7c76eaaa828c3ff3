// Pipeline descriptions (reloc/common/pipeline_plan.h): parsing and checks, the source decided by
// the scenario, placeholders, the source's --expect list, and the shipped default pipeline.
#include "reloc/common/pipeline_plan.h"

#include <gmock/gmock.h>
#include <google/protobuf/text_format.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>

#include "reloc/common/config_error.h"
#include "reloc/common/scenario.h"
#include "reloc/testing/test_support.h"

namespace reloc {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

config::Pipeline Parse(const std::string& text) {
  config::Pipeline pipeline;
  EXPECT_TRUE(google::protobuf::TextFormat::ParseFromString(text, &pipeline)) << text;
  return pipeline;
}

const char* kSmall = R"(
  stage { name: "source" executable: "source" lockstep_consumer: false }
  stage { name: "d" executable: "landmark-detector" args: ["--exit-when-done"] }
  stage { name: "r" executable: "ransac-relocator" instances: ["hybrid", "exhaustive"]
          args: ["--scheme", "{instance}"] }
  stage { name: "e" executable: "evaluator" takes_scenario: false
          args: ["--schemes", "{names:r}", "--out", "{out}/x"] }
)";

std::vector<std::string> Args(const config::PlannedProcess& p) {
  return {p.args().begin(), p.args().end()};
}

TEST(PipelinePlan, StagesBecomeProcessesWithTheScenarioPassedOnAndTheSourceToldWhomToWaitFor) {
  const auto pipeline = Parse(kSmall);
  EXPECT_TRUE(ValidatePipeline(pipeline).empty());
  PlanInputs inputs;
  inputs.scenario_path = "s.textproto";
  inputs.settings = {"seed=3", "change.ratio=0.5"};
  inputs.out = "/tmp/o";
  const auto plan = PlanPipeline(pipeline, config::Scenario(), inputs);
  ASSERT_EQ(plan.process_size(), 5);
  EXPECT_EQ(plan.process(0).executable(), "sensor-simulator");
  EXPECT_FALSE(plan.process(0).lockstep_consumer());
  EXPECT_THAT(Args(plan.process(0)),
              ElementsAre("--scenario",
                          "s.textproto",
                          "--set",
                          "seed=3",
                          "--set",
                          "change.ratio=0.5",
                          "--expect",
                          "d,hybrid,exhaustive,e"));
  EXPECT_THAT(Args(plan.process(1)),
              ElementsAre("--scenario",
                          "s.textproto",
                          "--set",
                          "seed=3",
                          "--set",
                          "change.ratio=0.5",
                          "--exit-when-done"));
  EXPECT_EQ(plan.process(2).name(), "hybrid");
  EXPECT_EQ(plan.process(2).stage(), "r");
  EXPECT_EQ(Args(plan.process(2)).back(), "hybrid");
  EXPECT_EQ(plan.process(3).name(), "exhaustive");
  EXPECT_EQ(Args(plan.process(3)).back(), "exhaustive");
  EXPECT_THAT(Args(plan.process(4)),
              ElementsAre("--schemes", "hybrid,exhaustive", "--out", "/tmp/o/x"));
  EXPECT_TRUE(plan.process(4).lockstep_consumer());
}

TEST(PipelinePlan, AScenarioWithADatasetIsPlayedByTheDatasetPlayer) {
  config::Scenario scenario;
  EXPECT_EQ(SourceExecutable(scenario), "sensor-simulator");
  scenario.mutable_dataset()->set_robot(1);
  EXPECT_EQ(SourceExecutable(scenario), "dataset-player");
  const PlanInputs out{"", {}, "o"};
  EXPECT_EQ(PlanPipeline(Parse(kSmall), scenario, out).process(0).executable(), "dataset-player");
  // Without a scenario path the stages read their default, and nothing is passed on.
  EXPECT_THAT(Args(PlanPipeline(Parse(kSmall), scenario, out).process(1)),
              ElementsAre("--exit-when-done"));
}

TEST(PipelinePlan, AStagesInstancesCanBeReplaced) {
  auto pipeline = Parse(kSmall);
  SetInstances(&pipeline, "r=depth-first");
  EXPECT_THROW(PlanPipeline(pipeline, config::Scenario(), {}), ConfigError);  // {out}, no --out
  const auto plan = PlanPipeline(pipeline, config::Scenario(), {"", {}, "o"});
  ASSERT_EQ(plan.process_size(), 4);
  EXPECT_EQ(plan.process(2).name(), "depth-first");
  EXPECT_THAT(Args(plan.process(3)), ElementsAre("--schemes", "depth-first", "--out", "o/x"));
  EXPECT_THAT(Args(plan.process(0)), ElementsAre("--expect", "d,depth-first,e"));
  for (const char* bad : {"r", "=a", "r=", "nobody=a", "d=a", "r=a,a", "r=d"}) {
    EXPECT_THROW(SetInstances(&pipeline, bad), ConfigError) << bad;
  }
  // A refused change leaves the pipeline as it was.
  EXPECT_EQ(PlanPipeline(pipeline, config::Scenario(), {"", {}, "o"}).process(2).name(),
            "depth-first");
}

TEST(PipelinePlan, AStagesProcessesRunAsReplicasThatAcknowledgeAsTheProcess) {
  auto pipeline = Parse(kSmall);
  SetReplicas(&pipeline, "r=2");
  SetReplicas(&pipeline, "d=1");
  const auto plan = PlanPipeline(pipeline, config::Scenario(), {"", {}, "o"});
  ASSERT_EQ(plan.process_size(), 7);
  EXPECT_EQ(plan.process(1).name(), "d");
  EXPECT_THAT(Args(plan.process(1)), ElementsAre("--exit-when-done"));
  std::vector<std::string> names, consumers;
  for (int i = 2; i < 6; ++i) {
    names.push_back(plan.process(i).name());
    consumers.push_back(plan.process(i).consumer());
    EXPECT_EQ(plan.process(i).stage(), "r");
  }
  EXPECT_THAT(names, ElementsAre("hybrid-1", "hybrid-2", "exhaustive-1", "exhaustive-2"));
  EXPECT_THAT(consumers, ElementsAre("hybrid", "hybrid", "exhaustive", "exhaustive"));
  EXPECT_THAT(Args(plan.process(3)),
              ElementsAre("--scheme", "hybrid", "--instance", "hybrid-2", "--members", "2"));
  // The source waits for each process once; the evaluator names the schemes, not the replicas.
  EXPECT_THAT(Args(plan.process(0)), ElementsAre("--expect", "d,hybrid,exhaustive,e"));
  EXPECT_THAT(Args(plan.process(6)), ElementsAre("--schemes", "hybrid,exhaustive", "--out", "o/x"));
  for (const char* bad :
       {"r", "=2", "r=", "r=0", "r=1025", "r=-1", "r=two", "nobody=2", "source=2"}) {
    EXPECT_THROW(SetReplicas(&pipeline, bad), ConfigError) << bad;
  }
  // A plan has at most 4096 processes: 2 relocators, a detector of 1024 replicas each and a
  // source make 3073; an evaluator of 1024 more, 4097.
  SetReplicas(&pipeline, "r=1024");
  SetReplicas(&pipeline, "d=1024");
  EXPECT_THROW(SetReplicas(&pipeline, "e=1024"), ConfigError);
  SetReplicas(&pipeline, "e=1023");
}

TEST(PipelinePlan, AStageCanBeLeftOutUnlessAnotherNamesIt) {
  auto pipeline = Parse(kSmall);
  EXPECT_THROW(RemoveStage(&pipeline, "r"), ConfigError);  // the evaluator's {names:r}
  EXPECT_THROW(RemoveStage(&pipeline, "source"), ConfigError);
  EXPECT_THROW(RemoveStage(&pipeline, "nobody"), ConfigError);
  EXPECT_EQ(pipeline.stage_size(), 4);
  RemoveStage(&pipeline, "e");
  RemoveStage(&pipeline, "r");
  const auto plan = PlanPipeline(pipeline, config::Scenario(), {});  // no {out} left
  ASSERT_EQ(plan.process_size(), 2);
  EXPECT_THAT(Args(plan.process(0)), ElementsAre("--expect", "d"));
}

TEST(PipelinePlan, EveryProblemIsNamed) {
  const auto problems = ValidatePipeline(Parse(R"(
    stage { name: "a" executable: "x" args: ["{instance}"] }
    stage { name: "a" executable: "y" args: ["{names:nobody}"] }
    stage { executable: "source" instances: ["p"] }
    stage { name: "s2" executable: "source" lockstep_consumer: false }
    stage { name: "b" args: ["{out"] instances: ["z", "z"] }
  )"));
  std::string all;
  for (const auto& p : problems) all += p + "\n";
  EXPECT_THAT(all,
              HasSubstr("stage[0] (a).args: '{instance}': unknown placeholder {instance} (the "
                        "stage has no instances)"));
  EXPECT_THAT(all, HasSubstr("stage[1] (a).name: repeated"));
  EXPECT_THAT(all, HasSubstr("unknown placeholder {names:nobody}"));
  EXPECT_THAT(all, HasSubstr("stage[2].name: required"));
  EXPECT_THAT(all, HasSubstr("stage[2].instances: a source has none"));
  EXPECT_THAT(all, HasSubstr("stage[2].lockstep_consumer: a source does not wait for itself"));
  EXPECT_THAT(all, HasSubstr("stage[4] (b).executable: required"));
  EXPECT_THAT(all, HasSubstr("'{out': '{' without '}'"));
  EXPECT_THAT(all, HasSubstr("process name 'z' repeated"));
  EXPECT_THAT(all, HasSubstr("2 stages with executable \"source\""));
}

TEST(PipelinePlan, AMalformedFileIsAnErrorAtItsPosition) {
  const std::string path = ::testing::TempDir() + "/bad-pipeline.textproto";
  std::ofstream(path) << "stage {\n  name: \"a\"\n  executabel: \"x\"\n}\n";
  try {
    ReadPipelineFile(path);
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr(path + ":3:"));
    EXPECT_THAT(e.what(), HasSubstr("executabel"));
  }
  EXPECT_THROW(ReadPipelineFile(path + ".missing"), ConfigError);
  std::ofstream(path) << "stage { name: \"a\" executable: \"x\" }\n";
  try {
    ReadPipelineFile(path);
    FAIL() << "no error";
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr("invalid pipeline"));
    EXPECT_THAT(e.what(), HasSubstr("0 stages with executable \"source\""));
  }
}

TEST(PipelinePlan, TheDefaultPipelineIsTheArchitecturesStages) {
  const auto pipeline = ReadPipelineFile(reloc::testing::SourcePath("pipelines/default.textproto"));
  const auto plan = PlanPipeline(pipeline, config::Scenario(), {"", {}, "out"});
  std::vector<std::string> names;
  for (const auto& p : plan.process()) names.push_back(p.executable() + ":" + p.name());
  EXPECT_THAT(names,
              ElementsAre("sensor-simulator:source",
                          "landmark-detector:landmark-detector",
                          "seif:seif",
                          "ransac-relocator:hybrid",
                          "ransac-relocator:depth-first",
                          "ransac-relocator:breadth-first",
                          "evaluator:evaluator"));
  EXPECT_THAT(
      Args(plan.process(0)),
      ElementsAre("--expect", "landmark-detector,seif,hybrid,depth-first,breadth-first,evaluator"));
  // Every topic a stage reads is written by another (or is the source's ack).
  std::set<std::string> written;
  for (const auto& s : pipeline.stage()) written.insert(s.writes().begin(), s.writes().end());
  for (const auto& s : pipeline.stage()) {
    for (const auto& topic : s.reads())
      EXPECT_TRUE(written.count(topic)) << s.name() << " " << topic;
  }
}

TEST(PipelinePlan, EveryShippedPipelineIsValid) {
  int files = 0;
  for (const auto& entry :
       std::filesystem::directory_iterator(reloc::testing::SourcePath("pipelines"))) {
    if (entry.path().extension() != ".textproto") continue;
    ++files;
    EXPECT_NO_THROW(
        PlanPipeline(ReadPipelineFile(entry.path().string()), config::Scenario(), {"", {}, "out"}))
        << entry.path();
  }
  EXPECT_GE(files, 2);
}

}  // namespace
}  // namespace reloc
