#pragma once
// A file of typed DDS samples in their serialized form (the payload a DataWriter sends: the
// 4-byte encapsulation header, then CDR), one record after another. The evaluator's journal is
// one. Layout, little-endian:
//   "RELOCSF1"                          8-byte magic
//   { u32 tag, u32 size, size bytes }*  records; `tag` is the writer's (which topic or type)
// A record cut short (a process killed mid-write, a truncated copy) ends the readable part: the
// reader stops there and names the offset, and a writer reopened for appending cuts the file back
// to its last whole record first, so nothing already read is lost and nothing damaged is kept.

#include <fastdds/rtps/common/SerializedPayload.h>

#include <cstdint>
#include <fstream>
#include <string>
#include <vector>

namespace reloc::dds {

// A sample as a DataWriter sends it (the encapsulation header, then CDR) into *payload; false
// when it does not serialize. SampleFileReader::Decode is the way back.
template <class PubSubType>
bool SerializeSample(const typename PubSubType::type& sample,
                     eprosima::fastrtps::rtps::SerializedPayload_t* payload) {
  PubSubType type;
  auto* data = const_cast<typename PubSubType::type*>(&sample);
  payload->reserve(type.getSerializedSizeProvider(data)());
  return type.serialize(data, payload);
}

struct SampleRecord {
  std::uint32_t tag = 0;
  std::uint64_t offset = 0;  // of the record's first byte in the file
  std::vector<unsigned char> bytes;
};

class SampleFileWriter {
 public:
  // Creates (or truncates) `path`; with append, continues an existing file after its last whole
  // record (a file that does not start with the magic is started over). ok() tells whether the
  // file is open; error() says why not.
  SampleFileWriter(const std::string& path, bool append);
  bool ok() const { return out_.good(); }
  const std::string& error() const { return error_; }

  template <class PubSubType>
  bool Write(std::uint32_t tag, const typename PubSubType::type& sample) {
    eprosima::fastrtps::rtps::SerializedPayload_t payload;
    if (!SerializeSample<PubSubType>(sample, &payload)) return false;
    return WriteRecord(tag, payload.data, payload.length);
  }
  bool WriteRecord(std::uint32_t tag, const unsigned char* data, std::uint32_t size);
  // Hands what was written to the kernel (it survives the process, not the machine).
  bool Flush();

 private:
  std::ofstream out_;
  std::string path_;
  std::string error_;
};

class SampleFileReader {
 public:
  // Opens `path`; ok() false (error() says why) when it cannot be read or is not a sample file.
  explicit SampleFileReader(const std::string& path);
  bool ok() const { return ok_; }
  // The next whole record; false at the end of the file or at damage (then error() names the
  // offset; at a clean end error() is empty).
  bool Next(SampleRecord* record);
  const std::string& error() const { return error_; }
  // The offset just past the last whole record read.
  std::uint64_t good_bytes() const { return good_; }

  // Deserializes a record as PubSubType's sample; false when its bytes are not one.
  template <class PubSubType>
  static bool Decode(const SampleRecord& record, typename PubSubType::type* sample) {
    PubSubType type;
    eprosima::fastrtps::rtps::SerializedPayload_t payload(
        static_cast<std::uint32_t>(record.bytes.size()));
    std::copy(record.bytes.begin(), record.bytes.end(), payload.data);
    payload.length = static_cast<std::uint32_t>(record.bytes.size());
    try {
      return type.deserialize(&payload, sample);
    } catch (...) {  // Fast CDR throws on a sequence running past the buffer
      return false;
    }
  }

 private:
  std::ifstream in_;
  std::string path_;
  std::string error_;
  std::uint64_t size_ = 0;
  std::uint64_t good_ = 0;
  bool ok_ = false;
};

// The largest record a reader accepts (a size field beyond it is damage, not a sample).
inline constexpr std::uint32_t kMaxSampleRecordBytes = 64u << 20;

}  // namespace reloc::dds
