// Fuzz target: the recording reader (reloc/node/recording.h) and under it the MCAP reader
// (reloc/common/mcap.h) and the sample-file reader (reloc/node/sample_file.h), on a file of
// arbitrary bytes. A file that is not a recording must
// be a ConfigError; a damaged one must be read up to its damage; nothing may crash or hold more
// memory than the file's size calls for.
#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

#include "reloc/common/config_error.h"
#include "reloc/node/recording.h"

namespace {

struct Scratch {
  Scratch() {
    const char* tmp = std::getenv("TMPDIR");
    path = std::string(tmp && *tmp ? tmp : "/tmp") + "/reloc-recording-fuzz-" +
           std::to_string(getpid()) + ".relocrec";
  }
  ~Scratch() { std::remove(path.c_str()); }
  std::string path;
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static Scratch scratch;
  std::ofstream(scratch.path, std::ios::binary | std::ios::trunc)
      .write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  try {
    const auto recording = reloc::dds::ReadRecording(scratch.path);
    if (recording.records == 0) __builtin_trap();  // a recording has its format record
  } catch (const reloc::ConfigError&) {
  }
  return 0;
}
