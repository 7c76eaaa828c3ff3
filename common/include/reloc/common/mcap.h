#pragma once
// MCAP files (https://mcap.dev/spec, major version 0): a writer that produces chunked, indexed
// files with a summary section (what Foxglove, the `mcap` CLI and the MCAP libraries open
// directly), and a reader that walks a file's data section in order, up to its end or to the
// first damage, so that a file cut short (a recorder killed mid-run) is read up to its last whole
// chunk. No DDS: the records carry bytes; what they mean is the caller's (reloc/node/recording.h).
//
// Hand-written rather than a library: no MCAP library is packaged in Debian bookworm (the
// reference implementations live in their own registries; tests/js checks these files with
// @mcap/core). Compression is zstd from Debian's libzstd, CRC32 from zlib.

#include <cstdint>
#include <fstream>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace reloc::mcap {

enum class Compression { kNone, kZstd };
// "" or "zstd", as the Chunk record names it.
const char* CompressionName(Compression c);
// "none" (or "") or "zstd"; nothing for anything else.
std::optional<Compression> ParseCompression(const std::string& name);

using KeyValues = std::map<std::string, std::string>;

struct Schema {
  std::uint16_t id = 0;
  std::string name;
  std::string encoding;  // e.g. "omgidl"
  std::string data;
};

struct Channel {
  std::uint16_t id = 0;
  std::uint16_t schema_id = 0;
  std::string topic;
  std::string message_encoding;  // e.g. "cdr"
  KeyValues metadata;
};

struct Message {
  std::uint16_t channel_id = 0;
  std::uint32_t sequence = 0;
  std::uint64_t log_time = 0;  // ns
  std::uint64_t publish_time = 0;
  std::vector<unsigned char> data;
};

struct Attachment {
  std::uint64_t log_time = 0;
  std::uint64_t create_time = 0;
  std::string name;
  std::string media_type;
  std::string data;
};

struct Metadata {
  std::string name;
  KeyValues values;
};

struct WriterOptions {
  std::string profile;  // the Header's profile: "" for none of the well-known ones
  std::string library = "reloc";
  Compression compression = Compression::kZstd;
  // A chunk is written once its records reach this many bytes (before compression), or when the
  // caller closes it (CloseChunk).
  std::size_t chunk_bytes = 1u << 20;
};

// Writes one MCAP file: messages go into chunks (each followed by its Message Index records);
// Close() writes the Data End record, the summary (schemas, channels, statistics, chunk,
// attachment and metadata indexes, grouped by opcode, with Summary Offset records) and the
// footer. Until Close(), what is on disk is a valid prefix: every whole chunk reads back.
class Writer {
 public:
  Writer(const std::string& path, WriterOptions options);
  ~Writer();
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  bool ok() const { return error_.empty(); }
  const std::string& error() const { return error_; }

  // Ids from 1; a schema or channel added twice with the same content gets its first id back.
  std::uint16_t AddSchema(const std::string& name,
                          const std::string& encoding,
                          const std::string& data);
  std::uint16_t AddChannel(std::uint16_t schema_id,
                           const std::string& topic,
                           const std::string& message_encoding,
                           const KeyValues& metadata = {});
  bool WriteMessage(std::uint16_t channel_id,
                    std::uint32_t sequence,
                    std::uint64_t log_time,
                    std::uint64_t publish_time,
                    const unsigned char* data,
                    std::size_t size);
  // Outside chunks (the open chunk is closed first).
  bool WriteAttachment(const Attachment& attachment);
  bool WriteMetadata(const Metadata& metadata);
  // Writes the open chunk (if it holds anything) and hands the file to the kernel.
  bool CloseChunk();
  // Ends the file (idempotent); false when anything failed.
  bool Close();

  std::uint64_t messages() const { return message_count_; }

 private:
  struct ChunkIndex {
    std::uint64_t start_time, end_time, offset, length, index_length, compressed, uncompressed;
    std::map<std::uint16_t, std::uint64_t> index_offsets;
  };
  struct AttachmentIndex {
    std::uint64_t offset, length, log_time, create_time, data_size;
    std::string name, media_type;
  };
  struct MetadataIndex {
    std::uint64_t offset, length;
    std::string name;
  };
  void Emit(const std::string& bytes);
  void EmitRecord(std::uint8_t opcode, const std::string& body);
  void AddToChunk(std::uint8_t opcode, const std::string& body);
  bool Fail(const std::string& what);

  std::ofstream out_;
  std::string path_;
  WriterOptions options_;
  std::string error_;
  bool closed_ = false;
  std::uint64_t offset_ = 0;
  std::uint32_t data_crc_ = 0;
  std::vector<Schema> schemas_;
  std::vector<Channel> channels_;
  // The open chunk.
  std::string chunk_;
  std::uint64_t chunk_start_ = 0, chunk_end_ = 0;
  bool chunk_has_messages_ = false;
  std::map<std::uint16_t, std::vector<std::pair<std::uint64_t, std::uint64_t>>> chunk_index_;
  // For the summary.
  std::vector<ChunkIndex> chunks_;
  std::vector<AttachmentIndex> attachments_;
  std::vector<MetadataIndex> metadata_;
  std::map<std::uint16_t, std::uint64_t> channel_counts_;
  std::uint64_t message_count_ = 0;
  std::uint64_t start_time_ = 0, end_time_ = 0;
};

// Reads a file's data section in order: messages (from chunks or outside them), attachments and
// metadata records; Schema and Channel records are collected as they come. Reading stops at the
// Data End record, at the end of a file without one (a file cut short between records), or at
// damage (a record cut short, a chunk whose CRC or compression fails, an implausible length):
// then error() names the offset and what was wrong, and everything before it has been read.
class Reader {
 public:
  // ok() false (error() says why) when the file cannot be opened or does not start with the
  // MCAP magic and a Header record.
  explicit Reader(const std::string& path);
  bool ok() const { return ok_; }

  struct Item {
    enum class Kind { kMessage, kAttachment, kMetadata } kind = Kind::kMessage;
    std::uint64_t offset = 0;  // of the record (for a message in a chunk: the chunk's)
    Message message;
    Attachment attachment;
    Metadata metadata;
  };
  bool Next(Item* item);
  const std::string& error() const { return error_; }
  // The Data End record was reached (the file was closed by its writer, at least that far).
  bool complete() const { return complete_; }
  // Messages on a channel that no Channel record before them defined (skipped).
  std::uint64_t unknown_channel_messages() const { return unknown_channel_; }

  const std::map<std::uint16_t, Schema>& schemas() const { return schemas_; }
  const std::map<std::uint16_t, Channel>& channels() const { return channels_; }
  const std::string& profile() const { return profile_; }
  const std::string& library() const { return library_; }

 private:
  bool Damaged(std::uint64_t at, const std::string& what);
  // One record from the chunk being read; false when the chunk is used up.
  bool NextInChunk(Item* item, bool* got);

  std::ifstream in_;
  std::string path_;
  std::uint64_t size_ = 0;
  std::uint64_t pos_ = 0;
  bool ok_ = false;    // opened as MCAP
  bool done_ = false;  // at the Data End, the end of the file or damage
  bool complete_ = false;
  std::string error_;
  std::string profile_, library_;
  std::map<std::uint16_t, Schema> schemas_;
  std::map<std::uint16_t, Channel> channels_;
  std::string chunk_;  // uncompressed records of the chunk being read
  std::size_t chunk_pos_ = 0;
  std::uint64_t chunk_offset_ = 0;
  std::uint64_t unknown_channel_ = 0;
};

// The 8 bytes every MCAP file starts (and ends) with.
inline constexpr char kMagic[8] = {'\x89', 'M', 'C', 'A', 'P', '0', '\r', '\n'};

}  // namespace reloc::mcap
