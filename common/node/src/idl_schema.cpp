#include "reloc/node/idl_schema.h"

#include <set>
#include <sstream>
#include <stdexcept>

namespace reloc::dds {
namespace {

void Append(const std::string& file, std::set<std::string>* done, std::string* out) {
  if (!done->insert(file).second) return;
  const auto& sources = msg::IdlSources();
  const auto it = sources.find(file);
  if (it == sources.end()) throw std::out_of_range("no IDL source " + file);
  std::istringstream lines(it->second);
  std::string body;
  for (std::string line; std::getline(lines, line);) {
    const auto first = line.find_first_not_of(" \t");
    if (first != std::string::npos && line[first] == '#') {
      const auto open = line.find('"');
      const auto close = line.rfind('"');
      if (line.compare(first, 8, "#include") == 0 && open != std::string::npos && close > open) {
        Append(line.substr(open + 1, close - open - 1), done, out);
      }
      continue;
    }
    body += line + "\n";
  }
  *out += body;
}

}  // namespace

std::string IdlSchema(const std::string& file) {
  std::set<std::string> done;
  std::string out;
  Append(file, &done, &out);
  return out;
}

}  // namespace reloc::dds
