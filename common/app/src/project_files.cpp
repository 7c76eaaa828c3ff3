#include "reloc/app/project_files.h"

#include <filesystem>

#ifndef RELOC_SOURCE_DIR
#error "RELOC_SOURCE_DIR must name the source tree"
#endif

namespace reloc {
namespace {

std::filesystem::path ExecutableDir() {
  std::error_code error;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", error);
  return error ? std::filesystem::path() : exe.parent_path();
}

}  // namespace

std::string FindProjectFile(const std::string& share_relative, const std::string& source_relative) {
  const std::filesystem::path in_source = std::filesystem::path(RELOC_SOURCE_DIR) / source_relative;
  if (std::filesystem::exists(in_source)) return in_source.string();
  const auto beside = ExecutableDir() / ".." / "share" / "reloc" / share_relative;
  return std::filesystem::weakly_canonical(beside).string();
}

std::string DefaultScenarioPath() {
  return FindProjectFile("scenarios/paper.textproto", "scenarios/paper.textproto");
}

}  // namespace reloc
