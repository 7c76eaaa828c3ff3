#pragma once
// A pipeline description (pipelines/*.textproto, idl/pipeline.proto) made into the processes to
// start: executables and arguments, the source resolved from the scenario, the scenario and its
// overrides passed on, the source told which consumers to wait for. What scripts/demo, the tests,
// the soak and the benches start (through build/bin/reloc-plan). No DDS.

#include <string>
#include <vector>

#include "pipeline.pb.h"
#include "scenario.pb.h"

namespace reloc {

// Parses and checks a pipeline file. Throws ConfigError naming the file position (a parse error)
// or the stage and field (a check).
config::Pipeline ReadPipelineFile(const std::string& path);

// Every problem of a parsed pipeline: stage names missing or repeated, no or several sources, an
// executable missing, a placeholder unknown or naming no stage, a process name repeated.
std::vector<std::string> ValidatePipeline(const config::Pipeline& pipeline);

// Replaces the instances of a stage, "STAGE=a,b,c" (e.g. "ransac-relocator=hybrid" to run one
// relocator). Throws ConfigError for a malformed spec, a stage the pipeline lacks or one without
// instances.
void SetInstances(config::Pipeline* pipeline, const std::string& spec);

// Sets how many replicas of a stage's processes share a fleet's robots, "STAGE=K" (e.g.
// "seif=2"). Throws ConfigError for a malformed spec, a stage the pipeline lacks, the source, or
// K out of range.
void SetReplicas(config::Pipeline* pipeline, const std::string& spec);

// Removes a stage (e.g. the evaluator, for a bench). Throws ConfigError for a stage the pipeline
// lacks, the source, or one that another stage's arguments name ({names:STAGE}).
void RemoveStage(config::Pipeline* pipeline, const std::string& name);

// The executable that plays a scenario: the dataset-player for a scenario with a dataset section,
// else the sensor-simulator. The one place that decides.
std::string SourceExecutable(const config::Scenario& scenario);

struct PlanInputs {
  std::string scenario_path;          // passed on as --scenario (empty: none)
  std::vector<std::string> settings;  // passed on as --set, in order
  std::string out;                    // {out}
};

// The processes in the pipeline's order (a stage's replicas after one another). The source's
// arguments end with --expect and every lockstep consumer's name (comma-separated; a replicated
// process once). `scenario` decides the source's executable.
config::Plan PlanPipeline(const config::Pipeline& pipeline,
                          const config::Scenario& scenario,
                          const PlanInputs& inputs);

}  // namespace reloc
