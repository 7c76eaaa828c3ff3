#include "reloc/node/qos.h"

#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "reloc/node/event_watchdog.h"

namespace reloc::dds {
namespace {

namespace fdds = eprosima::fastdds::dds;

template <class Qos>
void ApplyPreset(QosPreset preset, int per_instance, int instances, Qos& qos) {
  qos.reliability().kind = fdds::RELIABLE_RELIABILITY_QOS;
  qos.durability().kind = fdds::TRANSIENT_LOCAL_DURABILITY_QOS;
  // No data-sharing delivery (Fast DDS turns it on by itself for bounded types): its segments
  // outlive a killed process and `fastdds shm clean` does not reclaim them. The shared-memory
  // transport still carries the data between processes of one host.
  qos.data_sharing().off();
  if (preset == QosPreset::kStream) {
    qos.history().kind = fdds::KEEP_ALL_HISTORY_QOS;
    qos.history().depth = kStreamHistoryDepth;
    // Fast DDS wants max_samples >= max_instances * max_samples_per_instance. Unkeyed streams
    // are bounded by max_samples alone: endpoints.cpp sets it per endpoint.
    qos.resource_limits().max_samples_per_instance = per_instance;
    qos.resource_limits().max_instances = instances;
    qos.resource_limits().max_samples = per_instance * instances;
  } else {
    qos.history().kind = fdds::KEEP_LAST_HISTORY_QOS;
    qos.history().depth = kLatchedHistoryDepth;
    // The global map's parts are instances of one keyed topic: a late joiner gets all of them.
    qos.resource_limits().max_samples_per_instance = kLatchedHistoryDepth;
    qos.resource_limits().max_instances = kLatchedInstances;
    qos.resource_limits().max_samples = kLatchedHistoryDepth * kLatchedInstances;
  }
}

eprosima::fastrtps::Duration_t HeartbeatPeriod() {
  double ms = 100.0;
  if (const char* env = std::getenv("RELOC_DDS_HEARTBEAT_MS")) {
    char* end = nullptr;
    const double value = std::strtod(env, &end);
    if (end != env && *end == '\0' && value >= 1.0 && value <= 60000.0) ms = value;
  }
  const auto ns = static_cast<std::int64_t>(ms * 1e6);
  return eprosima::fastrtps::Duration_t(static_cast<std::int32_t>(ns / 1000000000),
                                        static_cast<std::uint32_t>(ns % 1000000000));
}

// Every sample is written in the calling thread (synchronous), fragmented there when large (a
// global map's part): no hand-over to the middleware's sending thread, which cost a thread
// wake-up per sample (docs/operations.md, "The hop and its floor"), and one order for all the
// topics a process writes (a local map cannot overtake the global map written before it).
// RELOC_DDS_PUBLISH_MODE=async restores the sending thread, for side-by-side measurements.
fdds::PublishModeQosPolicyKind PublishMode() {
  const char* env = std::getenv("RELOC_DDS_PUBLISH_MODE");
  if (env != nullptr && std::string(env) == "async") return fdds::ASYNCHRONOUS_PUBLISH_MODE;
  return fdds::SYNCHRONOUS_PUBLISH_MODE;
}

}  // namespace

fdds::DataWriterQos MakeWriterQos(QosPreset preset, const fdds::DataWriterQos& base) {
  fdds::DataWriterQos qos = base;
  ApplyPreset(preset, kStreamHistoryDepth, 64, qos);
  // A 100 ms heartbeat instead of Fast DDS's 3 s: a lost sample or fragment is repaired within
  // a few heartbeats (docs/operations.md, "Timing"). RELOC_DDS_HEARTBEAT_MS overrides it, for
  // tuning experiments (scripts/bench-pipeline --net).
  qos.reliable_writer_qos().times.heartbeatPeriod = HeartbeatPeriod();
  qos.publish_mode().kind = PublishMode();
  // A stream writer idle for this long is reported by the event thread: the watchdog's sign of
  // life (event_watchdog.h). Readers request no deadline (infinite), so every match still holds.
  // Not on latched (keyed) writers: a deadline there is timed per instance.
  if (preset == QosPreset::kStream) {
    qos.deadline().period =
        eprosima::fastrtps::Duration_t(std::chrono::duration<double>(kWriterPulsePeriod).count());
  }
  // How long one write may block on a full history before WriteBlocking checks for shutdown.
  qos.reliability().max_blocking_time = eprosima::fastrtps::Duration_t(0, 200000000);
  return qos;
}

fdds::DataReaderQos MakeReaderQos(QosPreset preset, const fdds::DataReaderQos& base) {
  fdds::DataReaderQos qos = base;
  ApplyPreset(preset, kStreamReaderPerInstance, kStreamReaderInstances, qos);
  return qos;
}

}  // namespace reloc::dds
