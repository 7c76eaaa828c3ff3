#pragma once
// The IDL sources of the topic types (idl/*.idl), compiled in (idl/CMakeLists.txt), as schemas
// for readers that decode CDR without this project's generated code (an MCAP recording's
// "omgidl" schemas, a Foxglove client).

#include <map>
#include <string>

namespace reloc::msg {
// By file name ("LocalMap.idl"): the file's text as it is in idl/.
const std::map<std::string, std::string>& IdlSources();
}  // namespace reloc::msg

namespace reloc::dds {

// The IDL of `file` as one self-contained text: what it includes first (each file once, in
// include order), then the file, without preprocessor lines (#include, include guards), which
// OMG IDL readers such as Foxglove's do not take. Throws std::out_of_range for a file that is not
// one of idl/.
std::string IdlSchema(const std::string& file);

}  // namespace reloc::dds
