#include "reloc/evaluation/run_record.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <numeric>
#include <sstream>

namespace reloc::evaluation {

void RunRecord::AddTruth(std::uint64_t seq, const Pose2& robot_in_world) {
  truth_[seq] = robot_in_world;
}

void RunRecord::AddEstimate(const std::string& scheme, const Estimate& e) {
  if (estimates_.find(scheme) == estimates_.end()) schemes_.push_back(scheme);
  estimates_[scheme].emplace(e.stamp.seq, e);  // the first stays: a replay rewrites no history
}

ViewpointRow RunRecord::Pair(const std::string& scheme,
                             std::uint64_t seq,
                             const Estimate& e,
                             const Pose2& truth) const {
  ViewpointRow row;
  row.seq = seq;
  row.scheme = scheme;
  row.estimate = e;
  row.truth = truth;
  if (e.valid) {
    row.error_m = (e.robot_in_global.translation() - truth.translation()).norm();
    row.heading_error_rad = NormalizeAngle(e.robot_in_global.theta() - truth.theta());
  } else {
    row.error_m = std::numeric_limits<double>::infinity();
  }
  return row;
}

std::vector<ViewpointRow> RunRecord::Rows() const {
  std::vector<ViewpointRow> rows;
  for (const auto& scheme : schemes_) {
    for (const auto& [seq, e] : estimates_.at(scheme)) {
      const auto t = truth_.find(seq);
      if (t != truth_.end()) rows.push_back(Pair(scheme, seq, e, t->second));
    }
  }
  return rows;
}

std::optional<ViewpointRow> RunRecord::Latest(const std::string& scheme) const {
  const auto it = estimates_.find(scheme);
  if (it == estimates_.end()) return std::nullopt;
  for (auto e = it->second.rbegin(); e != it->second.rend(); ++e) {
    const auto t = truth_.find(e->first);
    if (t != truth_.end()) return Pair(scheme, e->first, e->second, t->second);
  }
  return std::nullopt;
}

std::vector<SchemeSummary> RunRecord::Summaries(std::uint64_t last_seq) const {
  std::vector<SchemeSummary> out;
  for (const auto& scheme : schemes_) {
    const auto& by_seq = estimates_.at(scheme);
    SchemeSummary s;
    s.scheme = scheme;
    std::vector<double> errors(last_seq + 1, std::numeric_limits<double>::infinity());
    std::vector<bool> relocated(last_seq + 1, false);
    std::vector<double> ms, generation;
    for (std::uint64_t seq = 1; seq <= last_seq; ++seq) {
      const auto t = truth_.find(seq);
      const auto e = by_seq.find(seq);
      if (t == truth_.end()) continue;
      if (e == by_seq.end()) {
        ++s.missing;
        continue;
      }
      const ViewpointRow row = Pair(scheme, seq, e->second, t->second);
      ++s.viewpoints;
      errors[seq] = row.error_m;
      relocated[seq] = e->second.state == RelocationState::kRelocated;
      ms.push_back(e->second.compute_ms);
      generation.push_back(e->second.generation_ms);
      s.pairs_total += e->second.pairs_scored;
      if (seq == last_seq) {
        s.goal_error_m = std::isfinite(row.error_m) ? row.error_m : -1.0;
        s.goal_heading_error_rad = row.heading_error_rad;
        s.final_state = e->second.state;
        s.hypotheses_final = e->second.hypotheses;
        s.features_final = e->second.features;
      }
    }
    for (std::uint64_t seq = last_seq; seq >= 1 && errors[seq] < success_m_; --seq) {
      s.relocated_at = static_cast<std::int64_t>(seq);
    }
    if (s.relocated_at > 0) {
      std::vector<double> after(errors.begin() + s.relocated_at, errors.end());
      std::sort(after.begin(), after.end());
      s.error_after_median_m = after[after.size() / 2];
      s.error_after_p90_m = after[std::min(after.size() - 1, after.size() * 9 / 10)];
      s.relocated_at_s = static_cast<double>(
                             by_seq.at(static_cast<std::uint64_t>(s.relocated_at)).stamp.stamp_ns) *
                         1e-9;
    }
    for (std::uint64_t seq = last_seq; seq >= 1 && relocated[seq]; --seq) {
      s.state_relocated_at = static_cast<std::int64_t>(seq);
    }
    if (!ms.empty()) {
      s.mean_ms = std::accumulate(ms.begin(), ms.end(), 0.0) / ms.size();
      s.mean_generation_ms =
          std::accumulate(generation.begin(), generation.end(), 0.0) / generation.size();
      std::sort(ms.begin(), ms.end());
      s.p99_ms = ms[std::min(ms.size() - 1, static_cast<std::size_t>(0.99 * ms.size()))];
    }
    out.push_back(s);
  }
  return out;
}

std::string RunRecord::CsvHeader(const std::string& prefix_header) {
  return prefix_header +
         "scheme,seq,state,valid,error_m,heading_error_rad,x_m,y_m,theta_rad,true_x_m,true_y_m,"
         "true_theta_rad,psi_x_m,psi_y_m,psi_theta_rad,best_inliers,best_scorings,hypotheses,"
         "features,new_hypotheses,pairs_scored,generation_ms,compute_ms,group_sizes,group_draws";
}

std::string RunRecord::CsvLine(const std::string& prefix, const ViewpointRow& r) {
  const auto& e = r.estimate;
  std::ostringstream out;
  out << std::setprecision(10) << prefix << r.scheme << ',' << r.seq << ',' << ToString(e.state)
      << ',' << (e.valid ? 1 : 0) << ',' << (std::isfinite(r.error_m) ? r.error_m : -1.0) << ','
      << r.heading_error_rad << ',' << e.robot_in_global.x() << ',' << e.robot_in_global.y() << ','
      << e.robot_in_global.theta() << ',' << r.truth.x() << ',' << r.truth.y() << ','
      << r.truth.theta() << ',' << e.global_from_local.x() << ',' << e.global_from_local.y() << ','
      << e.global_from_local.theta() << ',' << e.best_inliers << ',' << e.best_scorings << ','
      << e.hypotheses << ',' << e.features << ',' << e.new_hypotheses << ',' << e.pairs_scored
      << ',' << e.generation_ms << ',' << e.compute_ms << ',';
  for (std::size_t i = 0; i < e.group_sizes.size(); ++i) out << (i ? ";" : "") << e.group_sizes[i];
  out << ',';
  for (std::size_t i = 0; i < e.group_draws.size(); ++i) out << (i ? ";" : "") << e.group_draws[i];
  return out.str();
}

}  // namespace reloc::evaluation
