#include <zstd.h>

#include <algorithm>
#include <tuple>
#include <vector>

#include "mcap_format.h"
#include "reloc/common/mcap.h"

namespace reloc::mcap {

using namespace format;  // NOLINT(google-build-using-namespace): the format's own helpers

const char* CompressionName(Compression c) { return c == Compression::kZstd ? "zstd" : ""; }

std::optional<Compression> ParseCompression(const std::string& name) {
  if (name.empty() || name == "none") return Compression::kNone;
  if (name == "zstd") return Compression::kZstd;
  return std::nullopt;
}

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

}  // namespace reloc::mcap
