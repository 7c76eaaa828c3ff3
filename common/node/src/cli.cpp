#include "reloc/node/cli.h"

#include <unistd.h>

#include <array>

#include "reloc/app/logging.h"
#include "reloc/node/health.h"

namespace reloc {

void AddCommonOptions(CLI::App& app, CommonOptions& options) {
  app.add_option("--log-level", options.log_level, "Log level")
      ->check(CLI::IsMember(LogLevelNames()))
      ->capture_default_str();
  app.add_option("--domain", options.domain, "DDS domain id")
      ->check(CLI::Range(0, 232))
      ->capture_default_str();
  app.add_option(
      "--dds-profile",
      options.dds_profile,
      "Fast DDS profile: localhost, localhost-udp, lan, discovery-server, peers, or an XML "
      "file (default: $RELOC_DDS_PROFILE, else localhost-udp: nothing leaves the host)");
  app.add_option("--dds-interface",
                 options.dds_interface,
                 "Address of the interface UDP uses (the lan profile needs it; default: "
                 "$RELOC_DDS_INTERFACE)");
  app.add_option("--dds-discovery-server",
                 options.dds_discovery_server,
                 "Discovery servers host:port;host:port, position = server id (the "
                 "discovery-server profile needs it; default: $RELOC_DDS_DISCOVERY_SERVER)");
  app.add_option("--dds-peers",
                 options.dds_peers,
                 "Participants to announce to, host,host (the peers profile needs it; default: "
                 "$RELOC_DDS_PEERS)");
  app.add_option("--dds-security",
                 options.dds_security,
                 "DDS Security keystore (scripts/make-keystore): authenticate, encrypt, enforce "
                 "permissions (default: $RELOC_DDS_SECURITY, else off)");
  app.add_option("--dds-identity",
                 options.dds_identity,
                 "With --dds-security: the keystore identity to run as (default: "
                 "$RELOC_DDS_IDENTITY, else the executable's own)");
  app.add_option("--health-file",
                 options.health_file,
                 "Refresh this file every second while the main loop runs, for healthchecks "
                 "(default: $RELOC_HEALTH_FILE, else none)");
}

namespace {
std::string& ProgramName() {
  static std::string name;
  return name;
}
}  // namespace

void SetupCommon(const std::string& program_name, const CommonOptions& options) {
  ProgramName() = program_name;
  SetupLogging(program_name, options.log_level);
  ConfigureHealthFile(options.health_file, program_name);
}

dds::DdsSettings DdsSettingsOf(const CommonOptions& options) {
  dds::DdsSettings settings = dds::ResolveDdsSettings(options.dds_profile,
                                                      options.dds_interface,
                                                      options.dds_discovery_server,
                                                      options.dds_security,
                                                      options.dds_identity,
                                                      options.dds_peers);
  // Under DDS Security a process runs as its executable's identity unless told otherwise.
  if (settings.identity.empty() && !ProgramName().empty()) {
    settings.identity = dds::DefaultIdentity(ProgramName());
  }
  return settings;
}

void AddStageOptions(CLI::App& app, StageOptions& options) {
  app.add_option("--name", options.name, "Consumer name in lockstep acknowledgements")
      ->capture_default_str();
  app.add_option("--pair-timeout-s",
                 options.pair_timeout_s,
                 "Give up waiting for a viewpoint's odometry or other half after this long")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_flag("--exit-when-done",
               options.exit_when_done,
               "Exit once the run's last viewpoint is processed");
  AddInstanceOptions(app, &options.instance, &options.members);
}

void AddInstanceOptions(CLI::App& app, std::string* instance, std::size_t* members) {
  app.add_option("--instance",
                 *instance,
                 "Scale out: this instance's name; the stage's instances share the run's robots "
                 "(default with --members above 1: HOSTNAME-PID)");
  app.add_option("--members",
                 *members,
                 "Scale out: send ready once this many instances of the stage are live")
      ->check(CLI::Range(1, 1024))
      ->capture_default_str();
  // Replicas started alike (compose --scale, a deployment's replicas) name themselves.
  app.parse_complete_callback([instance, members] {
    if (instance->empty() && *members > 1) *instance = DefaultInstanceName();
  });
}

std::string DefaultInstanceName() {
  std::array<char, 256> host{};
  if (gethostname(host.data(), host.size() - 1) != 0) host[0] = '\0';
  return std::string(host.data()) + "-" + std::to_string(getpid());
}

}  // namespace reloc
