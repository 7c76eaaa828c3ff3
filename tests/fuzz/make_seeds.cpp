// fuzz-seeds DIR: writes seed inputs for the binary fuzz corpora from real samples of every topic
// type: DIR/topics/* (the type's index byte of topics_fuzz.cpp, then the serialized payload) and
// DIR/recording/* (small recordings as tools/recorder writes them). Run it when a topic type
// changes and copy what it writes into tests/fuzz/corpus/.
#include <fastdds/rtps/common/SerializedPayload.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "AckPubSubTypes.h"
#include "KeyframeRequestPubSubTypes.h"
#include "MemberPubSubTypes.h"
#include "reloc/node/convert.h"
#include "reloc/node/map_parts.h"
#include "reloc/node/recording.h"
#include "reloc/node/sample_file.h"

namespace {

namespace msg = reloc::msg;
namespace fs = std::filesystem;

msg::Header Header(std::uint64_t seq) {
  msg::Header h;
  h.run_id(0x1234abcd);
  h.robot(seq == 0 ? 0 : 1);
  h.seq(seq);
  h.stamp_ns(static_cast<std::int64_t>(seq) * 250000000);
  return h;
}

template <class PubSubType>
void WriteTopicSeed(const fs::path& dir,
                    const std::string& name,
                    unsigned char which,
                    const typename PubSubType::type& sample) {
  eprosima::fastrtps::rtps::SerializedPayload_t payload;
  reloc::dds::SerializeSample<PubSubType>(sample, &payload);
  std::ofstream out(dir / name, std::ios::binary);
  out.put(static_cast<char>(which));
  out.write(reinterpret_cast<const char*>(payload.data), payload.length);
}

struct Samples {
  msg::RunInfo run_info;
  msg::Odometry odometry;
  msg::Scan scan;
  msg::GroundTruth truth;
  msg::GlobalMap global_map;
  msg::Features features;
  msg::LocalMap local_map;
  msg::Estimate estimate;
  msg::Ack ack;
};

Samples MakeSamples() {
  Samples s;
  s.run_info.header(Header(0));
  s.run_info.scenario_name("default");
  s.run_info.seed(1);
  s.run_info.change_ratio(0.4);
  s.run_info.viewpoint_count(3);
  msg::RobotRun robot;
  robot.robot(1);
  robot.viewpoint_count(3);
  s.run_info.robots().assign(1, robot);
  s.run_info.mode("lockstep");
  s.odometry.header(Header(1));
  s.odometry.dx_m(0.5);
  s.odometry.dtheta_rad(0.01);
  s.odometry.sigma_forward_m(0.05);
  s.odometry.sigma_lateral_m(0.05);
  s.odometry.sigma_theta_rad(0.01);
  s.scan.header(Header(1));
  s.scan.max_range_m(10.0);
  s.truth.header(Header(1));
  for (int i = 0; i < 3; ++i) {
    msg::RangeBearing r;
    r.range_m(2.0 + i);
    r.bearing_rad(-0.5 + 0.5 * i);
    s.scan.returns().push_back(r);
    msg::TrueReturn t;
    t.landmark_id(i);
    t.map_index(i);
    t.object_id(-1);
    s.truth.returns().push_back(t);
    msg::Point2 p;
    p.x_m(3.0 * i);
    p.y_m(1.0 - i);
    s.global_map.landmarks().push_back(p);
    msg::LocalFeature f;
    f.id(static_cast<std::uint32_t>(i));
    f.x_m(2.0 * i);
    f.y_m(0.5 * i);
    f.first_seq(1);
    s.local_map.features().push_back(f);
    s.local_map.observed_ids().push_back(static_cast<std::uint32_t>(i));
    s.features.scan_indices().push_back(static_cast<std::uint32_t>(i));
  }
  s.global_map.header(Header(0));
  s.global_map.mapped_area().max_x_m(100.0);
  s.global_map.mapped_area().max_y_m(100.0);
  s.features.header(Header(1));
  s.features.max_range_m(10.0);
  s.features.returns(s.scan.returns());
  s.local_map.header(Header(1));
  s.local_map.map_id(7);
  s.estimate.scheme("hybrid");
  s.estimate.header(Header(1));
  s.estimate.state(msg::RelocationState::CANDIDATE);
  s.estimate.valid(true);
  s.estimate.best_inliers(3);
  s.estimate.best_scorings(4);
  s.estimate.group_sizes({5, 3});
  s.estimate.group_draws({2, 1});
  s.ack.consumer("landmark-detector");
  s.ack.header(Header(1));
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s DIR\n", argv[0]);
    return 2;
  }
  const fs::path root(argv[1]);
  const auto topics = root / "topics";
  const auto recordings = root / "recording";
  fs::create_directories(topics);
  fs::create_directories(recordings);
  const Samples s = MakeSamples();
  // The index byte of each type is topics_fuzz.cpp's.
  WriteTopicSeed<msg::RunInfoPubSubType>(topics, "run_info", 0, s.run_info);
  WriteTopicSeed<msg::OdometryPubSubType>(topics, "odometry", 1, s.odometry);
  WriteTopicSeed<msg::ScanPubSubType>(topics, "scan", 2, s.scan);
  WriteTopicSeed<msg::GroundTruthPubSubType>(topics, "ground_truth", 3, s.truth);
  WriteTopicSeed<msg::GlobalMapPubSubType>(topics, "global_map", 4, s.global_map);
  WriteTopicSeed<msg::FeaturesPubSubType>(topics, "features", 5, s.features);
  WriteTopicSeed<msg::LocalMapPubSubType>(topics, "local_map", 6, s.local_map);
  msg::LocalMap delta = s.local_map;  // what changed since viewpoint 1
  delta.header(Header(2));
  delta.delta(true);
  delta.base_seq(1);
  delta.removed_ids({0, 2});
  delta.feature_count(static_cast<std::uint32_t>(s.local_map.features().size()) - 2);
  WriteTopicSeed<msg::LocalMapPubSubType>(topics, "local_map_delta", 6, delta);
  WriteTopicSeed<msg::EstimatePubSubType>(topics, "estimate", 7, s.estimate);
  WriteTopicSeed<msg::AckPubSubType>(topics, "ack", 8, s.ack);
  msg::Member member;
  member.instance("hybrid-2");
  member.role("hybrid");
  member.incarnation(0x5eed);
  member.beat(12);
  member.run_id(0x1234abcd);
  member.robots({1, 4, 9});
  WriteTopicSeed<msg::MemberPubSubType>(topics, "member", 10, member);
  msg::KeyframeRequest request;
  request.header().run_id(0x1234abcd);
  request.header().robot(2);
  request.header().seq(57);
  request.header().stamp_ns(28500000000);
  request.map_id(0x5eed);
  request.consumer("hybrid");
  WriteTopicSeed<msg::KeyframeRequestPubSubType>(topics, "keyframe_request", 11, request);
  const auto parts = reloc::dds::SplitMap(reloc::FromIdl(s.global_map));
  WriteTopicSeed<msg::GlobalMapPartPubSubType>(topics, "global_map_part", 9, parts.front());

  namespace dds = reloc::dds;
  // One viewpoint's samples of every stream (and a map part), into either recording format.
  auto write_viewpoint = [&](auto& out) {
    out.template Write<msg::GlobalMapPartPubSubType>(dds::kTagGlobalMapPart, parts.front());
    out.template Write<msg::OdometryPubSubType>(dds::kTagOdometry, s.odometry);
    out.template Write<msg::ScanPubSubType>(dds::kTagScan, s.scan);
    out.template Write<msg::GroundTruthPubSubType>(dds::kTagGroundTruth, s.truth);
    out.template Write<msg::FeaturesPubSubType>(dds::kTagFeatures, s.features);
    out.template Write<msg::LocalMapPubSubType>(dds::kTagLocalMap, s.local_map);
    out.template Write<msg::EstimatePubSubType>(dds::kTagEstimate, s.estimate);
  };
  {
    dds::SampleFileWriter out((recordings / "one-viewpoint.relocrec").string(), false);
    const std::string format = dds::kRecordingFormat;
    const std::string scenario = "name: \"seed\" seed: 1\n";
    out.WriteRecord(dds::kTagFormat,
                    reinterpret_cast<const unsigned char*>(format.data()),
                    static_cast<std::uint32_t>(format.size()));
    out.WriteRecord(dds::kTagScenario,
                    reinterpret_cast<const unsigned char*>(scenario.data()),
                    static_cast<std::uint32_t>(scenario.size()));
    out.Write<msg::RunInfoPubSubType>(dds::kTagRunInfo, s.run_info);
    out.Write<msg::GlobalMapPubSubType>(dds::kTagGlobalMap, s.global_map);  // format 1's
    write_viewpoint(out);
    if (!out.Flush()) return 1;
  }
  // The recorder's format today: MCAP, uncompressed (what a mutation can reach into) and zstd.
  for (const auto compression :
       {reloc::mcap::Compression::kNone, reloc::mcap::Compression::kZstd}) {
    reloc::mcap::WriterOptions options;
    options.compression = compression;
    options.chunk_bytes = 2048;
    const char* name = compression == reloc::mcap::Compression::kNone ? "one-viewpoint.mcap"
                                                                      : "one-viewpoint-zstd.mcap";
    dds::RecordingWriter out((recordings / name).string(), "name: \"seed\" seed: 1\n", options);
    out.Write<msg::RunInfoPubSubType>(dds::kTagRunInfo, s.run_info);
    write_viewpoint(out);
    if (!out.Close()) return 1;
  }
  {
    dds::SampleFileWriter out((recordings / "format-only.relocrec").string(), false);
    const std::string format = dds::kRecordingFormat;
    out.WriteRecord(dds::kTagFormat,
                    reinterpret_cast<const unsigned char*>(format.data()),
                    static_cast<std::uint32_t>(format.size()));
    if (!out.Flush()) return 1;
  }
  std::printf("seeds written under %s\n", root.c_str());
  return 0;
}
