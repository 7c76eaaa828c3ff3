#include "reloc/node/participant.h"

#include <fastdds/rtps/attributes/ServerAttributes.h>
#include <fastdds/rtps/transport/UDPv4TransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <filesystem>
#include <sstream>

#include "reloc/app/project_files.h"
#include "reloc/common/config_error.h"

namespace reloc::dds {
namespace {

using eprosima::fastdds::dds::DomainParticipantFactory;
using eprosima::fastdds::dds::DomainParticipantQos;
using eprosima::fastdds::rtps::UDPv4TransportDescriptor;
using eprosima::fastrtps::rtps::DiscoveryProtocol_t;
using eprosima::fastrtps::rtps::IPLocator;
using eprosima::fastrtps::rtps::Locator_t;
using eprosima::fastrtps::types::ReturnCode_t;

constexpr const char* kParticipantProfile = "reloc_participant";

}  // namespace

const std::vector<std::string>& ProfileNames() {
  static const std::vector<std::string> names = {
      "localhost", "localhost-udp", "lan", "discovery-server", "peers"};
  return names;
}

std::string DefaultIdentity(const std::string& participant_name) {
  const std::string first = participant_name.substr(0, participant_name.find('/'));
  if (first == "sensor-simulator" || first == "dataset-player" || first == "player") {
    return "source";
  }
  if (first == "plain-ransac-relocator") return "ransac-relocator";
  return first;
}

DdsSettings ResolveDdsSettings(const std::string& profile,
                               const std::string& interface_address,
                               const std::string& discovery_servers,
                               const std::string& security_dir,
                               const std::string& identity,
                               const std::string& peers) {
  const auto pick = [](const std::string& flag, const char* variable) -> std::string {
    if (!flag.empty()) return flag;
    const char* env = std::getenv(variable);
    return env != nullptr ? env : "";
  };
  DdsSettings settings;
  std::string chosen = pick(profile, "RELOC_DDS_PROFILE");
  // The default: UDP on 127.0.0.1, no shared memory. With Fast DDS 2.9's shared-memory transport
  // a stage killed and restarted was at times never matched again (scripts/bench-restarts: 4 to
  // 18 of 20 restarts rejoined, against 20 of 20 over UDP; docs/operations.md).
  if (chosen.empty()) chosen = "localhost-udp";
  const auto& names = ProfileNames();
  if (std::find(names.begin(), names.end(), chosen) != names.end()) {
    settings.profile_path =
        FindProjectFile("dds/" + chosen + ".xml", "common/profiles/" + chosen + ".xml");
  } else {
    settings.profile_path = chosen;
  }
  settings.interface_address = pick(interface_address, "RELOC_DDS_INTERFACE");
  settings.discovery_servers = pick(discovery_servers, "RELOC_DDS_DISCOVERY_SERVER");
  settings.security_dir = pick(security_dir, "RELOC_DDS_SECURITY");
  settings.identity = pick(identity, "RELOC_DDS_IDENTITY");
  settings.peers = pick(peers, "RELOC_DDS_PEERS");
  return settings;
}

namespace {

// What a profile needs from the deployment, declared by the property "reloc.requires"
// ("interface", "discovery-server") in its participant profile.
bool Requires(const DomainParticipantQos& qos, const std::string& what) {
  for (const auto& property : qos.properties().properties()) {
    if (property.name() == "reloc.requires" && property.value() == what) return true;
  }
  return false;
}

// Every UDP transport of the profile listens and sends on `address` only.
void RestrictToInterface(DomainParticipantQos& qos, const std::string& address) {
  for (auto& transport : qos.transport().user_transports) {
    if (const auto udp = std::dynamic_pointer_cast<UDPv4TransportDescriptor>(transport)) {
      auto copy = std::make_shared<UDPv4TransportDescriptor>(*udp);  // the XML's stays as it is
      copy->interfaceWhiteList = {address};
      transport = copy;
    }
  }
}

}  // namespace

std::vector<std::string> ResolvePeers(const std::string& peers,
                                      std::vector<std::string>* unresolved) {
  std::vector<std::string> addresses;
  std::stringstream list(peers);
  std::string name;
  while (std::getline(list, name, ',')) {
    name.erase(0, name.find_first_not_of(" \t"));
    name.erase(name.find_last_not_of(" \t") + 1);
    if (name.empty()) continue;
    std::vector<std::string> found;
    if (IPLocator::isIPv4(name)) {
      found.push_back(name);
    } else {
      const auto resolved = IPLocator::resolveNameDNS(name).first;  // every IPv4 address
      found.assign(resolved.begin(), resolved.end());
    }
    if (found.empty() && unresolved != nullptr) unresolved->push_back(name);
    for (const auto& address : found) {
      if (std::find(addresses.begin(), addresses.end(), address) == addresses.end()) {
        addresses.push_back(address);
      }
    }
  }
  return addresses;
}

// DDS Security with Fast DDS's builtin plugins (authentication PKI-DH, access control
// Permissions, cryptography AES-GCM-GMAC) and the keystore's files for this identity.
void Participant::EnableSecurity(DomainParticipantQos& qos,
                                 const DdsSettings& settings,
                                 const std::string& name) {
  namespace fs = std::filesystem;
  security_identity_ = settings.identity.empty() ? DefaultIdentity(name) : settings.identity;
  const fs::path ks = fs::absolute(settings.security_dir);
  const fs::path id = ks / security_identity_;
  const std::vector<fs::path> needed = {ks / "ca" / "identity_ca.pem",
                                        ks / "ca" / "permissions_ca.pem",
                                        ks / "governance.p7s",
                                        id / "cert.pem",
                                        id / "key.pem",
                                        id / "permissions.p7s"};
  for (const auto& f : needed) {
    if (!fs::exists(f)) {
      throw ConfigError("DDS Security: " + f.string() + " is missing (identity '" +
                        security_identity_ + "'; make the keystore with scripts/make-keystore)");
    }
  }
  auto file = [](const fs::path& p) { return "file://" + p.string(); };
  auto& props = qos.properties().properties();
  props.emplace_back("dds.sec.auth.plugin", "builtin.PKI-DH");
  props.emplace_back("dds.sec.auth.builtin.PKI-DH.identity_ca", file(needed[0]));
  props.emplace_back("dds.sec.auth.builtin.PKI-DH.identity_certificate", file(needed[3]));
  props.emplace_back("dds.sec.auth.builtin.PKI-DH.private_key", file(needed[4]));
  props.emplace_back("dds.sec.access.plugin", "builtin.Access-Permissions");
  props.emplace_back("dds.sec.access.builtin.Access-Permissions.permissions_ca", file(needed[1]));
  props.emplace_back("dds.sec.access.builtin.Access-Permissions.governance", file(needed[2]));
  props.emplace_back("dds.sec.access.builtin.Access-Permissions.permissions", file(needed[5]));
  props.emplace_back("dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC");
  spdlog::info("DDS Security: identity '{}', keystore {}", security_identity_, ks.string());
}

Participant::Participant(const std::string& name, int domain, const DdsSettings& settings)
    : name_(name), profile_path_(settings.profile_path) {
  if (!std::filesystem::exists(profile_path_)) {
    throw ConfigError("DDS profile file not found: " + profile_path_);
  }
  auto* factory = DomainParticipantFactory::get_instance();
  if (factory->load_XML_profiles_file(profile_path_) != ReturnCode_t::RETCODE_OK) {
    throw ConfigError("cannot load DDS profile file " + profile_path_);
  }
  DomainParticipantQos qos;
  if (factory->get_participant_qos_from_profile(kParticipantProfile, qos) !=
      ReturnCode_t::RETCODE_OK) {
    throw ConfigError(profile_path_ + " defines no participant profile \"" + kParticipantProfile +
                      "\"");
  }
  if (!settings.interface_address.empty()) {
    RestrictToInterface(qos, settings.interface_address);
  } else if (Requires(qos, "interface")) {
    throw ConfigError(profile_path_ +
                      " needs the interface to use: --dds-interface ADDRESS or "
                      "RELOC_DDS_INTERFACE");
  }
  auto& discovery = qos.wire_protocol().builtin.discovery_config;
  if (!settings.discovery_servers.empty()) {
    eprosima::fastdds::rtps::RemoteServerList_t servers;
    if (!eprosima::fastdds::rtps::load_environment_server_info(settings.discovery_servers,
                                                               servers)) {
      throw ConfigError("cannot read the discovery servers \"" + settings.discovery_servers +
                        "\" (expected host:port;host:port, position = server id)");
    }
    if (discovery.discoveryProtocol != DiscoveryProtocol_t::SERVER &&
        discovery.discoveryProtocol != DiscoveryProtocol_t::BACKUP) {
      discovery.discoveryProtocol = DiscoveryProtocol_t::CLIENT;
    }
    discovery.m_DiscoveryServers = servers;
  } else if (Requires(qos, "discovery-server")) {
    throw ConfigError(profile_path_ +
                      " needs the discovery servers: --dds-discovery-server HOST:PORT or "
                      "RELOC_DDS_DISCOVERY_SERVER");
  }
  if (!settings.peers.empty()) {
    // Unicast SPDP to every address the names have now (port 0: the domain's well-known ports
    // of the first participants). A peer not up yet is skipped: SPDP is answered both ways, so
    // it finds this participant when it starts and resolves this one's name.
    std::vector<std::string> unresolved;
    for (const auto& address : ResolvePeers(settings.peers, &unresolved)) {
      Locator_t peer;
      peer.kind = LOCATOR_KIND_UDPv4;
      IPLocator::setIPv4(peer, address);
      qos.wire_protocol().builtin.initialPeersList.push_back(peer);
    }
    for (const auto& peer : unresolved) {
      spdlog::info("DDS peer '{}' does not resolve (not up yet?): it will announce itself", peer);
    }
  } else if (Requires(qos, "peers")) {
    throw ConfigError(profile_path_ +
                      " needs the peers to announce to: --dds-peers HOST,HOST or RELOC_DDS_PEERS");
  }
  if (!settings.security_dir.empty()) EnableSecurity(qos, settings, name);
  qos.name(name);
  participant_ = factory->create_participant(domain, qos);
  if (participant_ == nullptr && !settings.security_dir.empty()) {
    throw ConfigError("DDS Security refused to start participant '" + name + "' as identity '" +
                      security_identity_ + "' with keystore " + settings.security_dir +
                      ": a certificate not signed by the keystore's identity CA, a governance or "
                      "permissions document not signed by its permissions CA (or altered since), "
                      "or permissions for another subject (Fast DDS's log above says which)");
  }
  if (participant_ == nullptr) {
    throw DdsError("cannot create a DDS participant on domain " + std::to_string(domain) +
                   " with profile " + profile_path_);
  }
  publisher_ = participant_->create_publisher(eprosima::fastdds::dds::PUBLISHER_QOS_DEFAULT);
  subscriber_ = participant_->create_subscriber(eprosima::fastdds::dds::SUBSCRIBER_QOS_DEFAULT);
  if (publisher_ == nullptr || subscriber_ == nullptr) {
    factory->delete_participant(participant_);
    throw DdsError("cannot create a DDS publisher or subscriber");
  }
  watchdog_ = std::make_unique<EventWatchdog>(name, EventWatchdog::StallSFromEnvironment());
}

Participant::~Participant() {
  // Writers and readers (Writer<>, Reader<>) are owned and deleted by their holders first. The
  // watchdog outlives the deletion: a deadlocked participant's deletion never returns.
  participant_->delete_contained_entities();
  DomainParticipantFactory::get_instance()->delete_participant(participant_);
  watchdog_.reset();
}

eprosima::fastdds::dds::Topic* Participant::GetTopic(
    const std::string& name, const std::function<eprosima::fastdds::dds::TopicDataType*()>& make) {
  if (const auto it = topics_.find(name); it != topics_.end()) return it->second;
  eprosima::fastdds::dds::TypeSupport type(make());
  if (type.register_type(participant_) != ReturnCode_t::RETCODE_OK) {
    throw DdsError("cannot register type " + type.get_type_name());
  }
  auto* topic = participant_->create_topic(
      name, type.get_type_name(), eprosima::fastdds::dds::TOPIC_QOS_DEFAULT);
  if (topic == nullptr) throw DdsError("cannot create topic " + name);
  topics_[name] = topic;
  return topic;
}

}  // namespace reloc::dds
