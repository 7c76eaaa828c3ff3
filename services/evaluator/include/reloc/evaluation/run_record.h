#pragma once
// The evaluation of one run: ground truth paired with each relocator's estimate per viewpoint
// (position and heading error, relocation state, cost), and per scheme the figures the paper
// reports. The evaluator service and reloc-eval (in-process) share it, so both layouts give the
// same numbers from the same estimates.
//
// Definitions: error = |robot_in_global - true robot| (infinite while no hypothesis); goal error =
// the error at the run's last viewpoint; relocated at = the first viewpoint from which the error
// stays under success_m (2 m) to the end (-1: never), and the error's median and p90 from there on
// (position after relocation); state relocated at = the same for the
// state `relocated`; missing = viewpoints with truth but no estimate of that scheme.

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "reloc/common/estimate.h"
#include "reloc/common/se2.h"

namespace reloc::evaluation {

struct ViewpointRow {
  std::uint64_t seq = 0;
  std::string scheme;
  Estimate estimate;
  Pose2 truth;
  double error_m = 0.0;  // infinity while the estimate is not valid
  double heading_error_rad = 0.0;
};

struct SchemeSummary {
  std::string scheme;
  std::uint64_t viewpoints = 0;  // estimates paired with truth
  std::uint64_t missing = 0;
  double goal_error_m = -1.0;  // -1: no valid estimate at the last viewpoint
  double goal_heading_error_rad = 0.0;
  std::int64_t relocated_at = -1;
  double relocated_at_s = -1.0;  // the relocated_at viewpoint's time from the run's start
  // The position error over the viewpoints from relocated_at to the end (-1: never relocated).
  double error_after_median_m = -1.0, error_after_p90_m = -1.0;
  std::int64_t state_relocated_at = -1;
  RelocationState final_state = RelocationState::kWaitingForMap;
  double mean_ms = 0.0, p99_ms = 0.0, mean_generation_ms = 0.0;
  std::uint64_t hypotheses_final = 0, features_final = 0, pairs_total = 0;
};

class RunRecord {
 public:
  explicit RunRecord(double success_m = 2.0) : success_m_(success_m) {}

  void AddTruth(std::uint64_t seq, const Pose2& robot_in_world);
  // Pairs with the truth of its viewpoint, now or when that arrives. A second estimate of the
  // same scheme and viewpoint (a restarted relocator repeats a few) is ignored: the first stays.
  void AddEstimate(const std::string& scheme, const Estimate& estimate);

  // Rows paired so far, by scheme (in first-seen order) then viewpoint.
  std::vector<ViewpointRow> Rows() const;
  // The newest paired row of a scheme (none yet: std::nullopt).
  std::optional<ViewpointRow> Latest(const std::string& scheme) const;
  const std::vector<std::string>& schemes() const { return schemes_; }
  // Per scheme, over viewpoints 1..last_seq (the run's viewpoint count).
  std::vector<SchemeSummary> Summaries(std::uint64_t last_seq) const;

  // CSV of the rows: `prefix_header` / `prefix` (e.g. "change_ratio,seed," / "0.5,1,") lead
  // every line.
  static std::string CsvHeader(const std::string& prefix_header);
  static std::string CsvLine(const std::string& prefix, const ViewpointRow& row);

 private:
  double success_m_;
  std::map<std::uint64_t, Pose2> truth_;
  std::vector<std::string> schemes_;
  std::map<std::string, std::map<std::uint64_t, Estimate>> estimates_;
  ViewpointRow Pair(const std::string& scheme,
                    std::uint64_t seq,
                    const Estimate& e,
                    const Pose2& truth) const;
};

}  // namespace reloc::evaluation
