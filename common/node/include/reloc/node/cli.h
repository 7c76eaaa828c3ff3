#pragma once
// Options every DDS executable shares (domain, profile, security, health), and the CLI11 wiring
// for them. What every executable shares, DDS or not, is in reloc/app/cli.h.

#include <CLI/CLI.hpp>
#include <string>
#include <utility>
#include <vector>

#include "reloc/app/cli.h"
#include "reloc/node/dds_settings.h"

namespace reloc {

struct CommonOptions {
  std::string log_level = "info";
  int domain = 0;
  // The DDS profile and its deployment values (dds_settings.h); empty: the variable, else the
  // default.
  std::string dds_profile;
  std::string dds_interface;
  std::string dds_discovery_server;
  std::string dds_peers;
  std::string dds_security;
  std::string dds_identity;
  std::string health_file;  // health.h; empty: RELOC_HEALTH_FILE, else none
};

// What every executable does first: logging (--log-level) and the health file (health.h).
void SetupCommon(const std::string& program_name, const CommonOptions& options);

// The DDS settings the options (and the environment) select.
dds::DdsSettings DdsSettingsOf(const CommonOptions& options);

void AddCommonOptions(CLI::App& app, CommonOptions& options);

// Options of a stage that pairs odometry with another stream and acknowledges viewpoints.
struct StageOptions {
  StageOptions() = default;
  explicit StageOptions(std::string stage_name) : name(std::move(stage_name)) {}
  std::string name;             // consumer name in lockstep acknowledgements
  double pair_timeout_s = 2.0;  // give up waiting for a viewpoint's other half after this long
  bool exit_when_done = false;  // exit once the run's last viewpoint is processed
  // Scaled out: this instance's name among the stage's (`name`'s) instances, which share the
  // run's robots (reloc/node/instance_group.h); empty: the only one.
  std::string instance;
  std::size_t members = 1;  // ready only once this many instances are live
};

void AddStageOptions(CLI::App& app, StageOptions& options);
// --instance and --members: a stage scaled out (reloc/node/instance_group.h).
void AddInstanceOptions(CLI::App& app, std::string* instance, std::size_t* members);
// HOSTNAME-PID: the instance name of a stage given --members above 1 and no --instance (unique on
// a host, and across containers, whose host names differ).
std::string DefaultInstanceName();

}  // namespace reloc
