#include "reloc/common/pipeline_plan.h"

#include <map>
#include <set>

#include "reloc/common/config_error.h"
#include "reloc/common/text_proto.h"

namespace reloc {
namespace {

constexpr std::size_t kMaxPipelineBytes = 1u << 20;
constexpr const char* kSource = "source";
constexpr std::uint32_t kMaxReplicas = 1024;   // a stage's --members bound
constexpr std::uint64_t kMaxProcesses = 4096;  // instances times replicas, every stage's

// The names of a stage's processes: its instances, or its own name.
std::vector<std::string> ProcessNames(const config::PipelineStage& stage) {
  if (stage.instances_size() == 0) return {stage.name()};
  return {stage.instances().begin(), stage.instances().end()};
}

std::string Join(const std::vector<std::string>& items) {
  std::string out;
  for (const auto& item : items) out += (out.empty() ? "" : ",") + item;
  return out;
}

// `arg` with its placeholders replaced; an unknown one is reported through `problem`.
std::string Substitute(const std::string& arg,
                       const std::string& instance,
                       const std::map<std::string, std::vector<std::string>>& names,
                       const std::string& out,
                       std::string* problem) {
  std::string result;
  std::size_t at = 0;
  while (at < arg.size()) {
    const auto open = arg.find('{', at);
    if (open == std::string::npos) break;
    const auto close = arg.find('}', open);
    if (close == std::string::npos) {
      *problem = "'" + arg + "': '{' without '}'";
      return arg;
    }
    result += arg.substr(at, open - at);
    const std::string key = arg.substr(open + 1, close - open - 1);
    if (key == "instance" && !instance.empty()) {
      result += instance;
    } else if (key == "out") {
      if (out.empty()) {
        *problem = "'" + arg + "': {out} needs an output folder (reloc-plan --out)";
        return arg;
      }
      result += out;
    } else if (key.rfind("names:", 0) == 0 && names.count(key.substr(6)) != 0) {
      result += Join(names.at(key.substr(6)));
    } else {
      *problem = "'" + arg + "': unknown placeholder {" + key + "} (" +
                 (key == "instance" ? "the stage has no instances"
                                    : "{instance}, {out}, {names:STAGE} with a stage's name") +
                 ")";
      return arg;
    }
    at = close + 1;
  }
  return result + arg.substr(at);
}

std::map<std::string, std::vector<std::string>> NamesByStage(const config::Pipeline& pipeline) {
  std::map<std::string, std::vector<std::string>> names;
  for (const auto& stage : pipeline.stage()) names[stage.name()] = ProcessNames(stage);
  return names;
}

}  // namespace

std::vector<std::string> ValidatePipeline(const config::Pipeline& pipeline) {
  std::vector<std::string> problems;
  const auto names = NamesByStage(pipeline);
  std::set<std::string> stages, processes;
  int sources = 0;
  for (int i = 0; i < pipeline.stage_size(); ++i) {
    const auto& stage = pipeline.stage(i);
    const std::string where = "stage[" + std::to_string(i) + "]" +
                              (stage.name().empty() ? "" : " (" + stage.name() + ")");
    if (stage.name().empty()) problems.push_back(where + ".name: required");
    if (!stage.name().empty() && !stages.insert(stage.name()).second) {
      problems.push_back(where + ".name: repeated");
    }
    if (stage.executable().empty()) problems.push_back(where + ".executable: required");
    if (stage.replicas() < 1 || stage.replicas() > kMaxReplicas) {
      problems.push_back(where + ".replicas: " + std::to_string(stage.replicas()) + " (1 to " +
                         std::to_string(kMaxReplicas) + ")");
    }
    if (stage.executable() == kSource) {
      ++sources;
      if (stage.replicas() != 1) problems.push_back(where + ".replicas: a source has one");
      if (stage.instances_size() > 0) problems.push_back(where + ".instances: a source has none");
      if (stage.lockstep_consumer()) {
        problems.push_back(where + ".lockstep_consumer: a source does not wait for itself");
      }
    }
    for (const auto& process : ProcessNames(stage)) {
      if (process.empty()) problems.push_back(where + ".instances: an empty name");
      if (!processes.insert(process).second) {
        problems.push_back(where + ": process name '" + process + "' repeated");
      }
    }
    for (const auto& instance :
         stage.instances_size() > 0 ? ProcessNames(stage) : std::vector<std::string>{""}) {
      for (const auto& arg : stage.args()) {
        std::string problem;
        Substitute(arg, instance, names, "out", &problem);
        if (!problem.empty()) {
          problems.push_back(where + ".args: " + problem);
          break;
        }
      }
    }
  }
  std::uint64_t planned = 0;
  for (const auto& stage : pipeline.stage()) {
    planned += ProcessNames(stage).size() * std::uint64_t{stage.replicas()};
  }
  if (planned > kMaxProcesses) {
    problems.push_back("stage: " + std::to_string(planned) + " processes (instances times " +
                       "replicas; at most " + std::to_string(kMaxProcesses) + ")");
  }
  if (sources != 1) {
    problems.push_back("stage: " + std::to_string(sources) +
                       " stages with executable \"source\"; a pipeline has one source");
  }
  return problems;
}

config::Pipeline ReadPipelineFile(const std::string& path) {
  config::Pipeline pipeline;
  ParseTextProto(ReadTextFile(path, "pipeline", kMaxPipelineBytes), path, "pipeline", &pipeline);
  const auto problems = ValidatePipeline(pipeline);
  if (!problems.empty()) {
    std::string message = path + ": invalid pipeline:";
    for (const auto& p : problems) message += "\n  " + p;
    throw ConfigError(message);
  }
  return pipeline;
}

namespace {

// Applies `edit` to the stage named `name` in a copy of `pipeline`, which replaces it if still
// valid; the pipeline is left as it was when the change is refused. `what` (the option and its
// value, e.g. "--replicas 'seif=2'") begins every error.
template <class Edit>
void EditStage(config::Pipeline* pipeline,
               const std::string& name,
               const std::string& what,
               const Edit& edit) {
  config::Pipeline changed = *pipeline;
  for (auto& stage : *changed.mutable_stage()) {
    if (stage.name() != name) continue;
    edit(stage);
    const auto problems = ValidatePipeline(changed);
    if (!problems.empty()) throw ConfigError(what + ": " + problems.front());
    *pipeline = std::move(changed);
    return;
  }
  throw ConfigError(what + ": the pipeline has no stage " + name);
}

}  // namespace

void SetInstances(config::Pipeline* pipeline, const std::string& spec) {
  const std::string what = "--instances '" + spec + "'";
  const auto equals = spec.find('=');
  if (equals == std::string::npos || equals == 0 || equals + 1 == spec.size()) {
    throw ConfigError(what + ": expected STAGE=NAME,NAME,...");
  }
  const std::string name = spec.substr(0, equals);
  EditStage(pipeline, name, what, [&](config::PipelineStage& stage) {
    if (stage.instances_size() == 0) {
      throw ConfigError(what + ": stage " + name + " has no instances");
    }
    stage.clear_instances();
    std::size_t at = equals + 1;
    while (true) {
      const auto comma = spec.find(',', at);
      stage.add_instances(spec.substr(at, comma == std::string::npos ? comma : comma - at));
      if (comma == std::string::npos) break;
      at = comma + 1;
    }
  });
}

void SetReplicas(config::Pipeline* pipeline, const std::string& spec) {
  const std::string what = "--replicas '" + spec + "'";
  const auto equals = spec.find('=');
  const std::string name = spec.substr(0, equals == std::string::npos ? 0 : equals);
  const std::string count = equals == std::string::npos ? "" : spec.substr(equals + 1);
  if (name.empty() || count.empty() || count.size() > 4 ||
      count.find_first_not_of("0123456789") != std::string::npos) {
    throw ConfigError(what + ": expected STAGE=K");
  }
  EditStage(pipeline, name, what, [&](config::PipelineStage& stage) {
    stage.set_replicas(static_cast<std::uint32_t>(std::stoul(count)));
  });
}

void RemoveStage(config::Pipeline* pipeline, const std::string& name) {
  auto* stages = pipeline->mutable_stage();
  for (int i = 0; i < stages->size(); ++i) {
    if (stages->Get(i).name() != name) continue;
    if (stages->Get(i).executable() == kSource) {
      throw ConfigError("--without " + name + ": a pipeline needs its source");
    }
    config::Pipeline without = *pipeline;
    without.mutable_stage()->DeleteSubrange(i, 1);
    const auto problems = ValidatePipeline(without);
    if (!problems.empty()) throw ConfigError("--without " + name + ": " + problems.front());
    *pipeline = std::move(without);
    return;
  }
  throw ConfigError("--without " + name + ": the pipeline has no stage " + name);
}

std::string SourceExecutable(const config::Scenario& scenario) {
  return scenario.has_dataset() ? "dataset-player" : "sensor-simulator";
}

config::Plan PlanPipeline(const config::Pipeline& pipeline,
                          const config::Scenario& scenario,
                          const PlanInputs& inputs) {
  const auto names = NamesByStage(pipeline);
  std::vector<std::string> scenario_args;
  if (!inputs.scenario_path.empty()) scenario_args = {"--scenario", inputs.scenario_path};
  for (const auto& setting : inputs.settings) {
    scenario_args.push_back("--set");
    scenario_args.push_back(setting);
  }
  config::Plan plan;
  std::vector<std::string> consumers;
  config::PlannedProcess* source = nullptr;
  for (const auto& stage : pipeline.stage()) {
    const bool instanced = stage.instances_size() > 0;
    const std::uint32_t replicas = stage.replicas();
    for (const auto& name : ProcessNames(stage)) {
      for (std::uint32_t replica = 1; replica <= replicas; ++replica) {
        config::PlannedProcess* p = plan.add_process();
        p->set_name(replicas == 1 ? name : name + "-" + std::to_string(replica));
        p->set_consumer(name);
        p->set_stage(stage.name());
        p->set_executable(stage.executable() == kSource ? SourceExecutable(scenario)
                                                        : stage.executable());
        p->set_lockstep_consumer(stage.lockstep_consumer());
        if (stage.takes_scenario()) {
          for (const auto& arg : scenario_args) p->add_args(arg);
        }
        for (const auto& arg : stage.args()) {
          std::string problem;
          p->add_args(Substitute(arg, instanced ? name : "", names, inputs.out, &problem));
          if (!problem.empty()) {
            throw ConfigError("pipeline stage " + stage.name() + ": " + problem);
          }
        }
        if (replicas > 1) {
          for (const auto& arg : {std::string("--instance"),
                                  p->name(),
                                  std::string("--members"),
                                  std::to_string(replicas)}) {
            p->add_args(arg);
          }
        }
        if (stage.executable() == kSource) source = p;
      }
      if (stage.lockstep_consumer()) consumers.push_back(name);
    }
  }
  if (source != nullptr && !consumers.empty()) {
    source->add_args("--expect");
    source->add_args(Join(consumers));
  }
  return plan;
}

}  // namespace reloc
