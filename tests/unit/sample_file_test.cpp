#include "reloc/node/sample_file.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "GroundTruthPubSubTypes.h"
#include "reloc/common/config_error.h"
#include "reloc/node/convert.h"
#include "reloc/node/map_parts.h"
#include "reloc/node/recording.h"

namespace reloc::dds {
namespace {

std::string TempPath(const std::string& name) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("reloc-sample-file-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

msg::GroundTruth Truth(std::uint64_t seq, std::uint32_t robot = 1) {
  msg::GroundTruth t;
  t.header().seq(seq);
  t.header().robot(robot);
  t.header().run_id(0xabcdef);
  t.robot_in_world().x_m(1.5 * seq);
  t.robot_in_world().y_m(-2.0);
  t.robot_in_world().theta_rad(0.25);
  t.returns().resize(seq);  // records of different sizes
  return t;
}

std::vector<msg::GroundTruth> ReadAll(const std::string& path, std::string* error) {
  SampleFileReader reader(path);
  std::vector<msg::GroundTruth> out;
  SampleRecord record;
  while (reader.Next(&record)) {
    msg::GroundTruth t;
    EXPECT_EQ(record.tag, 7u);
    EXPECT_TRUE(SampleFileReader::Decode<msg::GroundTruthPubSubType>(record, &t));
    out.push_back(t);
  }
  *error = reader.error();
  return out;
}

TEST(SampleFile, SamplesComeBackAsTheyWereWritten) {
  const std::string path = TempPath("round-trip.bin");
  {
    SampleFileWriter writer(path, false);
    ASSERT_TRUE(writer.ok()) << writer.error();
    for (std::uint64_t seq = 1; seq <= 5; ++seq) {
      ASSERT_TRUE(writer.Write<msg::GroundTruthPubSubType>(7, Truth(seq)));
    }
    ASSERT_TRUE(writer.Flush());
  }
  std::string error;
  const auto read = ReadAll(path, &error);
  EXPECT_EQ(error, "");
  ASSERT_EQ(read.size(), 5u);
  for (std::uint64_t seq = 1; seq <= 5; ++seq) EXPECT_EQ(read[seq - 1], Truth(seq));
  std::filesystem::remove(path);
}

TEST(SampleFile, ACutShortFileIsReadUpToTheDamageWhichIsNamedByOffset) {
  const std::string path = TempPath("cut.bin");
  {
    SampleFileWriter writer(path, false);
    for (std::uint64_t seq = 1; seq <= 3; ++seq) {
      writer.Write<msg::GroundTruthPubSubType>(7, Truth(seq));
    }
  }
  SampleFileReader whole(path);
  SampleRecord record;
  std::uint64_t third = 0;
  for (int i = 0; i < 3 && whole.Next(&record); ++i) third = record.offset;
  const auto size = std::filesystem::file_size(path);
  std::filesystem::resize_file(path, size - 5);  // the third record loses its tail
  std::string error;
  const auto read = ReadAll(path, &error);
  EXPECT_EQ(read.size(), 2u);
  EXPECT_NE(error.find("record cut short at offset " + std::to_string(third)), std::string::npos)
      << error;

  // Appending cuts the damage off first: the file reads whole again, new record included.
  {
    SampleFileWriter writer(path, true);
    ASSERT_TRUE(writer.ok()) << writer.error();
    writer.Write<msg::GroundTruthPubSubType>(7, Truth(9));
  }
  const auto again = ReadAll(path, &error);
  EXPECT_EQ(error, "");
  ASSERT_EQ(again.size(), 3u);
  EXPECT_EQ(again[2], Truth(9));
  std::filesystem::remove(path);
}

TEST(SampleFile, GarbageIsRefusedWithAReasonNotRead) {
  const std::string path = TempPath("garbage.bin");
  std::ofstream(path) << "definitely not a sample file";
  SampleFileReader reader(path);
  EXPECT_FALSE(reader.ok());
  EXPECT_NE(reader.error().find("not a sample file"), std::string::npos);
  SampleRecord record;
  EXPECT_FALSE(reader.Next(&record));

  // A size field beyond any sample: damage at that record, not an allocation of gigabytes.
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out << "RELOCSF1";
    const unsigned char head[8] = {7, 0, 0, 0, 0xff, 0xff, 0xff, 0x7f};
    out.write(reinterpret_cast<const char*>(head), sizeof(head));
  }
  SampleFileReader huge(path);
  ASSERT_TRUE(huge.ok());
  EXPECT_FALSE(huge.Next(&record));
  EXPECT_NE(huge.error().find("implausible"), std::string::npos) << huge.error();
  EXPECT_NE(huge.error().find("offset 8"), std::string::npos) << huge.error();

  // Bytes that are a whole record but not a GroundTruth: Decode says so.
  SampleRecord junk;
  junk.bytes = {0, 1, 0, 0, 0xff, 0xff, 0xff, 0xff};
  msg::GroundTruth t;
  EXPECT_FALSE(SampleFileReader::Decode<msg::GroundTruthPubSubType>(junk, &t));
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace reloc::dds

namespace reloc::dds {
namespace {

// The format record every recording begins with.
void WriteFormat(SampleFileWriter& writer) {
  const std::string format = kRecordingFormat;
  writer.WriteRecord(kTagFormat,
                     reinterpret_cast<const unsigned char*>(format.data()),
                     static_cast<std::uint32_t>(format.size()));
}

TEST(Recording, IsReadUpToItsDamageAndRefusedWhenItIsNotOne) {
  const std::string path = TempPath("run.relocrec");
  {
    SampleFileWriter writer(path, false);
    WriteFormat(writer);
    const std::string scenario = "name: \"x\"\n";
    writer.WriteRecord(kTagScenario,
                       reinterpret_cast<const unsigned char*>(scenario.data()),
                       static_cast<std::uint32_t>(scenario.size()));
    for (std::uint64_t seq = 1; seq <= 3; ++seq) {
      writer.Write<msg::GroundTruthPubSubType>(kTagGroundTruth, Truth(seq));
      if (seq <= 2) writer.Write<msg::GroundTruthPubSubType>(kTagGroundTruth, Truth(seq, 4));
    }
    const unsigned char junk[3] = {1, 2, 3};
    writer.WriteRecord(kTagOdometry, junk, sizeof(junk));  // whole, but not an Odometry
    writer.WriteRecord(999, junk, sizeof(junk));           // a tag of a later format
  }
  Recording whole = ReadRecording(path);
  EXPECT_EQ(whole.scenario_text, "name: \"x\"\n");
  // Each robot's viewpoints apart (a fleet's recording).
  ASSERT_EQ(whole.robots.size(), 2u);
  EXPECT_EQ(whole.robots.at(1).size(), 3u);
  EXPECT_EQ(whole.robots.at(4).size(), 2u);
  EXPECT_DOUBLE_EQ(whole.robots.at(4).at(2).truth->robot_in_world().x_m(), 3.0);
  EXPECT_EQ(whole.undecodable, 1u);
  EXPECT_EQ(whole.unknown_tags, 1u);
  EXPECT_EQ(whole.damage, "");

  std::filesystem::resize_file(path, std::filesystem::file_size(path) - 30);
  const Recording cut = ReadRecording(path);
  EXPECT_EQ(cut.robots.at(1).size(), 2u);
  EXPECT_NE(cut.damage.find("at offset"), std::string::npos) << cut.damage;

  {
    SampleFileWriter writer(path, false);
    writer.Write<msg::GroundTruthPubSubType>(kTagGroundTruth, Truth(1));
  }
  EXPECT_THROW(ReadRecording(path), ConfigError);
  std::filesystem::remove(path);
}

// Found by tests/fuzz/recording_fuzz.cpp (kept as corpus/recording/damaged-before-format): a
// file whose first record is damaged was read as a recording of nothing.
TEST(Recording, DamageBeforeTheFormatRecordIsNotARecording) {
  const std::string path = TempPath("damaged.relocrec");
  {
    SampleFileWriter writer(path, false);
    WriteFormat(writer);
  }
  std::filesystem::resize_file(path, std::filesystem::file_size(path) - 1);
  try {
    ReadRecording(path);
    ADD_FAILURE() << "read as a recording";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("not a recording: "), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("offset 8"), std::string::npos) << e.what();
  }
  std::filesystem::remove(path);
}

TEST(Recording, TheMapIsAssembledFromItsPartsAndAWholeOneOfFormatOneIsRead) {
  GlobalMap map;
  map.stamp = StampedSeq{5, 0, 0, 0};
  map.mapped_area = Box2{0.0, 0.0, 10.0, 10.0};
  for (int i = 0; i < 9; ++i) map.landmarks.emplace_back(i, 9 - i);
  const std::string path = TempPath("parts.relocrec");
  {
    SampleFileWriter writer(path, false);
    WriteFormat(writer);
    auto parts = SplitMap(map, 4);
    auto contradicting = parts[0];
    contradicting.part(5);  // of 3
    writer.Write<msg::GlobalMapPartPubSubType>(kTagGlobalMapPart, parts[2]);
    writer.Write<msg::GlobalMapPartPubSubType>(kTagGlobalMapPart, contradicting);
    writer.Write<msg::GlobalMapPartPubSubType>(kTagGlobalMapPart, parts[0]);
    writer.Write<msg::GlobalMapPartPubSubType>(kTagGlobalMapPart, parts[1]);
  }
  const Recording parted = ReadRecording(path);
  ASSERT_TRUE(parted.global_map.has_value());
  EXPECT_EQ(parted.global_map->landmarks, map.landmarks);
  EXPECT_EQ(parted.global_map->stamp.run_id, 5u);
  EXPECT_EQ(parted.refused_map_parts, 1u);

  std::filesystem::resize_file(path, std::filesystem::file_size(path) - 10);  // part 1 cut
  EXPECT_FALSE(ReadRecording(path).global_map.has_value());

  {
    SampleFileWriter writer(path, false);
    WriteFormat(writer);
    writer.Write<msg::GlobalMapPubSubType>(kTagGlobalMap, ToIdl(map));
  }
  const Recording whole = ReadRecording(path);
  ASSERT_TRUE(whole.global_map.has_value());
  EXPECT_EQ(whole.global_map->landmarks, map.landmarks);
  std::filesystem::remove(path);
}

// What the recorder writes today: MCAP (RecordingWriter), read back by the same ReadRecording.
TEST(Recording, AnMcapRecordingIsReadBackUpToItsLastWholeChunk) {
  const std::string path = TempPath("run.mcap");
  GlobalMap map;
  map.stamp = StampedSeq{5, 0, 0, 0};
  for (int i = 0; i < 9; ++i) map.landmarks.emplace_back(i, 9 - i);
  mcap::WriterOptions options;
  options.chunk_bytes = 200;  // several chunks
  {
    RecordingWriter writer(path, "name: \"m\"\n", options);
    for (const auto& part : SplitMap(map, 4)) {
      ASSERT_TRUE(writer.Write<msg::GlobalMapPartPubSubType>(kTagGlobalMapPart, part));
    }
    for (std::uint64_t seq = 1; seq <= 30; ++seq) {
      ASSERT_TRUE(writer.Write<msg::GroundTruthPubSubType>(kTagGroundTruth, Truth(seq)));
      ASSERT_TRUE(writer.Write<msg::GroundTruthPubSubType>(kTagGroundTruth, Truth(seq, 2)));
    }
    EXPECT_EQ(writer.samples(), 63u);
    ASSERT_TRUE(writer.Close()) << writer.error();
  }
  const Recording whole = ReadRecording(path);
  EXPECT_EQ(whole.scenario_text, "name: \"m\"\n");
  ASSERT_TRUE(whole.global_map.has_value());
  EXPECT_EQ(whole.global_map->landmarks, map.landmarks);
  ASSERT_EQ(whole.robots.size(), 2u);
  EXPECT_EQ(whole.robots.at(2).size(), 30u);
  EXPECT_DOUBLE_EQ(whole.robots.at(1).at(7).truth->robot_in_world().x_m(), 10.5);
  EXPECT_EQ(whole.damage, "");

  std::filesystem::resize_file(path, std::filesystem::file_size(path) / 2);
  const Recording cut = ReadRecording(path);
  EXPECT_GT(cut.robots.at(1).size(), 3u);
  EXPECT_LT(cut.robots.at(1).size(), 30u);
  EXPECT_NE(cut.damage.find("at offset"), std::string::npos) << cut.damage;
  std::filesystem::remove(path);
}

TEST(Recording, AnMcapFileOfAnotherFormatIsRefusedNamingIt) {
  const std::string path = TempPath("other.mcap");
  {
    mcap::Writer writer(path, {});
    writer.WriteMetadata({"reloc-recording", {{"format", "reloc-recording 2"}}});
  }
  try {
    ReadRecording(path);
    ADD_FAILURE() << "read as a recording";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("in format \"reloc-recording 2\""), std::string::npos)
        << e.what();
  }
  {
    mcap::Writer writer(path, {});
    writer.WriteMetadata({"something", {}});
  }
  EXPECT_THROW(ReadRecording(path), ConfigError);
  std::filesystem::remove(path);
}

TEST(Recording, AnOlderRecordingConvertedToMcapReadsTheSame) {
  const std::string old_path = TempPath("old.relocrec");
  const std::string new_path = TempPath("old.mcap");
  {
    SampleFileWriter writer(old_path, false);
    WriteFormat(writer);
    const std::string scenario = "name: \"old\"\n";
    writer.WriteRecord(kTagScenario,
                       reinterpret_cast<const unsigned char*>(scenario.data()),
                       static_cast<std::uint32_t>(scenario.size()));
    for (std::uint64_t seq = 1; seq <= 5; ++seq) {
      auto t = Truth(seq, 3);
      t.header().stamp_ns(static_cast<std::int64_t>(seq) * 100'000'000);
      writer.Write<msg::GroundTruthPubSubType>(kTagGroundTruth, t);
    }
    const unsigned char junk[3] = {1, 2, 3};
    writer.WriteRecord(kTagOdometry, junk, sizeof(junk));  // not an Odometry: left out
    writer.WriteRecord(999, junk, sizeof(junk));           // unknown: left out
  }
  const auto report = ConvertToMcap(old_path, new_path, {});
  EXPECT_EQ(report.samples, 5u);
  EXPECT_EQ(report.undecodable, 1u);
  EXPECT_EQ(report.unknown_tags, 1u);
  EXPECT_EQ(report.damage, "");
  const Recording before = ReadRecording(old_path);
  const Recording after = ReadRecording(new_path);
  EXPECT_EQ(after.scenario_text, before.scenario_text);
  ASSERT_EQ(after.robots.size(), 1u);
  ASSERT_EQ(after.robots.at(3).size(), 5u);
  for (std::uint64_t seq = 1; seq <= 5; ++seq) {
    EXPECT_EQ(after.robots.at(3).at(seq).truth->robot_in_world().x_m(),
              before.robots.at(3).at(seq).truth->robot_in_world().x_m());
  }
  // The log times are the stamps.
  mcap::Reader reader(new_path);
  mcap::Reader::Item item;
  std::vector<std::uint64_t> times;
  while (reader.Next(&item)) {
    if (item.kind == mcap::Reader::Item::Kind::kMessage) times.push_back(item.message.log_time);
  }
  EXPECT_EQ(times,
            (std::vector<std::uint64_t>{
                100'000'000, 200'000'000, 300'000'000, 400'000'000, 500'000'000}));
  EXPECT_THROW(ConvertToMcap(new_path, TempPath("x.mcap"), {}), ConfigError);  // not a sample file
  std::filesystem::remove(old_path);
  std::filesystem::remove(new_path);
}

}  // namespace
}  // namespace reloc::dds
