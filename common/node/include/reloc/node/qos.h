#pragma once
// Named QoS presets. Both sides of a topic use the same preset; readers default to best-effort
// and volatile in Fast DDS, so every field that matters is set explicitly.
//
// kStream: reliable, keep-all, transient-local; the writer's history is bounded. No sample is lost
//   between matched endpoints, and a reader that matches a moment after a write (lockstep
//   start-up) still receives it. A writer whose history is full blocks until the oldest sample is
//   acknowledged; a reader holds a bounded number of samples too (kStreamReaderLimit).
// kLatched: reliable, transient-local, keep-last of a few per instance (kLatchedHistoryDepth): the
//   last value of state (the global map's parts, run info) for late joiners.
// Both are written in the calling thread (synchronous publish mode; RELOC_DDS_PUBLISH_MODE=async
// for the middleware's sending thread instead).

#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>
#include <fastdds/dds/subscriber/qos/DataReaderQos.hpp>

namespace reloc::dds {

enum class QosPreset { kStream, kLatched };

eprosima::fastdds::dds::DataWriterQos MakeWriterQos(
    QosPreset preset, const eprosima::fastdds::dds::DataWriterQos& base);
eprosima::fastdds::dds::DataReaderQos MakeReaderQos(
    QosPreset preset, const eprosima::fastdds::dds::DataReaderQos& base);

// History bound of the stream preset (samples per instance).
inline constexpr int kStreamHistoryDepth = 64;
// Samples an unkeyed stream's writer keeps (the default of Writer's stream_history): what a
// reader that matches late still receives (transient-local), and what a restarted one replays.
// It covers a monitor that matches a free-mode source some hundred viewpoints late.
inline constexpr int kStreamWriterHistory = 256;
// Local maps a writer keeps (SEIF, the player). Each is the whole map, and Fast DDS keeps a buffer
// per history slot as large as the largest sample it held, so this bounds the writer's memory. A
// relocator needs the maps since its last acknowledged viewpoint (one or two in lockstep), and a
// restarted one re-converges from the newest. In free mode a full history makes the writer wait
// for the slowest relocator (nothing is dropped), and a relocator whose reader matched before
// SEIF's writer did receives only the maps this history still holds: 32 covers a 200 ms lag at
// 160 viewpoints a second (tests/integration/test_throughput.py).
inline constexpr int kLocalMapWriterHistory = 32;
// Samples a stream reader holds until the node takes them: what a peer can make a stage hold, so
// that a flood cannot exhaust its memory (tests/integration/test_flood.py). An unkeyed stream's
// reader holds kStreamReaderLimit; a keyed one (ack, estimate) kStreamReaderPerInstance for each
// of at most kStreamReaderInstances keys (consumers, schemes). A full keep-all reader refuses
// further samples and reliable writers wait (backpressure, nothing is lost); legitimate traffic
// stays below in lockstep, and nodes take what arrived at every wake-up.
inline constexpr int kStreamReaderLimit = 4096;
inline constexpr int kStreamReaderPerInstance = 1024;
inline constexpr int kStreamReaderInstances = 16;
// Samples a latched topic keeps per instance. More than one: the newest value must not be lost
// while an older one is being acknowledged.
inline constexpr int kLatchedHistoryDepth = 4;
// Instances a latched topic holds: the parts of one global map (sample_limits.h kMaxMapParts;
// Fast DDS's default, 10, would hold a map of 10 parts).
inline constexpr int kLatchedInstances = 256;

}  // namespace reloc::dds
