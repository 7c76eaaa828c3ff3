#include "reloc/common/text_proto.h"

#include <google/protobuf/text_format.h>

#include <fstream>

#include "located_errors.h"
#include "reloc/common/config_error.h"

namespace reloc {

void ParseTextProto(const std::string& text,
                    const std::string& source_name,
                    const std::string& what,
                    google::protobuf::Message* out) {
  internal::LocatedErrors errors(source_name);
  google::protobuf::TextFormat::Parser parser;
  parser.RecordErrorsTo(&errors);
  if (!parser.ParseFromString(text, out)) {
    throw ConfigError("cannot parse " + what + ":\n" + errors.str());
  }
}

std::string ReadTextFile(const std::string& path, const std::string& what, std::size_t max_bytes) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(path + ": cannot open " + what + " file");
  in.seekg(0, std::ios::end);
  const auto size = static_cast<std::size_t>(in.tellg());
  if (size > max_bytes) {
    throw ConfigError(path + ": " + what + " file is " + std::to_string(size) +
                      " bytes, more than the " + std::to_string(max_bytes >> 20) + " MiB allowed");
  }
  in.seekg(0);
  std::string text(size, '\0');
  in.read(text.data(), static_cast<std::streamsize>(size));
  if (!in) throw ConfigError(path + ": cannot read " + what + " file");
  return text;
}

}  // namespace reloc
