#pragma once
// The --oracle option of the in-process evaluation tools (reloc-eval, seif-eval): one
// definition, so that the tools take the same names and say the same of them.

#include <CLI/CLI.hpp>
#include <string>

#include "reloc/pipeline/pipeline.h"

namespace reloc::pipeline {

inline CLI::Option* AddOracleOption(CLI::App& app, Oracles* oracles) {
  return app
      .add_option_function<std::string>(
          "--oracle",
          [oracles](const std::string& name) { ParseOracles(name, oracles); },
          "Ablation, evaluation only: none, detector (only true landmark returns reach SEIF), "
          "association (SEIF told which object each return is), both, closure (SEIF's own "
          "association, but a landmark return it leaves unpaired is paired with the landmark "
          "its true landmark made before: loop closure known), closure-cluster (the same, "
          "known only to the cluster: paired with the landmark its true landmark's cluster, "
          "landmarks within 2 range sigmas of each other, made first), movers-pose-free "
          "(SEIF's own association, but a mover's return updates its landmark alone, never the "
          "robot's pose), movers-hidden (the relocator is not given the landmarks most of whose "
          "returns came from movers; SEIF unchanged)")
      ->check(CLI::IsMember(OracleNames()));
}

}  // namespace reloc::pipeline
