#include <zstd.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <sstream>

#include "mcap_format.h"
#include "reloc/common/mcap.h"

namespace reloc::mcap {

using namespace format;  // NOLINT(google-build-using-namespace): the format's own helpers

namespace {

enum class Taken { kDefinition, kMessage, kSkipped, kMalformed };

// A Schema, Channel or Message record, wherever it stands (in a chunk or not): a definition is
// kept in `schemas` / `channels`; a message on a known channel is put in `message`, one on a
// channel never defined counted in `unknown` and skipped.
Taken TakeRecord(std::uint8_t opcode,
                 In& body,
                 std::map<std::uint16_t, Schema>& schemas,
                 std::map<std::uint16_t, Channel>& channels,
                 Message* message,
                 std::uint64_t* unknown) {
  if (opcode == kSchema) {
    Schema s;
    s.id = body.U16();
    s.name = body.Str();
    s.encoding = body.Str();
    s.data = body.Str();
    if (body.failed()) return Taken::kMalformed;
    if (s.id != 0) schemas[s.id] = std::move(s);
    return Taken::kDefinition;
  }
  if (opcode == kChannel) {
    Channel c;
    c.id = body.U16();
    c.schema_id = body.U16();
    c.topic = body.Str();
    c.message_encoding = body.Str();
    c.metadata = body.StrMap();
    if (body.failed()) return Taken::kMalformed;
    channels[c.id] = std::move(c);
    return Taken::kDefinition;
  }
  Message& m = *message;
  m.channel_id = body.U16();
  m.sequence = body.U32();
  m.log_time = body.U64();
  m.publish_time = body.U64();
  if (body.failed()) return Taken::kMalformed;
  if (channels.count(m.channel_id) == 0) {
    ++*unknown;
    return Taken::kSkipped;
  }
  const std::string data = body.Rest();
  m.data.assign(data.begin(), data.end());
  return Taken::kMessage;
}

const char* RecordName(std::uint8_t opcode) {
  return opcode == kSchema ? "Schema" : opcode == kChannel ? "Channel" : "Message";
}

}  // namespace

Reader::Reader(const std::string& path) : path_(path) {
  in_.open(path, std::ios::binary);
  if (!in_) {
    error_ = path + ": cannot open";
    return;
  }
  std::error_code ec;
  size_ = std::filesystem::file_size(path, ec);
  char magic[sizeof(kMagic)] = {};
  in_.read(magic, sizeof(magic));
  if (!in_ || std::memcmp(magic, kMagic, sizeof(kMagic)) != 0) {
    error_ = path + ": not an MCAP file (no MCAP magic at offset 0)";
    return;
  }
  pos_ = sizeof(kMagic);
  unsigned char head[kRecordHead];
  if (!in_.read(reinterpret_cast<char*>(head), sizeof(head)) || head[0] != kHeader) {
    error_ = path + ": an MCAP file without a Header record";
    return;
  }
  In h(reinterpret_cast<const char*>(head + 1), 8);
  const std::uint64_t length = h.U64();
  if (length > kMaxRecordBytes || length > size_ - pos_ - kRecordHead) {
    error_ = path + ": an MCAP file whose Header record is cut short";
    return;
  }
  std::string body(static_cast<std::size_t>(length), '\0');
  in_.read(body.data(), static_cast<std::streamsize>(length));
  In b(body.data(), body.size());
  profile_ = b.Str();
  library_ = b.Str();
  pos_ += kRecordHead + length;
  ok_ = true;
}

bool Reader::Damaged(std::uint64_t at, const std::string& what) {
  std::ostringstream m;
  m << path_ << ": " << what << " at offset " << at << " (" << size_ - at
    << " bytes after the last whole record ignored)";
  error_ = m.str();
  done_ = true;
  chunk_.clear();
  chunk_pos_ = 0;
  return false;
}

bool Reader::NextInChunk(Item* item, bool* got) {
  *got = false;
  while (chunk_pos_ < chunk_.size()) {
    if (chunk_.size() - chunk_pos_ < kRecordHead) {
      return Damaged(chunk_offset_, "a chunk whose last record is cut short");
    }
    In head(chunk_.data() + chunk_pos_, kRecordHead);
    const std::uint8_t opcode = head.U8();
    const std::uint64_t length = head.U64();
    if (length > chunk_.size() - chunk_pos_ - kRecordHead) {
      return Damaged(chunk_offset_, "a chunk whose records run past its end");
    }
    In body(chunk_.data() + chunk_pos_ + kRecordHead, static_cast<std::size_t>(length));
    chunk_pos_ += static_cast<std::size_t>(kRecordHead + length);
    if (opcode == kSchema || opcode == kChannel || opcode == kMessage) {
      switch (TakeRecord(opcode, body, schemas_, channels_, &item->message, &unknown_channel_)) {
        case Taken::kMalformed:
          return Damaged(chunk_offset_,
                         std::string("a malformed ") + RecordName(opcode) + " record in a chunk");
        case Taken::kMessage:
          item->kind = Item::Kind::kMessage;
          item->offset = chunk_offset_;
          *got = true;
          return true;
        default:
          continue;
      }
    }
    // Other records have no place in a chunk: skipped (a later version may add some).
  }
  chunk_.clear();
  chunk_pos_ = 0;
  return true;
}

bool Reader::Next(Item* item) {
  while (ok_ && !done_) {
    if (!chunk_.empty()) {
      bool got = false;
      if (!NextInChunk(item, &got)) return false;
      if (got) return true;
      continue;
    }
    if (pos_ == size_) {
      // Whole records up to the end, but no Data End: a file whose writer never closed it.
      error_ = path_ + ": ends after " + std::to_string(size_) +
               " bytes without a Data End record (its writer did not close it)";
      done_ = true;
      return false;
    }
    const std::uint64_t at = pos_;
    if (size_ - pos_ < kRecordHead) return Damaged(at, "a record header cut short");
    unsigned char head[kRecordHead];
    in_.seekg(static_cast<std::streamoff>(pos_));
    if (!in_.read(reinterpret_cast<char*>(head), sizeof(head))) return Damaged(at, "read failed");
    In h(reinterpret_cast<const char*>(head + 1), 8);
    const std::uint8_t opcode = head[0];
    const std::uint64_t length = h.U64();
    if (length > size_ - pos_ - kRecordHead) return Damaged(at, "a record cut short");
    if (length > kMaxRecordBytes) {
      return Damaged(at, "a record of implausible length " + std::to_string(length));
    }
    std::string body(static_cast<std::size_t>(length), '\0');
    if (!in_.read(body.data(), static_cast<std::streamsize>(length))) {
      return Damaged(at, "read failed");
    }
    pos_ += kRecordHead + length;
    In b(body.data(), body.size());
    switch (opcode) {
      case kDataEnd:
        complete_ = true;
        done_ = true;  // the summary follows: not data
        return false;
      case kSchema:
      case kChannel:
      case kMessage:
        switch (TakeRecord(opcode, b, schemas_, channels_, &item->message, &unknown_channel_)) {
          case Taken::kMalformed:
            return Damaged(at, std::string("a malformed ") + RecordName(opcode) + " record");
          case Taken::kMessage:
            item->kind = Item::Kind::kMessage;
            item->offset = at;
            return true;
          default:
            break;
        }
        break;
      case kChunk: {
        b.U64();  // start and end times
        b.U64();
        const std::uint64_t uncompressed = b.U64();
        const std::uint32_t crc = b.U32();
        const std::string compression = b.Str();
        const std::uint64_t stored_size = b.U64();
        if (b.failed() || stored_size != b.left()) return Damaged(at, "a malformed Chunk record");
        if (uncompressed > kMaxRecordBytes) {
          return Damaged(at, "a chunk of implausible size " + std::to_string(uncompressed));
        }
        const std::string stored = b.Rest();
        if (compression.empty()) {
          if (stored.size() != uncompressed) return Damaged(at, "a chunk of the wrong size");
          chunk_ = stored;
        } else if (compression == "zstd") {
          // Memory in proportion to the file: a chunk that claims to grow more than this (a
          // damaged size field, or a file that is not ours) is refused before any allocation.
          if (uncompressed > kMaxExpansion * stored.size() + kMinChunkAllowance) {
            return Damaged(at, "a zstd chunk of implausible size " + std::to_string(uncompressed));
          }
          chunk_.assign(static_cast<std::size_t>(uncompressed), '\0');
          const std::size_t n =
              ZSTD_decompress(chunk_.data(), chunk_.size(), stored.data(), stored.size());
          if (ZSTD_isError(n) || n != uncompressed) {
            return Damaged(at, "a zstd chunk that does not decompress to its size");
          }
        } else {
          return Damaged(at,
                         "a chunk compressed with \"" + compression +
                             "\", which this reader cannot decompress");
        }
        if (crc != 0 && Crc(0, chunk_.data(), chunk_.size()) != crc) {
          return Damaged(at, "a chunk whose CRC does not match");
        }
        chunk_pos_ = 0;
        chunk_offset_ = at;
        if (chunk_.empty()) break;
        continue;
      }
      case kAttachment: {
        Attachment& a = item->attachment;
        a.log_time = b.U64();
        a.create_time = b.U64();
        a.name = b.Str();
        a.media_type = b.Str();
        a.data = b.Bytes(b.U64());
        const std::size_t covered = body.size() - b.left();
        const std::uint32_t crc = b.U32();
        if (b.failed()) return Damaged(at, "a malformed Attachment record");
        if (crc != 0 && Crc(0, body.data(), covered) != crc) {
          return Damaged(at, "an attachment whose CRC does not match");
        }
        item->kind = Item::Kind::kAttachment;
        item->offset = at;
        return true;
      }
      case kMetadata: {
        Metadata& m = item->metadata;
        m.name = b.Str();
        m.values = b.StrMap();
        if (b.failed()) return Damaged(at, "a malformed Metadata record");
        item->kind = Item::Kind::kMetadata;
        item->offset = at;
        return true;
      }
      default:
        break;  // Message Index records, and opcodes of later versions: not needed in order
    }
  }
  return false;
}

}  // namespace reloc::mcap
