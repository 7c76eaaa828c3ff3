#pragma once
// Which Fast DDS profile a process uses, and the deployment values a profile leaves open.
//
// One selection for every service and tool (docs/deployment.md):
//   --dds-profile NAME|FILE       $RELOC_DDS_PROFILE       default: localhost-udp
//   --dds-interface ADDRESS       $RELOC_DDS_INTERFACE     the LAN profile's interface
//   --dds-discovery-server LIST   $RELOC_DDS_DISCOVERY_SERVER
//                                 the discovery servers, "host:port;host:port" (position = server
//                                 id, as `fastdds discovery -i ID` numbers them)
//   --dds-peers LIST              $RELOC_DDS_PEERS         the peers profile's participants to
//                                 announce to, "host,host" (names resolved at start; one that does
//                                 not resolve yet is skipped: it finds this one when it starts)
//   --dds-security KEYSTORE       $RELOC_DDS_SECURITY      DDS Security (docs/security.md): the
//                                 keystore scripts/make-keystore made; off when empty
//   --dds-identity NAME           $RELOC_DDS_IDENTITY      the keystore identity to run as
//                                 (default: the executable's, DefaultIdentity)
// A flag wins over its variable. The project's profiles, by name (common/profiles/NAME.xml):
//   localhost-udp     UDP on 127.0.0.1 only (the default: nothing leaves the host; restarted
//                     stages rejoin, docs/operations.md)
//   localhost         shared memory and UDP on 127.0.0.1 (opt-in: a restarted stage is at
//                     times never matched again with Fast DDS 2.9's shared memory)
//   lan               shared memory and UDP on one chosen interface, multicast discovery
//   discovery-server  UDP only, a client of the `fastdds discovery` servers named
//   peers             UDP only, discovery by unicast to the peers named, nothing multicast (a
//                     container network without a discovery server: DDS Security, whose
//                     discovery Fast DDS 2.9's discovery server cannot relay)
// Any other value is a profile file of the user's; it must define "reloc_participant".

#include <string>
#include <vector>

namespace reloc::dds {

struct DdsSettings {
  std::string profile_path;       // the XML file
  std::string interface_address;  // empty: as the profile says
  std::string discovery_servers;  // empty: as the profile says
  std::string peers;              // empty: as the profile says
  std::string security_dir;       // empty: no DDS Security
  std::string identity;           // empty: DefaultIdentity(participant name)
};

// The keystore identity an executable runs as by default (DdsSettingsOf: from the program name
// SetupCommon was given; else from the participant name's first part):
// sensor-simulator, dataset-player and player are the "source"; plain-ransac-relocator runs as
// "ransac-relocator"; anything else as itself (landmark-detector, seif, ransac-relocator,
// evaluator, topic-monitor, recorder).
std::string DefaultIdentity(const std::string& participant_name);

// The project's profile names, in the order of the help text.
const std::vector<std::string>& ProfileNames();

// The IPv4 addresses of a peers list ("host,host": names or addresses), each once, in order;
// names that resolve to nothing now are added to `unresolved`.
std::vector<std::string> ResolvePeers(const std::string& peers,
                                      std::vector<std::string>* unresolved = nullptr);

// Applies the environment fallbacks and resolves a profile name to the project's file. Never
// throws; a missing file is reported when the participant is made.
DdsSettings ResolveDdsSettings(const std::string& profile,
                               const std::string& interface_address,
                               const std::string& discovery_servers,
                               const std::string& security_dir = "",
                               const std::string& identity = "",
                               const std::string& peers = "");

}  // namespace reloc::dds
