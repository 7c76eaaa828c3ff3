#include "reloc/node/recording.h"

#include "reloc/common/config_error.h"
#include "reloc/node/convert.h"
#include "reloc/node/map_parts.h"
#include "reloc/node/sample_file.h"

namespace reloc::dds {
namespace {

template <class PubSubType>
bool Decode(const SampleRecord& record, typename PubSubType::type* sample, Recording* out) {
  if (SampleFileReader::Decode<PubSubType>(record, sample)) return true;
  ++out->undecodable;
  return false;
}

}  // namespace

Recording ReadRecording(const std::string& path) {
  SampleFileReader reader(path);
  if (!reader.ok()) throw ConfigError(reader.error());
  Recording out;
  SampleRecord record;
  MapAssembler parts;
  bool format_seen = false;
  while (reader.Next(&record)) {
    ++out.records;
    const std::string text(record.bytes.begin(), record.bytes.end());
    if (!format_seen) {
      if (record.tag == kTagFormat && text.rfind("reloc-recording ", 0) == 0 &&
          text != kRecordingFormat) {
        throw ConfigError(path + ": a recording in format \"" + text + "\"; this player reads \"" +
                          kRecordingFormat + "\" (the topics' types have changed since)");
      }
      if (record.tag != kTagFormat || text != kRecordingFormat) {
        throw ConfigError(path + ": not a recording (its first record is not \"" +
                          kRecordingFormat + "\")");
      }
      format_seen = true;
      continue;
    }
    switch (record.tag) {
      case kTagScenario:
        out.scenario_text = text;
        break;
      case kTagRunInfo: {
        msg::RunInfo info;
        if (Decode<msg::RunInfoPubSubType>(record, &info, &out)) out.run_info = info;
        break;
      }
      case kTagGlobalMap: {
        msg::GlobalMap map;
        if (Decode<msg::GlobalMapPubSubType>(record, &map, &out)) out.global_map = FromIdl(map);
        break;
      }
      case kTagGlobalMapPart: {
        msg::GlobalMapPart part;
        if (!Decode<msg::GlobalMapPartPubSubType>(record, &part, &out)) break;
        if (!parts.Add(part).empty()) {
          ++out.refused_map_parts;
        } else if (auto map = parts.TakeWhole(part.header().run_id())) {
          out.global_map = std::move(*map);
        }
        break;
      }
      case kTagOdometry: {
        msg::Odometry s;
        if (Decode<msg::OdometryPubSubType>(record, &s, &out)) {
          out.robots[s.header().robot()][s.header().seq()].odometry = s;
        }
        break;
      }
      case kTagScan: {
        msg::Scan s;
        if (Decode<msg::ScanPubSubType>(record, &s, &out))
          out.robots[s.header().robot()][s.header().seq()].scan = s;
        break;
      }
      case kTagGroundTruth: {
        msg::GroundTruth s;
        if (Decode<msg::GroundTruthPubSubType>(record, &s, &out)) {
          out.robots[s.header().robot()][s.header().seq()].truth = s;
        }
        break;
      }
      case kTagFeatures: {
        msg::Features s;
        if (Decode<msg::FeaturesPubSubType>(record, &s, &out)) {
          out.robots[s.header().robot()][s.header().seq()].features = s;
        }
        break;
      }
      case kTagLocalMap: {
        msg::LocalMap s;
        if (Decode<msg::LocalMapPubSubType>(record, &s, &out)) {
          out.robots[s.header().robot()][s.header().seq()].local_map = s;
        }
        break;
      }
      case kTagEstimate: {
        msg::Estimate s;
        if (Decode<msg::EstimatePubSubType>(record, &s, &out)) {
          out.robots[s.header().robot()][s.header().seq()].estimates[s.scheme()] = s;
        }
        break;
      }
      default:
        ++out.unknown_tags;
    }
  }
  if (!format_seen) {
    // Damage before the format record leaves nothing that says this is a recording.
    throw ConfigError(path + (reader.error().empty() ? ": an empty recording"
                                                     : ": not a recording: " + reader.error()));
  }
  out.damage = reader.error();
  return out;
}

}  // namespace reloc::dds
