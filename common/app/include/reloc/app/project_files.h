#pragma once
// Files the project ships (profiles, scenarios, scripts), found from any executable.

#include <string>

namespace reloc {

// <source tree>/<source_relative> while the source tree exists (so an edit takes effect without a
// rebuild), else share/reloc/<share_relative> beside the executable's bin/ folder (the build
// tree's copy, or an installed layout such as a container image).
std::string FindProjectFile(const std::string& share_relative, const std::string& source_relative);

// The default scenario of every service and tool: scenarios/paper.textproto.
std::string DefaultScenarioPath();

}  // namespace reloc
