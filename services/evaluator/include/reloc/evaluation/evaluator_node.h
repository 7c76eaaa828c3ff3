#pragma once
// The evaluator node: pairs ground truth with every named relocator's estimate per viewpoint
// (RunRecord), prints live progress and a summary table, and writes the run's record:
// DIR/viewpoints.csv (one row per scheme and viewpoint) and DIR/summary.json. A lockstep
// consumer: it acknowledges a viewpoint once its truth and every scheme's estimate are here, so
// no viewpoint is lost from the record (gaps in a stream are counted as missing). It exits once
// the run's last viewpoint is recorded (or on a signal, or after timeout_s, with what it has).

#include <CLI/CLI.hpp>
#include <string>
#include <vector>

#include "reloc/node/cli.h"

namespace reloc::evaluation {

struct EvaluatorOptions {
  CommonOptions common;
  std::string name = "evaluator";    // ack consumer name
  std::vector<std::string> schemes;  // estimate keys to wait for
  std::string out_dir;               // empty: print only
  std::uint32_t progress_every = 25;
  double timeout_s = 0.0;  // 0: none
};

void AddEvaluatorOptions(CLI::App& app, EvaluatorOptions& options);
// 0 when every viewpoint of the run was recorded for every scheme; 1 otherwise.
int RunEvaluator(const EvaluatorOptions& options);

}  // namespace reloc::evaluation
