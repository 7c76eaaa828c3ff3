#include "reloc/common/mcap.h"

#include <zlib.h>
#include <zstd.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <sstream>

namespace reloc::mcap {
namespace {

enum Opcode : std::uint8_t {
  kHeader = 0x01,
  kFooter = 0x02,
  kSchema = 0x03,
  kChannel = 0x04,
  kMessage = 0x05,
  kChunk = 0x06,
  kMessageIndex = 0x07,
  kChunkIndex = 0x08,
  kAttachment = 0x09,
  kAttachmentIndex = 0x0A,
  kStatistics = 0x0B,
  kMetadata = 0x0C,
  kMetadataIndex = 0x0D,
  kSummaryOffset = 0x0E,
  kDataEnd = 0x0F,
};

// The largest chunk (uncompressed) or record a reader accepts: beyond it a length is damage.
constexpr std::uint64_t kMaxRecordBytes = 1ull << 30;
constexpr std::uint64_t kRecordHead = 9;  // opcode + uint64 length
// A compressed chunk may claim at most this many times its stored size, plus the allowance.
constexpr std::uint64_t kMaxExpansion = 64;
constexpr std::uint64_t kMinChunkAllowance = 1u << 20;

std::uint32_t Crc(std::uint32_t crc, const void* data, std::size_t size) {
  return static_cast<std::uint32_t>(
      crc32(crc, static_cast<const Bytef*>(data), static_cast<uInt>(size)));
}

// Little-endian serialization of the spec's types into a record body.
class Out {
 public:
  Out& U8(std::uint8_t v) {
    s_.push_back(static_cast<char>(v));
    return *this;
  }
  Out& U16(std::uint16_t v) { return Le(v, 2); }
  Out& U32(std::uint32_t v) { return Le(v, 4); }
  Out& U64(std::uint64_t v) { return Le(v, 8); }
  Out& Str(const std::string& v) {
    U32(static_cast<std::uint32_t>(v.size()));
    s_ += v;
    return *this;
  }
  Out& Raw(const std::string& v) {
    s_ += v;
    return *this;
  }
  Out& Map(const KeyValues& m) {
    Out body;
    for (const auto& [k, v] : m) body.Str(k).Str(v);
    return U32(static_cast<std::uint32_t>(body.s_.size())).Raw(body.s_);
  }
  Out& Map(const std::map<std::uint16_t, std::uint64_t>& m) {
    U32(static_cast<std::uint32_t>(m.size() * 10));
    for (const auto& [k, v] : m) U16(k).U64(v);
    return *this;
  }
  const std::string& str() const { return s_; }

 private:
  Out& Le(std::uint64_t v, int bytes) {
    for (int i = 0; i < bytes; ++i) s_.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
    return *this;
  }
  std::string s_;
};

std::string Record(std::uint8_t opcode, const std::string& body) {
  Out r;
  r.U8(opcode).U64(body.size()).Raw(body);
  return r.str();
}

// Reads the spec's types from a record body; any read past the end sets failed().
class In {
 public:
  In(const char* data, std::size_t size) : p_(data), n_(size) {}
  bool failed() const { return failed_; }
  std::size_t left() const { return n_ - i_; }
  std::uint8_t U8() { return static_cast<std::uint8_t>(Le(1)); }
  std::uint16_t U16() { return static_cast<std::uint16_t>(Le(2)); }
  std::uint32_t U32() { return static_cast<std::uint32_t>(Le(4)); }
  std::uint64_t U64() { return Le(8); }
  std::string Bytes(std::uint64_t size) {
    if (size > left()) {
      failed_ = true;
      i_ = n_;
      return {};
    }
    std::string v(p_ + i_, static_cast<std::size_t>(size));
    i_ += static_cast<std::size_t>(size);
    return v;
  }
  std::string Str() { return Bytes(U32()); }
  KeyValues StrMap() {
    const std::string body = Bytes(U32());
    In m(body.data(), body.size());
    KeyValues out;
    while (m.left() > 0 && !m.failed()) {
      std::string k = m.Str();
      std::string v = m.Str();
      if (!m.failed()) out[std::move(k)] = std::move(v);
    }
    failed_ = failed_ || m.failed();
    return out;
  }
  std::string Rest() { return Bytes(left()); }

 private:
  std::uint64_t Le(int bytes) {
    if (static_cast<std::size_t>(bytes) > left()) {
      failed_ = true;
      i_ = n_;
      return 0;
    }
    std::uint64_t v = 0;
    for (int b = 0; b < bytes; ++b) {
      v |= static_cast<std::uint64_t>(static_cast<unsigned char>(p_[i_ + b])) << (8 * b);
    }
    i_ += static_cast<std::size_t>(bytes);
    return v;
  }
  const char* p_;
  std::size_t n_;
  std::size_t i_ = 0;
  bool failed_ = false;
};

std::string SchemaBody(const Schema& s) {
  Out b;
  b.U16(s.id).Str(s.name).Str(s.encoding).Str(s.data);
  return b.str();
}

std::string ChannelBody(const Channel& c) {
  Out b;
  b.U16(c.id).U16(c.schema_id).Str(c.topic).Str(c.message_encoding).Map(c.metadata);
  return b.str();
}

}  // namespace

const char* CompressionName(Compression c) { return c == Compression::kZstd ? "zstd" : ""; }

std::optional<Compression> ParseCompression(const std::string& name) {
  if (name.empty() || name == "none") return Compression::kNone;
  if (name == "zstd") return Compression::kZstd;
  return std::nullopt;
}

// --- Writer -------------------------------------------------------------------------------

Writer::Writer(const std::string& path, WriterOptions options)
    : path_(path), options_(std::move(options)) {
  out_.open(path, std::ios::binary | std::ios::trunc);
  if (!out_) {
    error_ = path + ": cannot open for writing";
    return;
  }
  Emit(std::string(kMagic, sizeof(kMagic)));
  Out header;
  header.Str(options_.profile).Str(options_.library);
  EmitRecord(kHeader, header.str());
}

Writer::~Writer() { Close(); }

bool Writer::Fail(const std::string& what) {
  if (error_.empty()) error_ = path_ + ": " + what;
  return false;
}

void Writer::Emit(const std::string& bytes) {
  if (!error_.empty()) return;
  out_.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!out_) {
    Fail("write failed");
    return;
  }
  data_crc_ = Crc(data_crc_, bytes.data(), bytes.size());
  offset_ += bytes.size();
}

void Writer::EmitRecord(std::uint8_t opcode, const std::string& body) {
  Emit(Record(opcode, body));
}

void Writer::AddToChunk(std::uint8_t opcode, const std::string& body) {
  chunk_ += Record(opcode, body);
}

std::uint16_t Writer::AddSchema(const std::string& name,
                                const std::string& encoding,
                                const std::string& data) {
  for (const auto& s : schemas_) {
    if (s.name == name && s.encoding == encoding && s.data == data) return s.id;
  }
  if (schemas_.size() >= 0xfffe) {
    Fail("more than 65534 schemas");
    return 0;
  }
  Schema s{static_cast<std::uint16_t>(schemas_.size() + 1), name, encoding, data};
  AddToChunk(kSchema, SchemaBody(s));
  schemas_.push_back(std::move(s));
  return schemas_.back().id;
}

std::uint16_t Writer::AddChannel(std::uint16_t schema_id,
                                 const std::string& topic,
                                 const std::string& message_encoding,
                                 const KeyValues& metadata) {
  for (const auto& c : channels_) {
    if (c.schema_id == schema_id && c.topic == topic && c.message_encoding == message_encoding &&
        c.metadata == metadata) {
      return c.id;
    }
  }
  if (channels_.size() >= 0xfffe) {
    Fail("more than 65534 channels");
    return 0;
  }
  Channel c{static_cast<std::uint16_t>(channels_.size() + 1),
            schema_id,
            topic,
            message_encoding,
            metadata};
  AddToChunk(kChannel, ChannelBody(c));
  channels_.push_back(std::move(c));
  return channels_.back().id;
}

bool Writer::WriteMessage(std::uint16_t channel_id,
                          std::uint32_t sequence,
                          std::uint64_t log_time,
                          std::uint64_t publish_time,
                          const unsigned char* data,
                          std::size_t size) {
  if (closed_) return Fail("message after the file was closed");
  if (channel_id == 0 || channel_id > channels_.size()) {
    return Fail("message on channel " + std::to_string(channel_id) + ", which was never added");
  }
  Out body;
  body.U16(channel_id).U32(sequence).U64(log_time).U64(publish_time);
  chunk_index_[channel_id].emplace_back(log_time, chunk_.size());
  AddToChunk(kMessage, body.str() + std::string(reinterpret_cast<const char*>(data), size));
  chunk_start_ = chunk_has_messages_ ? std::min(chunk_start_, log_time) : log_time;
  chunk_end_ = chunk_has_messages_ ? std::max(chunk_end_, log_time) : log_time;
  start_time_ = message_count_ > 0 ? std::min(start_time_, log_time) : log_time;
  end_time_ = message_count_ > 0 ? std::max(end_time_, log_time) : log_time;
  chunk_has_messages_ = true;
  ++message_count_;
  ++channel_counts_[channel_id];
  if (chunk_.size() >= options_.chunk_bytes) return CloseChunk();
  return ok();
}

bool Writer::CloseChunk() {
  if (!chunk_.empty() && error_.empty()) {
    std::string stored = chunk_;
    if (options_.compression == Compression::kZstd) {
      stored.resize(ZSTD_compressBound(chunk_.size()));
      const std::size_t n = ZSTD_compress(
          stored.data(), stored.size(), chunk_.data(), chunk_.size(), ZSTD_CLEVEL_DEFAULT);
      if (ZSTD_isError(n)) return Fail(std::string("zstd: ") + ZSTD_getErrorName(n));
      stored.resize(n);
    }
    Out body;
    body.U64(chunk_has_messages_ ? chunk_start_ : 0)
        .U64(chunk_has_messages_ ? chunk_end_ : 0)
        .U64(chunk_.size())
        .U32(Crc(0, chunk_.data(), chunk_.size()))
        .Str(CompressionName(options_.compression))
        .U64(stored.size())
        .Raw(stored);
    ChunkIndex index{};
    index.start_time = chunk_has_messages_ ? chunk_start_ : 0;
    index.end_time = chunk_has_messages_ ? chunk_end_ : 0;
    index.offset = offset_;
    index.compressed = stored.size();
    index.uncompressed = chunk_.size();
    EmitRecord(kChunk, body.str());
    index.length = offset_ - index.offset;
    const std::uint64_t indexes_start = offset_;
    for (const auto& [channel, entries] : chunk_index_) {
      Out m;
      m.U16(channel).U32(static_cast<std::uint32_t>(entries.size() * 16));
      for (const auto& [time, at] : entries) m.U64(time).U64(at);
      index.index_offsets[channel] = offset_;
      EmitRecord(kMessageIndex, m.str());
    }
    index.index_length = offset_ - indexes_start;
    chunks_.push_back(std::move(index));
  }
  chunk_.clear();
  chunk_index_.clear();
  chunk_has_messages_ = false;
  if (error_.empty()) {
    out_.flush();
    if (!out_) Fail("write failed");
  }
  return ok();
}

bool Writer::WriteAttachment(const Attachment& a) {
  if (closed_) return Fail("attachment after the file was closed");
  if (!CloseChunk()) return false;
  Out body;
  body.U64(a.log_time)
      .U64(a.create_time)
      .Str(a.name)
      .Str(a.media_type)
      .U64(a.data.size())
      .Raw(a.data);
  const std::uint32_t crc = Crc(0, body.str().data(), body.str().size());
  body.U32(crc);
  const std::uint64_t at = offset_;
  EmitRecord(kAttachment, body.str());
  attachments_.push_back(
      {at, offset_ - at, a.log_time, a.create_time, a.data.size(), a.name, a.media_type});
  return ok();
}

bool Writer::WriteMetadata(const Metadata& m) {
  if (closed_) return Fail("metadata after the file was closed");
  if (!CloseChunk()) return false;
  Out body;
  body.Str(m.name).Map(m.values);
  const std::uint64_t at = offset_;
  EmitRecord(kMetadata, body.str());
  metadata_.push_back({at, offset_ - at, m.name});
  return ok();
}

bool Writer::Close() {
  if (closed_) return ok();
  if (!out_.is_open()) {
    closed_ = true;
    return ok();
  }
  CloseChunk();
  closed_ = true;
  Out end;
  end.U32(data_crc_);
  EmitRecord(kDataEnd, end.str());

  // The summary: each group of one opcode, remembered for its Summary Offset record.
  const std::uint64_t summary_start = offset_;
  std::uint32_t summary_crc = 0;
  std::vector<std::tuple<std::uint8_t, std::uint64_t, std::uint64_t>> groups;
  auto group = [&](std::uint8_t opcode, const std::vector<std::string>& bodies) {
    if (bodies.empty()) return;
    const std::uint64_t start = offset_;
    for (const auto& b : bodies) {
      const std::string r = Record(opcode, b);
      summary_crc = Crc(summary_crc, r.data(), r.size());
      Emit(r);
    }
    groups.emplace_back(opcode, start, offset_ - start);
  };
  std::vector<std::string> bodies;
  for (const auto& s : schemas_) bodies.push_back(SchemaBody(s));
  group(kSchema, bodies);
  bodies.clear();
  for (const auto& c : channels_) bodies.push_back(ChannelBody(c));
  group(kChannel, bodies);
  Out stats;
  stats.U64(message_count_)
      .U16(static_cast<std::uint16_t>(schemas_.size()))
      .U32(static_cast<std::uint32_t>(channels_.size()))
      .U32(static_cast<std::uint32_t>(attachments_.size()))
      .U32(static_cast<std::uint32_t>(metadata_.size()))
      .U32(static_cast<std::uint32_t>(chunks_.size()))
      .U64(start_time_)
      .U64(end_time_)
      .Map(channel_counts_);
  group(kStatistics, {stats.str()});
  bodies.clear();
  for (const auto& c : chunks_) {
    Out b;
    b.U64(c.start_time)
        .U64(c.end_time)
        .U64(c.offset)
        .U64(c.length)
        .Map(c.index_offsets)
        .U64(c.index_length)
        .Str(CompressionName(options_.compression))
        .U64(c.compressed)
        .U64(c.uncompressed);
    bodies.push_back(b.str());
  }
  group(kChunkIndex, bodies);
  bodies.clear();
  for (const auto& a : attachments_) {
    Out b;
    b.U64(a.offset)
        .U64(a.length)
        .U64(a.log_time)
        .U64(a.create_time)
        .U64(a.data_size)
        .Str(a.name)
        .Str(a.media_type);
    bodies.push_back(b.str());
  }
  group(kAttachmentIndex, bodies);
  bodies.clear();
  for (const auto& m : metadata_) {
    Out b;
    b.U64(m.offset).U64(m.length).Str(m.name);
    bodies.push_back(b.str());
  }
  group(kMetadataIndex, bodies);

  const std::uint64_t offsets_start = offset_;
  for (const auto& [opcode, start, length] : groups) {
    Out b;
    b.U8(opcode).U64(start).U64(length);
    const std::string r = Record(kSummaryOffset, b.str());
    summary_crc = Crc(summary_crc, r.data(), r.size());
    Emit(r);
  }
  Out footer;
  footer.U8(kFooter).U64(20).U64(summary_start).U64(offsets_start);
  summary_crc = Crc(summary_crc, footer.str().data(), footer.str().size());
  footer.U32(summary_crc);
  Emit(footer.str());
  Emit(std::string(kMagic, sizeof(kMagic)));
  out_.flush();
  if (!out_) Fail("write failed");
  out_.close();
  return ok();
}

// --- Reader -------------------------------------------------------------------------------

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
    if (opcode == kSchema) {
      Schema s;
      s.id = body.U16();
      s.name = body.Str();
      s.encoding = body.Str();
      s.data = body.Str();
      if (body.failed()) return Damaged(chunk_offset_, "a malformed Schema record in a chunk");
      if (s.id != 0) schemas_[s.id] = std::move(s);
    } else if (opcode == kChannel) {
      Channel c;
      c.id = body.U16();
      c.schema_id = body.U16();
      c.topic = body.Str();
      c.message_encoding = body.Str();
      c.metadata = body.StrMap();
      if (body.failed()) return Damaged(chunk_offset_, "a malformed Channel record in a chunk");
      channels_[c.id] = std::move(c);
    } else if (opcode == kMessage) {
      Message& m = item->message;
      m.channel_id = body.U16();
      m.sequence = body.U32();
      m.log_time = body.U64();
      m.publish_time = body.U64();
      if (body.failed()) return Damaged(chunk_offset_, "a malformed Message record in a chunk");
      if (channels_.count(m.channel_id) == 0) {
        ++unknown_channel_;
        continue;
      }
      const std::string data = body.Rest();
      m.data.assign(data.begin(), data.end());
      item->kind = Item::Kind::kMessage;
      item->offset = chunk_offset_;
      *got = true;
      return true;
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
      case kSchema: {
        Schema s;
        s.id = b.U16();
        s.name = b.Str();
        s.encoding = b.Str();
        s.data = b.Str();
        if (b.failed()) return Damaged(at, "a malformed Schema record");
        if (s.id != 0) schemas_[s.id] = std::move(s);
        break;
      }
      case kChannel: {
        Channel c;
        c.id = b.U16();
        c.schema_id = b.U16();
        c.topic = b.Str();
        c.message_encoding = b.Str();
        c.metadata = b.StrMap();
        if (b.failed()) return Damaged(at, "a malformed Channel record");
        channels_[c.id] = std::move(c);
        break;
      }
      case kMessage: {
        Message& m = item->message;
        m.channel_id = b.U16();
        m.sequence = b.U32();
        m.log_time = b.U64();
        m.publish_time = b.U64();
        if (b.failed()) return Damaged(at, "a malformed Message record");
        if (channels_.count(m.channel_id) == 0) {
          ++unknown_channel_;
          break;
        }
        const std::string data = b.Rest();
        m.data.assign(data.begin(), data.end());
        item->kind = Item::Kind::kMessage;
        item->offset = at;
        return true;
      }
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
