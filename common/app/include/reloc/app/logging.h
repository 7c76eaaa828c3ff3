#pragma once
// spdlog setup shared by every executable: one stderr logger, the level from --log-level.

#include <string>
#include <vector>

namespace reloc {

// Level names accepted by --log-level.
const std::vector<std::string>& LogLevelNames();

// Sets up the default logger (stderr, "[time] [level] [name] message"). Throws
// std::invalid_argument on an unknown level.
void SetupLogging(const std::string& program_name, const std::string& level);

}  // namespace reloc
