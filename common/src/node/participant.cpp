#include "reloc/node/participant.h"

#include <unistd.h>

#include <cstdlib>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/qos/DomainParticipantQos.hpp>
#include <filesystem>

#include "reloc/common/config_error.h"

#ifndef RELOC_SOURCE_DIR
#error "RELOC_SOURCE_DIR must name the source tree"
#endif

namespace reloc::dds {
namespace {

using eprosima::fastdds::dds::DomainParticipantFactory;
using eprosima::fastdds::dds::DomainParticipantQos;
using eprosima::fastrtps::types::ReturnCode_t;

constexpr const char* kParticipantProfile = "reloc_participant";

std::filesystem::path ExecutableDir() {
  std::error_code error;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", error);
  return error ? std::filesystem::path() : exe.parent_path();
}

}  // namespace

std::string FindProjectFile(const std::string& share_relative, const std::string& source_relative) {
  const std::filesystem::path in_source = std::filesystem::path(RELOC_SOURCE_DIR) / source_relative;
  if (std::filesystem::exists(in_source)) return in_source.string();
  const auto beside = ExecutableDir() / ".." / "share" / "reloc" / share_relative;
  return std::filesystem::weakly_canonical(beside).string();
}

std::string ResolveProfilePath(const std::string& requested) {
  if (!requested.empty()) return requested;
  if (const char* env = std::getenv("RELOC_DDS_PROFILE"); env != nullptr && *env != '\0') {
    return env;
  }
  return FindProjectFile("dds/localhost.xml", "common/profiles/localhost.xml");
}

Participant::Participant(const std::string& name, int domain, const std::string& profile_path)
    : name_(name), profile_path_(profile_path) {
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
  qos.name(name);
  participant_ = factory->create_participant(domain, qos);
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
}

Participant::~Participant() {
  // Writers and readers (Writer<>, Reader<>) are owned and deleted by their holders first.
  participant_->delete_contained_entities();
  DomainParticipantFactory::get_instance()->delete_participant(participant_);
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
