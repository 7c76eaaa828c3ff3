#include "reloc/node/recording.h"

#include <algorithm>
#include <cstring>
#include <fstream>
#include <optional>

#include "reloc/common/config_error.h"
#include "reloc/node/convert.h"
#include "reloc/node/idl_schema.h"
#include "reloc/node/map_parts.h"
#include "reloc/node/sample_file.h"
#include "reloc/node/topics.h"

namespace reloc::dds {
namespace {

constexpr RecordedTopic kTopics[] = {
    {kTagRunInfo, topics::kRunInfo, "reloc::msg::RunInfo", "RunInfo.idl"},
    {kTagGlobalMap, topics::kGlobalMap, "reloc::msg::GlobalMap", "GlobalMap.idl"},
    {kTagOdometry, topics::kOdometry, "reloc::msg::Odometry", "Odometry.idl"},
    {kTagScan, topics::kScan, "reloc::msg::Scan", "Scan.idl"},
    {kTagGroundTruth, topics::kGroundTruth, "reloc::msg::GroundTruth", "GroundTruth.idl"},
    {kTagFeatures, topics::kFeatures, "reloc::msg::Features", "Features.idl"},
    {kTagLocalMap, topics::kLocalMap, "reloc::msg::LocalMap", "LocalMap.idl"},
    {kTagEstimate, topics::kEstimate, "reloc::msg::Estimate", "Estimate.idl"},
    {kTagGlobalMapPart, topics::kGlobalMap, "reloc::msg::GlobalMapPart", "GlobalMap.idl"},
};

constexpr const char* kFormatMetadata = "reloc-recording";
constexpr const char* kScenarioAttachment = "scenario.textproto";

template <class PubSubType>
bool Decode(const SampleRecord& record, typename PubSubType::type* sample, Recording* out) {
  if (SampleFileReader::Decode<PubSubType>(record, sample)) return true;
  ++out->undecodable;
  return false;
}

// Puts one sample (a record of either format, by its tag) into the recording.
void Add(const SampleRecord& record, MapAssembler& parts, Recording* out) {
  switch (record.tag) {
    case kTagRunInfo: {
      msg::RunInfo info;
      if (Decode<msg::RunInfoPubSubType>(record, &info, out)) out->run_info = info;
      break;
    }
    case kTagGlobalMap: {
      msg::GlobalMap map;
      if (Decode<msg::GlobalMapPubSubType>(record, &map, out)) out->global_map = FromIdl(map);
      break;
    }
    case kTagGlobalMapPart: {
      msg::GlobalMapPart part;
      if (!Decode<msg::GlobalMapPartPubSubType>(record, &part, out)) break;
      if (!parts.Add(part).empty()) {
        ++out->refused_map_parts;
      } else if (auto map = parts.TakeWhole(part.header().run_id())) {
        out->global_map = std::move(*map);
      }
      break;
    }
    case kTagOdometry: {
      msg::Odometry s;
      if (Decode<msg::OdometryPubSubType>(record, &s, out)) {
        out->robots[s.header().robot()][s.header().seq()].odometry = s;
      }
      break;
    }
    case kTagScan: {
      msg::Scan s;
      if (Decode<msg::ScanPubSubType>(record, &s, out))
        out->robots[s.header().robot()][s.header().seq()].scan = s;
      break;
    }
    case kTagGroundTruth: {
      msg::GroundTruth s;
      if (Decode<msg::GroundTruthPubSubType>(record, &s, out)) {
        out->robots[s.header().robot()][s.header().seq()].truth = s;
      }
      break;
    }
    case kTagFeatures: {
      msg::Features s;
      if (Decode<msg::FeaturesPubSubType>(record, &s, out)) {
        out->robots[s.header().robot()][s.header().seq()].features = s;
      }
      break;
    }
    case kTagLocalMap: {
      msg::LocalMap s;
      if (Decode<msg::LocalMapPubSubType>(record, &s, out)) {
        out->robots[s.header().robot()][s.header().seq()].local_map = s;
      }
      break;
    }
    case kTagEstimate: {
      msg::Estimate s;
      if (Decode<msg::EstimatePubSubType>(record, &s, out)) {
        out->robots[s.header().robot()][s.header().seq()].estimates[s.scheme()] = s;
      }
      break;
    }
    default:
      ++out->unknown_tags;
  }
}

// The format line of a recording: refused, naming it, when it is another format's.
void CheckFormat(const std::string& path, bool is_format, const std::string& text) {
  if (is_format && text.rfind("reloc-recording ", 0) == 0 && text != kRecordingFormat) {
    throw ConfigError(path + ": a recording in format \"" + text + "\"; this player reads \"" +
                      kRecordingFormat + "\" (the topics' types have changed since)");
  }
  if (!is_format || text != kRecordingFormat) {
    throw ConfigError(path + ": not a recording (its first record is not \"" + kRecordingFormat +
                      "\")");
  }
}

// Damage before the format record leaves nothing that says this is a recording.
void CheckFormatSeen(const std::string& path, bool seen, const std::string& error) {
  if (seen) return;
  throw ConfigError(path +
                    (error.empty() ? ": an empty recording" : ": not a recording: " + error));
}

Recording ReadSampleFile(const std::string& path) {
  SampleFileReader reader(path);
  if (!reader.ok()) throw ConfigError(reader.error());
  Recording out;
  SampleRecord record;
  MapAssembler parts;
  bool format_seen = false;
  while (reader.Next(&record)) {
    ++out.records;
    if (!format_seen) {
      CheckFormat(
          path, record.tag == kTagFormat, std::string(record.bytes.begin(), record.bytes.end()));
      format_seen = true;
    } else if (record.tag == kTagScenario) {
      out.scenario_text.assign(record.bytes.begin(), record.bytes.end());
    } else {
      Add(record, parts, &out);
    }
  }
  CheckFormatSeen(path, format_seen, reader.error());
  out.damage = reader.error();
  return out;
}

Recording ReadMcap(const std::string& path) {
  mcap::Reader reader(path);
  if (!reader.ok()) throw ConfigError(reader.error());
  Recording out;
  MapAssembler parts;
  bool format_seen = false;
  mcap::Reader::Item item;
  SampleRecord record;
  while (reader.Next(&item)) {
    ++out.records;
    if (!format_seen) {
      const bool metadata =
          item.kind == mcap::Reader::Item::Kind::kMetadata && item.metadata.name == kFormatMetadata;
      const auto format = item.metadata.values.find("format");
      const bool is_format = metadata && format != item.metadata.values.end();
      CheckFormat(path, is_format, is_format ? format->second : "");
      format_seen = true;
      continue;
    }
    if (item.kind == mcap::Reader::Item::Kind::kAttachment) {
      if (item.attachment.name == kScenarioAttachment) out.scenario_text = item.attachment.data;
      continue;
    }
    if (item.kind != mcap::Reader::Item::Kind::kMessage) continue;
    // The tag of the channel's topic and schema; 0 (unknown) for channels of other topics. The
    // visualization channels (not CDR) are for viewers, not samples of the run.
    const auto& channel = reader.channels().at(item.message.channel_id);
    if (channel.message_encoding != "cdr") continue;
    const auto schema = reader.schemas().find(channel.schema_id);
    record.tag = 0;
    for (const auto& t : kTopics) {
      if (channel.topic == t.topic && schema != reader.schemas().end() &&
          schema->second.name == t.type) {
        record.tag = t.tag;
      }
    }
    record.offset = item.offset;
    record.bytes = std::move(item.message.data);
    Add(record, parts, &out);
  }
  CheckFormatSeen(path, format_seen, reader.error());
  if (!reader.complete()) out.damage = reader.error();
  return out;
}

// The header stamp of a sample record, decoded as its tag's type; nothing when it is not one.
template <class PubSubType>
std::optional<std::int64_t> StampAs(const SampleRecord& record) {
  typename PubSubType::type sample;
  if (!SampleFileReader::Decode<PubSubType>(record, &sample)) return std::nullopt;
  return sample.header().stamp_ns();
}

std::optional<std::int64_t> StampOf(const SampleRecord& r) {
  switch (r.tag) {
    case kTagRunInfo:
      return StampAs<msg::RunInfoPubSubType>(r);
    case kTagGlobalMap:
      return StampAs<msg::GlobalMapPubSubType>(r);
    case kTagOdometry:
      return StampAs<msg::OdometryPubSubType>(r);
    case kTagScan:
      return StampAs<msg::ScanPubSubType>(r);
    case kTagGroundTruth:
      return StampAs<msg::GroundTruthPubSubType>(r);
    case kTagFeatures:
      return StampAs<msg::FeaturesPubSubType>(r);
    case kTagLocalMap:
      return StampAs<msg::LocalMapPubSubType>(r);
    case kTagEstimate:
      return StampAs<msg::EstimatePubSubType>(r);
    case kTagGlobalMapPart:
      return StampAs<msg::GlobalMapPartPubSubType>(r);
    default:
      return std::nullopt;
  }
}

}  // namespace

ConversionReport ConvertToMcap(const std::string& in,
                               const std::string& out,
                               const mcap::WriterOptions& options) {
  SampleFileReader reader(in);
  if (!reader.ok()) throw ConfigError(reader.error());
  SampleRecord format, scenario;
  const bool has_format = reader.Next(&format);
  CheckFormatSeen(in, has_format, reader.error());
  CheckFormat(in, format.tag == kTagFormat, std::string(format.bytes.begin(), format.bytes.end()));
  std::vector<SampleRecord> first;  // a record in the scenario's place is a sample
  std::string scenario_text;
  if (reader.Next(&scenario)) {
    if (scenario.tag == kTagScenario) {
      scenario_text.assign(scenario.bytes.begin(), scenario.bytes.end());
    } else {
      first.push_back(std::move(scenario));
    }
  }
  RecordingWriter writer(out, scenario_text, options);
  if (!writer.ok()) throw ConfigError(writer.error());
  ConversionReport report;
  auto convert = [&](const SampleRecord& r) {
    if (!RecordedTopicOf(static_cast<RecordingTag>(r.tag))) {
      ++report.unknown_tags;
      return;
    }
    const auto stamp = StampOf(r);
    if (!stamp) {
      ++report.undecodable;
      return;
    }
    if (!writer.WriteSerialized(
            static_cast<RecordingTag>(r.tag), r.bytes.data(), r.bytes.size(), *stamp)) {
      throw ConfigError(writer.error());
    }
    ++report.samples;
  };
  for (const auto& r : first) convert(r);
  SampleRecord record;
  while (reader.Next(&record)) convert(record);
  report.damage = reader.error();
  if (!writer.Close()) throw ConfigError(writer.error());
  return report;
}

const RecordedTopic* RecordedTopicOf(RecordingTag tag) {
  for (const auto& t : kTopics) {
    if (t.tag == tag) return &t;
  }
  return nullptr;
}

Recording ReadRecording(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(path + ": cannot open");
  char magic[sizeof(mcap::kMagic)] = {};
  in.read(magic, sizeof(magic));
  if (in && std::memcmp(magic, mcap::kMagic, sizeof(magic)) == 0) return ReadMcap(path);
  return ReadSampleFile(path);
}

RecordingWriter::RecordingWriter(const std::string& path,
                                 const std::string& scenario_text,
                                 const mcap::WriterOptions& options)
    : writer_(path, options) {
  writer_.WriteMetadata({kFormatMetadata, {{"format", kRecordingFormat}}});
  writer_.WriteAttachment({0, 0, kScenarioAttachment, "text/plain", scenario_text});
}

bool RecordingWriter::WriteSerialized(RecordingTag tag,
                                      const unsigned char* data,
                                      std::size_t size,
                                      std::int64_t stamp_ns) {
  auto channel = channels_.find(tag);
  if (channel == channels_.end()) {
    const RecordedTopic* topic = RecordedTopicOf(tag);
    if (!topic) return false;
    const auto schema = writer_.AddSchema(topic->type, "omgidl", IdlSchema(topic->idl_file));
    channel = channels_.emplace(tag, writer_.AddChannel(schema, topic->topic, "cdr")).first;
  }
  const auto time = static_cast<std::uint64_t>(std::max<std::int64_t>(stamp_ns, 0));
  return writer_.WriteMessage(channel->second, ++sequence_[tag], time, time, data, size);
}

bool RecordingWriter::WriteViz(const viz::VizMessage& message) {
  auto channel = viz_channels_.find(message.topic);
  if (channel == viz_channels_.end()) {
    const auto schema = writer_.AddSchema(
        message.schema->full_name(), "protobuf", viz::DescriptorSet(message.schema));
    channel =
        viz_channels_.emplace(message.topic, writer_.AddChannel(schema, message.topic, "protobuf"))
            .first;
  }
  const auto time = static_cast<std::uint64_t>(std::max<std::int64_t>(message.stamp_ns, 0));
  return writer_.WriteMessage(channel->second,
                              ++viz_sequence_[channel->second],
                              time,
                              time,
                              reinterpret_cast<const unsigned char*>(message.bytes.data()),
                              message.bytes.size());
}

}  // namespace reloc::dds
