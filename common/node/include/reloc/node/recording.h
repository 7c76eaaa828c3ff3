#pragma once
// A recording of one run of the pipeline (tools/recorder writes it, tools/player plays it back):
// a sample file (sample_file.h: "RELOCSF1", then records {u32 tag, u32 size, bytes}) whose
// records are, in this order:
//   kTagFormat    "reloc-recording 3" (UTF-8; 2: local maps may be deltas, LocalMap.idl; 3: every
//                 header names its robot, run_info lists the robots)
//   kTagScenario  the scenario's text (the textproto the stages ran with; UTF-8)
//   then every sample as it arrived, serialized as on the wire (encapsulation + CDR) of its IDL
//   type (idl/*.idl): kTagRunInfo, kTagGlobalMapPart (the global map's parts; recorders before
//   the map came in parts wrote it whole, kTagGlobalMap), kTagOdometry, kTagScan,
//   kTagGroundTruth, kTagFeatures, kTagLocalMap, kTagEstimate.
// docs/recording.md has the schema and how to read a recording without this code.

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
#include "reloc/common/types.h"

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

// Reads a recording up to its end or its first damage (Recording::damage). Throws ConfigError
// when the file cannot be opened, is not a sample file, or is not a recording (no format record).
Recording ReadRecording(const std::string& path);

}  // namespace reloc::dds
