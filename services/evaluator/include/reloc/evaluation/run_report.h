#pragma once
// What the evaluator reports at the end of a run: the summary table (a line per scheme, in the
// order asked for) and the record files DIR/viewpoints.csv (RunRecord's rows) and
// DIR/summary.json.

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "reloc/evaluation/run_record.h"

namespace reloc::evaluation {

struct RunReport {
  bool complete = false;  // every viewpoint recorded
  std::uint64_t run_id = 0;
  std::string scenario;
  std::uint64_t seed = 0;
  double change_ratio = 0.0;
  std::uint64_t viewpoints = 0;
  // As the run's first run_info said: more than `viewpoints` for a robot that the source ended
  // early (its finished run_info gave fewer).
  std::uint64_t announced_viewpoints = 0;
  std::uint64_t truth_missing = 0;
  std::vector<SchemeSummary> schemes;  // in the order asked for; a scheme never heard of: absent
  std::map<std::string, std::uint64_t> missing;  // per scheme: estimates that never arrived
};

// `record`'s summaries over the run's viewpoints, in the order of `schemes` (those without an
// estimate left out).
std::vector<SchemeSummary> OrderedSummaries(const RunRecord& record,
                                            const std::vector<std::string>& schemes,
                                            std::uint64_t viewpoints);

// The live progress line: "viewpoint 25/400 | hybrid candidate 0.12 m | ...", each scheme's newest
// paired row.
std::string ProgressLine(const RunRecord& record,
                         const std::vector<std::string>& schemes,
                         std::uint64_t viewpoint,
                         std::uint64_t viewpoints);

// The summary: a heading line, a column header and a line per scheme.
std::vector<std::string> SummaryLines(const RunReport& report);

// Writes DIR/viewpoints.csv and DIR/summary.json (creating DIR); throws std::runtime_error when a
// file cannot be written.
void WriteRunRecord(const std::string& dir, const RunReport& report, const RunRecord& record);

}  // namespace reloc::evaluation
