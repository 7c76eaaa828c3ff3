// Fuzz target: the MR.CLAM readers and the dataset player's viewpoint cutting
// (services/dataset-player). The input is the five files of robot 1, separated by NUL bytes, in
// this order: Barcodes.dat, Landmark_Groundtruth.dat, Robot1_Odometry.dat,
// Robot1_Measurement.dat, Robot1_Groundtruth.dat (a missing part is an empty file). They are
// written to a scratch folder and read by the real readers; a malformed file must be a
// ConfigError, and data that reads must play to its last viewpoint under the MR.CLAM scenario.
#include <unistd.h>

#include <array>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "reloc/common/scenario.h"
#include "reloc/dataset/dataset_source.h"

namespace {

const std::array<const char*, 5> kFiles = {"Barcodes.dat",
                                           "Landmark_Groundtruth.dat",
                                           "Robot1_Odometry.dat",
                                           "Robot1_Measurement.dat",
                                           "Robot1_Groundtruth.dat"};

struct Scratch {
  Scratch() {
    const char* tmp = std::getenv("TMPDIR");
    std::string pattern = std::string(tmp && *tmp ? tmp : "/tmp") + "/reloc-mrclam-fuzz-XXXXXX";
    if (mkdtemp(pattern.data()) == nullptr) std::abort();
    directory = pattern;
    scenario =
        reloc::LoadScenario(std::string(RELOC_SOURCE_DIR) + "/scenarios/mrclam6-robot1.textproto");
  }
  ~Scratch() {
    std::error_code ignored;
    std::filesystem::remove_all(directory, ignored);
  }
  std::string directory;
  reloc::config::Scenario scenario;
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static Scratch scratch;
  const std::string input(reinterpret_cast<const char*>(data), size);
  std::size_t begin = 0;
  for (const char* name : kFiles) {
    const std::size_t end = std::min(input.find('\0', begin), input.size());
    std::ofstream(scratch.directory + "/" + name, std::ios::binary | std::ios::trunc)
        << input.substr(begin, end - begin);
    begin = std::min(end + 1, input.size());
  }
  try {
    reloc::dataset::DatasetSource source(scratch.scenario, scratch.directory, 1);
    (void)source.global_map();
    for (std::uint32_t i = 0; i < source.viewpoint_count(); ++i) (void)source.Next();
  } catch (const reloc::ConfigError&) {
  }
  return 0;
}
