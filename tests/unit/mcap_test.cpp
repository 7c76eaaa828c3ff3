#include "reloc/common/mcap.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace reloc::mcap {
namespace {

std::string TempPath(const std::string& name) {
  return (std::filesystem::temp_directory_path() /
          (name + "-" + std::to_string(::getpid()) + ".mcap"))
      .string();
}

std::string ReadAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

std::uint64_t U64At(const std::string& s, std::size_t at) {
  std::uint64_t v = 0;
  for (int i = 0; i < 8; ++i) v |= std::uint64_t{static_cast<unsigned char>(s[at + i])} << (8 * i);
  return v;
}

// Writes `n` messages on two channels (a, b alternating), payload "m<i>", log time 1000 * i,
// with chunks of about `chunk_bytes`, an attachment and a metadata record first.
void WriteSample(const std::string& path, Compression c, std::size_t chunk_bytes, int n) {
  WriterOptions o;
  o.compression = c;
  o.chunk_bytes = chunk_bytes;
  Writer w(path, o);
  ASSERT_TRUE(w.ok()) << w.error();
  ASSERT_TRUE(w.WriteMetadata({"reloc", {{"format", "test 1"}}}));
  ASSERT_TRUE(w.WriteAttachment({5, 6, "scenario.textproto", "text/plain", "name: \"x\"\n"}));
  const auto schema = w.AddSchema("pkg::T", "omgidl", "struct T { long v; };");
  EXPECT_EQ(w.AddSchema("pkg::T", "omgidl", "struct T { long v; };"), schema);
  const auto a = w.AddChannel(schema, "a", "cdr");
  const auto b = w.AddChannel(schema, "b", "cdr", {{"k", "v"}});
  EXPECT_NE(a, b);
  for (int i = 0; i < n; ++i) {
    const std::string payload = "m" + std::to_string(i);
    ASSERT_TRUE(w.WriteMessage(i % 2 ? b : a,
                               static_cast<std::uint32_t>(i),
                               1000u * i,
                               7,
                               reinterpret_cast<const unsigned char*>(payload.data()),
                               payload.size()));
  }
  ASSERT_TRUE(w.Close()) << w.error();
  EXPECT_EQ(w.messages(), static_cast<std::uint64_t>(n));
}

std::vector<Reader::Item> ReadItems(Reader& r) {
  std::vector<Reader::Item> items;
  Reader::Item item;
  while (r.Next(&item)) items.push_back(item);
  return items;
}

TEST(Mcap, RoundTripsMessagesAttachmentsAndMetadataInOrder) {
  for (const Compression c : {Compression::kNone, Compression::kZstd}) {
    const std::string path = TempPath("roundtrip");
    WriteSample(path, c, 64, 100);
    Reader r(path);
    ASSERT_TRUE(r.ok()) << r.error();
    EXPECT_EQ(r.library(), "reloc");
    const auto items = ReadItems(r);
    EXPECT_TRUE(r.complete());
    EXPECT_EQ(r.error(), "");
    ASSERT_EQ(items.size(), 102u);
    EXPECT_EQ(items[0].kind, Reader::Item::Kind::kMetadata);
    EXPECT_EQ(items[0].metadata.values.at("format"), "test 1");
    EXPECT_EQ(items[1].kind, Reader::Item::Kind::kAttachment);
    EXPECT_EQ(items[1].attachment.data, "name: \"x\"\n");
    EXPECT_EQ(items[1].attachment.log_time, 5u);
    for (int i = 0; i < 100; ++i) {
      const auto& m = items[2 + i].message;
      ASSERT_EQ(items[2 + i].kind, Reader::Item::Kind::kMessage);
      EXPECT_EQ(std::string(m.data.begin(), m.data.end()), "m" + std::to_string(i));
      EXPECT_EQ(m.log_time, 1000u * i);
      EXPECT_EQ(m.sequence, static_cast<std::uint32_t>(i));
      EXPECT_EQ(r.channels().at(m.channel_id).topic, i % 2 ? "b" : "a");
    }
    EXPECT_EQ(r.channels().size(), 2u);
    EXPECT_EQ(r.schemas().begin()->second.name, "pkg::T");
    std::filesystem::remove(path);
  }
}

TEST(Mcap, EndsWithMagicAFooterAndASummaryOfEveryGroup) {
  const std::string path = TempPath("summary");
  WriteSample(path, Compression::kZstd, 64, 20);
  const std::string s = ReadAll(path);
  ASSERT_GT(s.size(), 16u + 29u);
  EXPECT_EQ(s.substr(0, 8), std::string(kMagic, 8));
  EXPECT_EQ(s.substr(s.size() - 8), std::string(kMagic, 8));
  const std::size_t footer = s.size() - 8 - 29;
  EXPECT_EQ(s[footer], '\x02');
  const std::uint64_t summary = U64At(s, footer + 9);
  const std::uint64_t offsets = U64At(s, footer + 17);
  ASSERT_GT(summary, 0u);
  ASSERT_GT(offsets, summary);
  // The Summary Offset records name the groups: schema, channel, statistics, chunk index,
  // attachment index, metadata index.
  std::vector<int> groups;
  for (std::size_t at = offsets; at < footer; at += 9 + 17) {
    EXPECT_EQ(s[at], '\x0e');
    groups.push_back(static_cast<unsigned char>(s[at + 9]));
  }
  EXPECT_EQ(groups, (std::vector<int>{0x03, 0x04, 0x0b, 0x08, 0x0a, 0x0d}));
  // The record just before the summary is Data End.
  EXPECT_EQ(s[summary - 13], '\x0f');
  std::filesystem::remove(path);
}

TEST(Mcap, AFileCutShortIsReadUpToItsLastWholeChunk) {
  const std::string path = TempPath("cut");
  WriteSample(path, Compression::kZstd, 40, 60);
  const std::string whole = ReadAll(path);
  Reader full(path);
  const auto all = ReadItems(full);
  for (const std::size_t keep : {whole.size() / 3, whole.size() / 2}) {
    {
      std::ofstream out(path, std::ios::binary | std::ios::trunc);
      out.write(whole.data(), static_cast<std::streamsize>(keep));
    }
    Reader r(path);
    ASSERT_TRUE(r.ok());
    const auto items = ReadItems(r);
    EXPECT_FALSE(r.complete());
    EXPECT_NE(r.error(), "");
    EXPECT_LT(items.size(), all.size());
    EXPECT_GT(items.size(), 2u) << keep;
    // What was read is a prefix of the whole file's items, and ends at a chunk's end: the first
    // chunk holds the schema, the channels and m0, every later one two messages.
    EXPECT_EQ((items.size() - 3) % 2, 0u);
    for (std::size_t i = 0; i < items.size(); ++i) {
      EXPECT_EQ(items[i].message.data, all[i].message.data) << i;
    }
  }
  // Cut in the summary: every message is still there.
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(whole.data(), static_cast<std::streamsize>(whole.size() - 40));
  }
  Reader r(path);
  EXPECT_EQ(ReadItems(r).size(), all.size());
  EXPECT_TRUE(r.complete());
  std::filesystem::remove(path);
}

TEST(Mcap, ADamagedChunkEndsTheReadablePartNamingItsOffset) {
  const std::string path = TempPath("crc");
  WriteSample(path, Compression::kNone, 1 << 20, 10);  // one chunk
  std::string s = ReadAll(path);
  const std::size_t at = s.find("m7");
  ASSERT_NE(at, std::string::npos);
  s[at + 1] = '8';  // the chunk's CRC no longer matches
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out << s;
  }
  Reader r(path);
  const auto items = ReadItems(r);
  EXPECT_EQ(items.size(), 2u);  // metadata and attachment only
  EXPECT_NE(r.error().find("CRC"), std::string::npos) << r.error();
  EXPECT_NE(r.error().find("at offset"), std::string::npos);
  std::filesystem::remove(path);
}

TEST(Mcap, RefusesAFileThatIsNotMcap) {
  const std::string path = TempPath("not");
  {
    std::ofstream out(path, std::ios::binary);
    out << "RELOCSF1 something else";
  }
  Reader r(path);
  EXPECT_FALSE(r.ok());
  EXPECT_NE(r.error().find("not an MCAP file"), std::string::npos);
  Reader missing(path + ".missing");
  EXPECT_FALSE(missing.ok());
  std::filesystem::remove(path);
}

TEST(Mcap, AWriterRefusesAMessageOnAChannelItNeverAdded) {
  const std::string path = TempPath("nochannel");
  Writer w(path, {});
  const unsigned char byte = 0;
  EXPECT_FALSE(w.WriteMessage(3, 0, 0, 0, &byte, 1));
  EXPECT_NE(w.error().find("never added"), std::string::npos);
  std::filesystem::remove(path);
}

TEST(Mcap, ParsesCompressionNames) {
  EXPECT_EQ(ParseCompression("zstd"), Compression::kZstd);
  EXPECT_EQ(ParseCompression("none"), Compression::kNone);
  EXPECT_EQ(ParseCompression("lz5"), std::nullopt);
  EXPECT_STREQ(CompressionName(Compression::kNone), "");
}

}  // namespace
}  // namespace reloc::mcap
