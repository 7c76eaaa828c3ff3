#pragma once
// Reading protobuf text-format files (scenarios, pipeline descriptions) with errors that name the
// file position, like a compiler's.

#include <google/protobuf/message.h>

#include <cstddef>
#include <string>

namespace reloc {

// Parses `text` into `out`. Throws ConfigError "cannot parse WHAT:" followed by every error as
// "SOURCE:LINE:COLUMN: error: ...".
void ParseTextProto(const std::string& text,
                    const std::string& source_name,
                    const std::string& what,
                    google::protobuf::Message* out);

// The whole file. Throws ConfigError naming `path` and `what` when it cannot be opened or read,
// or is larger than max_bytes.
std::string ReadTextFile(const std::string& path, const std::string& what, std::size_t max_bytes);

}  // namespace reloc
