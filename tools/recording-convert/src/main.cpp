// recording-convert: turns a recording in the older sample-file format (.relocrec, what the
// recorder wrote before MCAP) into an MCAP recording, as the recorder writes it today
// (docs/recording.md). No DDS: it reads one file and writes another.
#include <spdlog/spdlog.h>

#include <filesystem>

#include "reloc/app/cli.h"
#include "reloc/app/logging.h"
#include "reloc/node/recording.h"

int main(int argc, char** argv) {
  CLI::App app{"recording-convert: an older recording (.relocrec) to MCAP"};
  std::string in, out, compression = "zstd";
  std::size_t chunk_kib = 1024;
  app.add_option("input", in, "The .relocrec recording")->required()->check(CLI::ExistingFile);
  app.add_option("output", out, "The MCAP file to write (default: the input's name, .mcap)");
  app.add_option("--compression", compression, "Chunk compression")
      ->check(CLI::IsMember({"zstd", "none"}))
      ->capture_default_str();
  app.add_option("--chunk-kib", chunk_kib, "Chunk size, KiB before compression")
      ->check(CLI::Range(std::size_t{1}, std::size_t{1} << 20))
      ->capture_default_str();
  return reloc::RunMain("recording-convert", app, argc, argv, [&] {
    reloc::SetupLogging("recording-convert", "info");
    if (out.empty()) out = std::filesystem::path(in).replace_extension(".mcap").string();
    reloc::mcap::WriterOptions options;
    options.library = "reloc recording-convert";
    options.compression = *reloc::mcap::ParseCompression(compression);
    options.chunk_bytes = chunk_kib * 1024;
    const auto report = reloc::dds::ConvertToMcap(in, out, options);
    spdlog::info(
        "{}: {} samples from {}{}{}{}",
        out,
        report.samples,
        in,
        report.undecodable ? fmt::format(", {} undecodable left out", report.undecodable) : "",
        report.unknown_tags ? fmt::format(", {} of unknown tags left out", report.unknown_tags)
                            : "",
        report.damage.empty() ? "" : " (read up to its damage: " + report.damage + ")");
    return 0;
  });
}
