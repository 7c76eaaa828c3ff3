#pragma once
// A DDS domain participant made from the project's profile, with typed writers and readers.
//
// The participant QoS comes from the XML profile "reloc_participant" of the selected profile file
// (dds_settings.h; common/profiles/localhost.xml by default), with the interface and discovery
// servers of the settings applied on top.
// Never a freshly built DomainParticipantQos: that would ignore the profile and multicast on every
// interface.

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>

#include "reloc/node/dds_settings.h"
#include "reloc/node/event_watchdog.h"
#include "reloc/node/qos.h"

namespace reloc::dds {

class DdsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Participant {
 public:
  // Throws ConfigError when the profile cannot be loaded or asks for a setting that is missing
  // (the LAN profile's interface, the discovery-server profile's servers), DdsError when an entity
  // cannot be created.
  Participant(const std::string& name, int domain, const DdsSettings& settings);
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  // The topic `name` of type `PubSubType`, created on first use.
  template <class PubSubType>
  eprosima::fastdds::dds::Topic* GetTopic(const std::string& name) {
    return GetTopic(name, [] { return new PubSubType(); });
  }

  eprosima::fastdds::dds::Publisher* publisher() const { return publisher_; }
  eprosima::fastdds::dds::Subscriber* subscriber() const { return subscriber_; }
  eprosima::fastdds::dds::DomainParticipant* get() const { return participant_; }
  const std::string& name() const { return name_; }
  const std::string& profile_path() const { return profile_path_; }
  // The keystore identity it runs as under DDS Security (empty: security off).
  const std::string& security_identity() const { return security_identity_; }
  // Signs of life of the participant's event thread (event_watchdog.h): the writers report them.
  EventWatchdog& watchdog() { return *watchdog_; }

 private:
  eprosima::fastdds::dds::Topic* GetTopic(
      const std::string& name, const std::function<eprosima::fastdds::dds::TopicDataType*()>& make);

  void EnableSecurity(eprosima::fastdds::dds::DomainParticipantQos& qos,
                      const DdsSettings& settings,
                      const std::string& name);

  std::string name_;
  std::string profile_path_;
  std::string security_identity_;
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  std::map<std::string, eprosima::fastdds::dds::Topic*> topics_;
  std::unique_ptr<EventWatchdog> watchdog_;
};

}  // namespace reloc::dds
