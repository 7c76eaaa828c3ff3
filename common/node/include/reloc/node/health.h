#pragma once
// Liveness for container healthchecks and supervisors. A stage's loop calls Heartbeat() on every
// turn (loops turn at least every 200 ms, also when idle); with a health file configured
// (--health-file PATH or RELOC_HEALTH_FILE) the file is rewritten at most once a second with
// "<program> <unix seconds> <pid>". A stuck loop stops refreshing it: a healthcheck tests that the
// file is fresh (docker/docker-compose.yml: find PATH -newermt '-10 seconds').

#include <string>

namespace reloc {

// Empty `path`: RELOC_HEALTH_FILE, else no health file. Called once at start.
void ConfigureHealthFile(const std::string& path, const std::string& program_name);

// Refreshes the health file if one is configured and a second has passed. Never throws; a file
// that cannot be written is logged once.
void Heartbeat();

// The configured health file, empty when none.
const std::string& HealthFilePath();

}  // namespace reloc
