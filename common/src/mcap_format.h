#pragma once
// The MCAP wire format shared by the writer (mcap_writer.cpp) and the reader (mcap_reader.cpp):
// record opcodes, the spec's little-endian types, CRC32 (zlib) and the reader's limits.
// Internal to reloc::mcap (common/src), not installed.

#include <zlib.h>

#include <cstdint>
#include <string>
#include <utility>

#include "reloc/common/mcap.h"

namespace reloc::mcap::format {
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

inline std::uint32_t Crc(std::uint32_t crc, const void* data, std::size_t size) {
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

inline std::string Record(std::uint8_t opcode, const std::string& body) {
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

inline std::string SchemaBody(const Schema& s) {
  Out b;
  b.U16(s.id).Str(s.name).Str(s.encoding).Str(s.data);
  return b.str();
}

inline std::string ChannelBody(const Channel& c) {
  Out b;
  b.U16(c.id).U16(c.schema_id).Str(c.topic).Str(c.message_encoding).Map(c.metadata);
  return b.str();
}

}  // namespace reloc::mcap::format
