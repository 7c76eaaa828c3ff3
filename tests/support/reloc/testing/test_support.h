#pragma once
// Helpers shared by the unit tests: the project's scenarios and small variants of them.

#include <string>

#include "scenario.pb.h"

namespace reloc::testing {

// A file of the source tree, e.g. "scenarios/paper.textproto".
std::string SourcePath(const std::string& relative);

// scenarios/paper.textproto, loaded and validated.
config::Scenario PaperScenario();

// The paper's scenario shrunk for fast tests: a 100 m x 60 m world, 2000 landmarks, a 40 m path.
config::Scenario SmallScenario();

}  // namespace reloc::testing
