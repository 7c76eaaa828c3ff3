#include "reloc/seif/rigidity.h"

#include <algorithm>
#include <cmath>

namespace reloc::seif {

void PairRigidity::Observe(const std::vector<std::pair<int, Eigen::Vector2d>>& seen, double t_s) {
  if (!std::isfinite(t_s)) return;
  std::vector<std::pair<int, Eigen::Vector2d>> points;
  points.reserve(seen.size());
  for (const auto& landmark : seen) {
    const int k = landmark.first;
    const bool listed =
        std::any_of(points.begin(), points.end(), [k](const auto& q) { return q.first == k; });
    if (!listed && landmark.second.allFinite()) points.push_back(landmark);
  }
  for (std::size_t i = 0; i < points.size(); ++i) {
    for (std::size_t j = i + 1; j < points.size(); ++j) {
      const int a = std::min(points[i].first, points[j].first);
      const int b = std::max(points[i].first, points[j].first);
      if (a < 0) continue;  // not a landmark index
      Pair& pair = Find(a, b);
      if (pair.n > 0 && t_s - pair.last_t > options_.gap_s) {
        SetVerdict(a, b, &pair, -1);  // a new episode: what held then says little now
        pair = Pair{};
      }
      if (pair.n == 0) pair.t0 = t_s;
      const double t = t_s - pair.t0;
      const double d = (points[i].second - points[j].second).norm();
      ++pair.n;
      pair.last_t = t_s;
      pair.sum_t += t;
      pair.sum_tt += t * t;
      pair.sum_d += d;
      pair.sum_td += t * d;
      pair.sum_dd += d * d;
      if (t >= options_.min_span_s && pair.n >= kMinSamples) SetVerdict(a, b, &pair, Judge(pair));
    }
  }
}

PairRigidity::Pair& PairRigidity::Find(int a, int b) {
  if (partners_.size() <= static_cast<std::size_t>(a)) partners_.resize(a + 1);
  std::vector<Partner>& row = partners_[a];
  for (Partner& p : row) {
    if (p.other == b) return p.pair;
  }
  ++pair_count_;
  row.push_back(Partner{b, Pair{}});
  return row.back().pair;
}

int PairRigidity::Judge(const Pair& pair) const {
  const double n = pair.n;
  const double sxx = pair.sum_tt - pair.sum_t * pair.sum_t / n;
  if (!(sxx > 0.0)) return pair.verdict;
  const double sxy = pair.sum_td - pair.sum_t * pair.sum_d / n;
  const double syy = pair.sum_dd - pair.sum_d * pair.sum_d / n;
  const double slope = sxy / sxx;
  const double scatter2 = std::max((syy - slope * sxy) / (n - 2.0), kMinScatterM * kMinScatterM);
  const double z = std::abs(slope) / std::sqrt(scatter2 / sxx);
  return z > options_.z && std::abs(slope) > options_.speed_mps ? 1 : 0;
}

void PairRigidity::SetVerdict(int a, int b, Pair* pair, int verdict) {
  if (verdict == pair->verdict) return;
  if (tallies_.size() <= static_cast<std::size_t>(b)) tallies_.resize(b + 1);
  for (const int k : {a, b}) {
    Tally& tally = tallies_[k];
    if (pair->verdict == 0) --tally.held;
    if (pair->verdict == 1) --tally.drifted;
    if (verdict == 0) ++tally.held;
    if (verdict == 1) ++tally.drifted;
  }
  pair->verdict = verdict;
}

PairRigidity::Tally PairRigidity::Votes(int k) const {
  return k >= 0 && static_cast<std::size_t>(k) < tallies_.size() ? tallies_[k] : Tally{};
}

bool PairRigidity::Confirmed(int k) const {
  const Tally tally = Votes(k);
  return tally.held > tally.drifted;
}

}  // namespace reloc::seif
