// reloc-plan: the processes a pipeline description starts (pipelines/*.textproto), for the
// scenario given: what scripts/demo, the integration tests, the soak and the benches run.
//   reloc-plan [--pipeline F] [--scenario F] [--set FIELD=VALUE]... [--instances STAGE=A,B]
//              [--replicas STAGE=K] [--without STAGE] [--out DIR] [--format json|shell]
#include <google/protobuf/util/json_util.h>

#include <iostream>
#include <string>

#include "reloc/app/cli.h"
#include "reloc/app/project_files.h"
#include "reloc/common/config_error.h"
#include "reloc/common/pipeline_plan.h"

namespace {

// A word as the shell reads it back: bare when it is made of safe characters, else in single
// quotes.
std::string ShellWord(const std::string& word) {
  const bool safe = !word.empty() && word.find_first_not_of(
                                         "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                         "0123456789-_./=:,+@%") == std::string::npos;
  if (safe) return word;
  std::string quoted = "'";
  for (const char c : word) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return quoted + "'";
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"reloc-plan: the processes a pipeline description starts, for a scenario"};
  std::string pipeline_path;
  reloc::ScenarioOptions scenario;
  std::string out;
  std::vector<std::string> instances;
  std::vector<std::string> without;
  std::vector<std::string> replicas;
  std::string format = "json";
  app.add_option(
      "--pipeline", pipeline_path, "Pipeline file (default: pipelines/default.textproto)");
  reloc::AddScenarioOptions(app, scenario, ", passed on to every stage that reads one");
  app.add_option("--instances",
                 instances,
                 "STAGE=NAME,NAME...: run these instances of a stage instead (e.g. "
                 "ransac-relocator=hybrid); repeatable");
  app.add_option("--replicas",
                 replicas,
                 "STAGE=K: each process of a stage as K replicas sharing a fleet's robots (e.g. "
                 "seif=2); repeatable");
  app.add_option("--without", without, "Leave this stage out (e.g. evaluator); repeatable");
  app.add_option("--out", out, "The folder {out} stands for (the evaluator's output)");
  app.add_option(
         "--format",
         format,
         "json (the processes: name, consumer, stage, executable, args, lockstep_consumer), "
         "shell "
         "(a line a process: NAME EXECUTABLE ARGS..., shell-quoted)")
      ->check(CLI::IsMember({"json", "shell"}))
      ->capture_default_str();
  return reloc::RunMain("reloc-plan", app, argc, argv, [&] {
    if (pipeline_path.empty()) {
      pipeline_path =
          reloc::FindProjectFile("pipelines/default.textproto", "pipelines/default.textproto");
    }
    reloc::config::Pipeline pipeline = reloc::ReadPipelineFile(pipeline_path);
    for (const auto& spec : instances) reloc::SetInstances(&pipeline, spec);
    for (const auto& spec : replicas) reloc::SetReplicas(&pipeline, spec);
    for (const auto& stage : without) reloc::RemoveStage(&pipeline, stage);
    reloc::PlanInputs inputs;
    inputs.scenario_path = scenario.path;
    inputs.settings = scenario.settings;
    inputs.out = out;
    const reloc::config::Plan plan = reloc::PlanPipeline(pipeline, scenario.Load(), inputs);
    if (format == "shell") {
      for (const auto& p : plan.process()) {
        std::cout << ShellWord(p.name()) << ' ' << ShellWord(p.executable());
        for (const auto& arg : p.args()) std::cout << ' ' << ShellWord(arg);
        std::cout << '\n';
      }
      return 0;
    }
    google::protobuf::util::JsonPrintOptions options;
    options.add_whitespace = true;
    options.always_print_primitive_fields = true;
    options.preserve_proto_field_names = true;
    std::string json;
    if (!google::protobuf::util::MessageToJsonString(plan, &json, options).ok()) {
      throw std::runtime_error("cannot print the plan as JSON");
    }
    std::cout << json;
    return 0;
  });
}
