#include "reloc/node/sample_file.h"

#include <array>
#include <cstring>
#include <filesystem>
#include <sstream>

namespace reloc::dds {
namespace {

constexpr std::array<char, 8> kMagic = {'R', 'E', 'L', 'O', 'C', 'S', 'F', '1'};

void PutU32(std::ofstream& out, std::uint32_t v) {
  const unsigned char b[4] = {static_cast<unsigned char>(v),
                              static_cast<unsigned char>(v >> 8),
                              static_cast<unsigned char>(v >> 16),
                              static_cast<unsigned char>(v >> 24)};
  out.write(reinterpret_cast<const char*>(b), 4);
}

std::uint32_t GetU32(const unsigned char* b) {
  return static_cast<std::uint32_t>(b[0]) | static_cast<std::uint32_t>(b[1]) << 8 |
         static_cast<std::uint32_t>(b[2]) << 16 | static_cast<std::uint32_t>(b[3]) << 24;
}

}  // namespace

SampleFileWriter::SampleFileWriter(const std::string& path, bool append) : path_(path) {
  std::uint64_t keep = 0;
  if (append && std::filesystem::exists(path)) {
    SampleFileReader reader(path);
    if (reader.ok()) {
      SampleRecord record;
      while (reader.Next(&record)) {
      }
      keep = reader.good_bytes();
    }
  }
  if (keep > 0) {
    std::error_code ec;
    std::filesystem::resize_file(path, keep, ec);
    if (ec) {
      error_ = path + ": cannot cut back to its last whole record: " + ec.message();
      return;
    }
    out_.open(path, std::ios::binary | std::ios::app);
  } else {
    out_.open(path, std::ios::binary | std::ios::trunc);
    out_.write(kMagic.data(), kMagic.size());
  }
  if (!out_) error_ = path + ": cannot open for writing";
}

bool SampleFileWriter::WriteRecord(std::uint32_t tag,
                                   const unsigned char* data,
                                   std::uint32_t size) {
  if (!out_) return false;
  PutU32(out_, tag);
  PutU32(out_, size);
  out_.write(reinterpret_cast<const char*>(data), size);
  if (!out_) error_ = path_ + ": write failed";
  return out_.good();
}

bool SampleFileWriter::Flush() {
  out_.flush();
  if (!out_) error_ = path_ + ": write failed";
  return out_.good();
}

SampleFileReader::SampleFileReader(const std::string& path) : path_(path) {
  in_.open(path, std::ios::binary);
  if (!in_) {
    error_ = path + ": cannot open";
    return;
  }
  std::error_code ec;
  size_ = std::filesystem::file_size(path, ec);
  std::array<char, 8> magic{};
  in_.read(magic.data(), magic.size());
  if (!in_ || magic != kMagic) {
    error_ = path + ": not a sample file (no RELOCSF1 magic at offset 0)";
    return;
  }
  good_ = kMagic.size();
  ok_ = true;
}

bool SampleFileReader::Next(SampleRecord* record) {
  if (!ok_) return false;
  if (good_ == size_) return false;  // a clean end
  auto damaged = [&](const std::string& what) {
    std::ostringstream m;
    m << path_ << ": " << what << " at offset " << good_ << " (" << size_ - good_
      << " bytes after the last whole record ignored)";
    error_ = m.str();
    ok_ = false;
    return false;
  };
  unsigned char head[8];
  if (size_ - good_ < sizeof(head) || !in_.read(reinterpret_cast<char*>(head), sizeof(head))) {
    return damaged("record header cut short");
  }
  const std::uint32_t size = GetU32(head + 4);
  if (size > kMaxSampleRecordBytes)
    return damaged("record size " + std::to_string(size) + " implausible");
  if (size_ - good_ - sizeof(head) < size) return damaged("record cut short");
  record->tag = GetU32(head);
  record->offset = good_;
  record->bytes.resize(size);
  if (!in_.read(reinterpret_cast<char*>(record->bytes.data()), size)) {
    return damaged("read failed");
  }
  good_ += sizeof(head) + size;
  return true;
}

}  // namespace reloc::dds
