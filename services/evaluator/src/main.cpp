// evaluator: records every relocator's estimate against ground truth, per viewpoint, on DDS.
#include <iostream>

#include "reloc/common/config_error.h"
#include "reloc/evaluation/evaluator_node.h"
#include "reloc/node/logging.h"
#include "reloc/node/shutdown.h"

int main(int argc, char** argv) {
  reloc::InstallShutdownHandler();
  CLI::App app{"evaluator: each relocator's estimate against ground truth, per viewpoint"};
  reloc::evaluation::EvaluatorOptions options;
  reloc::evaluation::AddEvaluatorOptions(app, options);
  if (const int status = reloc::ParseCommandLine(app, argc, argv); status >= 0) return status;
  try {
    reloc::SetupCommon("evaluator", options.common);
    return reloc::evaluation::RunEvaluator(options);
  } catch (const reloc::ConfigError& e) {
    std::cerr << "evaluator: " << e.what() << "\n";
    return reloc::kConfigErrorExit;
  } catch (const std::exception& e) {
    std::cerr << "evaluator: " << e.what() << "\n";
    return 1;
  }
}
