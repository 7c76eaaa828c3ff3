#include "reloc/node/endpoints.h"

#include <spdlog/spdlog.h>

#include <fastdds/dds/core/status/StatusMask.hpp>

namespace reloc::dds::internal {

namespace fdds = eprosima::fastdds::dds;

namespace {

// An unkeyed stream has one instance, and Fast DDS bounds it by max_samples, not by the
// per-instance limit of the preset: its endpoints hold `samples`.
template <class Qos>
void BoundUnkeyedStream(
    Participant& participant, fdds::Topic* topic, QosPreset preset, int samples, Qos& qos) {
  const fdds::TypeSupport type = participant.get()->find_type(topic->get_type_name());
  if (preset == QosPreset::kStream && !type.empty() && !type->m_isGetKeyDefined) {
    qos.resource_limits().max_instances = 1;
    qos.resource_limits().max_samples = samples;
    qos.resource_limits().max_samples_per_instance = samples;
  }
}

}  // namespace

fdds::DataWriter* CreateWriter(Participant& participant,
                               fdds::Topic* topic,
                               QosPreset preset,
                               fdds::DataWriterListener* listener,
                               int stream_history) {
  auto* publisher = participant.publisher();
  auto qos = MakeWriterQos(preset, publisher->get_default_datawriter_qos());
  // Without this a writer kept 4096 samples, and SEIF's growing local maps made its memory grow
  // with the square of the run (166 MB over 1300 viewpoints in the soak). Each writer says how
  // many it keeps (kStreamWriterHistory unless it says otherwise).
  BoundUnkeyedStream(participant, topic, preset, stream_history, qos);
  auto* writer = publisher->create_datawriter(topic,
                                              qos,
                                              listener,
                                              fdds::StatusMask::publication_matched()
                                                  << fdds::StatusMask::offered_deadline_missed());
  if (writer == nullptr) throw DdsError("cannot create a writer on topic " + topic->get_name());
  return writer;
}

fdds::DataReader* CreateReader(Participant& participant,
                               fdds::Topic* topic,
                               QosPreset preset,
                               fdds::DataReaderListener* listener) {
  auto* subscriber = participant.subscriber();
  auto qos = MakeReaderQos(preset, subscriber->get_default_datareader_qos());
  BoundUnkeyedStream(participant, topic, preset, kStreamReaderLimit, qos);
  const auto mask = fdds::StatusMask::data_available()
                    << fdds::StatusMask::subscription_matched() << fdds::StatusMask::sample_lost();
  auto* reader = subscriber->create_datareader(topic, qos, listener, mask);
  if (reader == nullptr) throw DdsError("cannot create a reader on topic " + topic->get_name());
  return reader;
}

bool WriteBlocking(fdds::DataWriter* writer,
                   void* sample,
                   const std::function<bool()>& keep_trying) {
  using eprosima::fastrtps::types::ReturnCode_t;
  while (true) {
    const ReturnCode_t result = writer->write(sample, fdds::HANDLE_NIL);
    if (result == ReturnCode_t::RETCODE_OK) return true;
    // A timeout means the keep-all history stayed full for max_blocking_time: try again. Any other
    // failure would fail again: give up at once.
    if (result != ReturnCode_t::RETCODE_TIMEOUT) {
      spdlog::error("write on topic {} failed with DDS return code {}",
                    writer->get_topic()->get_name(),
                    result());
      return false;
    }
    if (!keep_trying()) return false;
  }
}

}  // namespace reloc::dds::internal
