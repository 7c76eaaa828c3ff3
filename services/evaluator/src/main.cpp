// evaluator: records every relocator's estimate against ground truth, per viewpoint, on DDS.
#include <iostream>

#include "reloc/app/logging.h"
#include "reloc/common/config_error.h"
#include "reloc/evaluation/evaluator_node.h"
#include "reloc/node/shutdown.h"

int main(int argc, char** argv) {
  reloc::InstallShutdownHandler();
  CLI::App app{"evaluator: each relocator's estimate against ground truth, per viewpoint"};
  reloc::evaluation::EvaluatorOptions options;
  reloc::evaluation::AddEvaluatorOptions(app, options);
  return reloc::RunMain("evaluator", app, argc, argv, [&] {
    reloc::SetupCommon("evaluator", options.common);
    return reloc::evaluation::RunEvaluator(options);
  });
}
