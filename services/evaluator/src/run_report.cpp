#include "reloc/evaluation/run_report.h"

#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <stdexcept>

namespace reloc::evaluation {
namespace {

std::uint64_t MissingOf(const RunReport& report, const std::string& scheme) {
  const auto it = report.missing.find(scheme);
  return it == report.missing.end() ? 0 : it->second;
}

std::ofstream OpenForWriting(const std::string& path) {
  std::ofstream out(path);
  if (!out) throw std::runtime_error(path + ": cannot be written");
  return out;
}

}  // namespace

std::vector<SchemeSummary> OrderedSummaries(const RunRecord& record,
                                            const std::vector<std::string>& schemes,
                                            std::uint64_t viewpoints) {
  const std::vector<SchemeSummary> all = record.Summaries(viewpoints);
  std::vector<SchemeSummary> ordered;
  for (const auto& name : schemes) {
    for (const auto& s : all) {
      if (s.scheme == name) ordered.push_back(s);
    }
  }
  return ordered;
}

std::string ProgressLine(const RunRecord& record,
                         const std::vector<std::string>& schemes,
                         std::uint64_t viewpoint,
                         std::uint64_t viewpoints) {
  std::string line = fmt::format("viewpoint {}/{}", viewpoint, viewpoints);
  for (const auto& s : schemes) {
    const auto row = record.Latest(s);
    line += " | " + s + " ";
    if (!row) {
      line += "-";
    } else if (std::isfinite(row->error_m)) {
      line += fmt::format("{} {:.2f} m", ToString(row->estimate.state), row->error_m);
    } else {
      line += ToString(row->estimate.state);
    }
  }
  return line;
}

std::vector<std::string> SummaryLines(const RunReport& report) {
  std::vector<std::string> lines;
  lines.push_back(fmt::format("{} of run {:016x}: scenario '{}', seed {}, change ratio {}{}",
                              report.complete ? "summary" : "partial summary",
                              report.run_id,
                              report.scenario,
                              report.seed,
                              report.change_ratio,
                              report.announced_viewpoints > report.viewpoints
                                  ? fmt::format("; ended by the source after viewpoint {} of {}",
                                                report.viewpoints,
                                                report.announced_viewpoints)
                                  : std::string()));
  lines.push_back(fmt::format("{:>16} {:>12} {:>13} {:>16} {:>16} {:>9} {:>9} {:>11} {:>8}",
                              "scheme",
                              "goal error",
                              "under 2 m at",
                              "relocated state",
                              "final state",
                              "mean ms",
                              "p99 ms",
                              "hypotheses",
                              "missing"));
  for (const auto& s : report.schemes) {
    lines.push_back(
        fmt::format("{:>16} {:>12} {:>13} {:>16} {:>16} {:>9.3f} {:>9.3f} {:>11} {:>8}",
                    s.scheme,
                    s.goal_error_m >= 0 ? fmt::format("{:.3f} m", s.goal_error_m) : "none",
                    s.relocated_at > 0 ? std::to_string(s.relocated_at) : "never",
                    s.state_relocated_at > 0 ? std::to_string(s.state_relocated_at) : "never",
                    ToString(s.final_state),
                    s.mean_ms,
                    s.p99_ms,
                    s.hypotheses_final,
                    MissingOf(report, s.scheme)));
  }
  return lines;
}

void WriteRunRecord(const std::string& dir, const RunReport& report, const RunRecord& record) {
  std::filesystem::create_directories(dir);
  std::ofstream csv = OpenForWriting(dir + "/viewpoints.csv");
  std::ostringstream prefix;
  prefix << report.change_ratio << ',' << report.seed << ',';
  csv << RunRecord::CsvHeader("change_ratio,seed,") << '\n';
  for (const auto& row : record.Rows()) csv << RunRecord::CsvLine(prefix.str(), row) << '\n';
  std::ofstream json = OpenForWriting(dir + "/summary.json");
  json << std::setprecision(10) << "{\"complete\": " << (report.complete ? "true" : "false")
       << ", \"scenario\": \"" << report.scenario << "\", \"seed\": " << report.seed
       << ", \"change_ratio\": " << report.change_ratio << ", \"viewpoints\": " << report.viewpoints
       << ", \"announced_viewpoints\": " << report.announced_viewpoints
       << ", \"truth_missing\": " << report.truth_missing << ", \"schemes\": {";
  bool first = true;
  for (const auto& s : report.schemes) {
    json << (first ? "" : ", ") << "\"" << s.scheme << "\": {\"goal_error_m\": " << s.goal_error_m
         << ", \"goal_heading_error_rad\": " << s.goal_heading_error_rad
         << ", \"relocated_at_viewpoint\": " << s.relocated_at
         << ", \"state_relocated_at_viewpoint\": " << s.state_relocated_at
         << ", \"final_state\": \"" << ToString(s.final_state)
         << "\", \"mean_ransac_ms\": " << s.mean_ms << ", \"p99_ransac_ms\": " << s.p99_ms
         << ", \"hypotheses_final\": " << s.hypotheses_final << ", \"viewpoints\": " << s.viewpoints
         << ", \"missing\": " << MissingOf(report, s.scheme) << "}";
    first = false;
  }
  json << "}}\n";
  if (!csv.flush() || !json.flush()) throw std::runtime_error(dir + ": the record is incomplete");
}

}  // namespace reloc::evaluation
