#pragma once
// A recording of one run of the pipeline (tools/recorder writes it, tools/player plays it back).
//
// Written as MCAP (reloc/common/mcap.h; docs/recording.md): a Metadata record "reloc-recording"
// whose "format" is kRecordingFormat ("reloc-recording 3": local maps may be deltas,
// LocalMap.idl; every header names its robot, run_info lists the robots), the scenario the stages
// ran with as the attachment "scenario.textproto", then one channel per topic (the DDS topic's
// name; schema encoding "omgidl", the IDL text of idl/ with what it includes; message encoding
// "cdr"), each sample as the DDS wire carries it (encapsulation + CDR), its log and publish time
// the sample's header stamp (the simulated or recorded time of its viewpoint); and, for viewers,
// the visualization channels of reloc/viz/scene.h (encoding "protobuf", Foxglove's schemas),
// which the player does not read.
//
// Read from MCAP, and from the older sample files (sample_file.h: "RELOCSF1", then records
// {u32 tag, u32 size, bytes}: kTagFormat, kTagScenario, then every sample by its tag), which
// tools/recording-convert turns into MCAP.

#include <fastdds/rtps/common/SerializedPayload.h>

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "EstimatePubSubTypes.h"
#include "FeaturesPubSubTypes.h"
#include "GlobalMapPubSubTypes.h"
#include "GroundTruthPubSubTypes.h"
#include "LocalMapPubSubTypes.h"
#include "OdometryPubSubTypes.h"
#include "RunInfoPubSubTypes.h"
#include "ScanPubSubTypes.h"
#include "reloc/common/mcap.h"
#include "reloc/common/types.h"
#include "reloc/node/sample_file.h"
#include "reloc/viz/scene.h"

namespace reloc::dds {

enum RecordingTag : std::uint32_t {
  kTagRunInfo = 1,
  kTagGlobalMap = 2,
  kTagOdometry = 3,
  kTagScan = 4,
  kTagGroundTruth = 5,
  kTagFeatures = 6,
  kTagLocalMap = 7,
  kTagEstimate = 8,
  kTagGlobalMapPart = 9,
  kTagFormat = 100,
  kTagScenario = 101,
};
inline constexpr const char* kRecordingFormat = "reloc-recording 3";

// One viewpoint of one robot: its samples, by what was recorded of it.
struct RecordedViewpoint {
  std::optional<msg::Odometry> odometry;
  std::optional<msg::Scan> scan;
  std::optional<msg::GroundTruth> truth;
  std::optional<msg::Features> features;
  std::optional<msg::LocalMap> local_map;
  std::map<std::string, msg::Estimate> estimates;  // by scheme
};

struct Recording {
  std::string scenario_text;
  std::optional<msg::RunInfo> run_info;  // the last one recorded (finished, when it was)
  std::optional<GlobalMap> global_map;   // whole (from its parts), or none
  std::uint64_t refused_map_parts = 0;   // parts that contradict their map (MapAssembler)
  // Every robot's viewpoints (a fleet's recording holds several robots), by robot then seq.
  std::map<std::uint32_t, std::map<std::uint64_t, RecordedViewpoint>> robots;
  std::string damage;  // empty, or where and why reading stopped (names the offset)
  std::uint64_t records = 0;
  std::uint64_t undecodable = 0;  // whole records whose bytes are not their tag's type (skipped)
  std::uint64_t unknown_tags = 0;
};

// Reads a recording (MCAP, or an older sample file) up to its end or its first damage
// (Recording::damage). Throws ConfigError when the file cannot be opened, is neither format, or
// is not a recording (no format record first, or one of another format).
Recording ReadRecording(const std::string& path);

// Converts an older recording (a sample file) into MCAP, record by record in the file's order;
// the log time of a sample is its header stamp, as the recorder writes it. Throws ConfigError
// when `in` is not a recording of this format (ReadRecording's reasons) or `out` cannot be
// written.
struct ConversionReport {
  std::uint64_t samples = 0;       // written
  std::uint64_t undecodable = 0;   // records whose bytes are not their tag's type: left out
  std::uint64_t unknown_tags = 0;  // left out
  std::string damage;              // where reading `in` stopped early, or empty
};
ConversionReport ConvertToMcap(const std::string& in,
                               const std::string& out,
                               const mcap::WriterOptions& options);

// The topic and the IDL type of a sample tag (kTagRunInfo ... kTagGlobalMapPart); nullptr for
// another tag.
struct RecordedTopic {
  RecordingTag tag;
  const char* topic;
  const char* type;      // fully qualified, as the MCAP schema names it
  const char* idl_file;  // in idl/
};
const RecordedTopic* RecordedTopicOf(RecordingTag tag);

// Writes a recording as MCAP (the layout above). Every Write* is a sample of the run; what is
// written is on disk once its chunk is (mcap::WriterOptions::chunk_bytes, or CloseChunk()).
class RecordingWriter {
 public:
  RecordingWriter(const std::string& path,
                  const std::string& scenario_text,
                  const mcap::WriterOptions& options);
  bool ok() const { return writer_.ok(); }
  const std::string& error() const { return writer_.error(); }

  template <class PubSubType>
  bool Write(RecordingTag tag, const typename PubSubType::type& sample) {
    eprosima::fastrtps::rtps::SerializedPayload_t payload;
    if (!SerializeSample<PubSubType>(sample, &payload)) return false;
    return WriteSerialized(tag, payload.data, payload.length, sample.header().stamp_ns());
  }
  // The bytes as the wire carries them (encapsulation + CDR of the tag's type).
  bool WriteSerialized(RecordingTag tag,
                       const unsigned char* data,
                       std::size_t size,
                       std::int64_t stamp_ns);
  // A visualization message (reloc/viz/scene.h), on a channel of its own topic (schema and
  // message encoding "protobuf"); readers of the recording skip these channels.
  bool WriteViz(const viz::VizMessage& message);
  bool CloseChunk() { return writer_.CloseChunk(); }
  bool Close() { return writer_.Close(); }
  std::uint64_t samples() const { return writer_.messages(); }

 private:
  mcap::Writer writer_;
  std::map<RecordingTag, std::uint16_t> channels_;
  std::map<std::string, std::uint16_t> viz_channels_;  // by topic
  std::map<std::uint16_t, std::uint32_t> viz_sequence_;
  std::map<RecordingTag, std::uint32_t> sequence_;
};

}  // namespace reloc::dds
