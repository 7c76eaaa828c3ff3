// Incremental RANSAC, preference: the rules that rank hypotheses (Wilson, significance, the
// paper's ratio), the hybrid's groups and their draws.
#include <algorithm>
#include <cmath>
#include <limits>

#include "reloc/relocator/incremental_ransac.h"
#include "reloc/relocator/rigid_fit.h"

namespace reloc::relocator {

std::vector<std::uint32_t> PlanGroupDraws(const std::vector<std::uint32_t>& group_sizes,
                                          double exponent,
                                          std::uint32_t total) {
  const std::size_t g = group_sizes.size();
  std::vector<std::uint32_t> draws(g, 0);
  std::vector<double> weight(g, 0.0);
  std::size_t nonempty = 0;
  std::size_t top = 0;  // the highest non-empty group
  for (std::size_t i = 0; i < g; ++i) {
    if (group_sizes[i] > 0) {
      ++nonempty;
      top = i;
    }
  }
  for (std::size_t i = 0; i < g; ++i) {
    // 2^(m i) relative to the highest non-empty group's, so that no weight overflows (alpha
    // absorbs the scale); a weight that underflows to 0 still gets its one draw below.
    weight[i] = group_sizes[i] * std::pow(2.0, exponent * (static_cast<double>(i) - top));
  }
  if (nonempty == 0 || total == 0) return draws;
  if (nonempty >= total) {
    std::uint32_t left = total;
    for (std::size_t i = g; i-- > 0 && left > 0;) {
      if (group_sizes[i] > 0) {
        draws[i] = 1;
        --left;
      }
    }
    return draws;
  }
  auto sum_at = [&](double alpha) {
    double sum = 0.0;
    for (std::size_t i = 0; i < g; ++i) sum += std::ceil(alpha * weight[i]);
    return sum;
  };
  // The largest alpha with sum <= total: sum is non-decreasing in alpha; bisection.
  double lo = 0.0;
  double hi = 1.0;
  while (sum_at(hi) <= total) hi *= 2.0;
  for (int it = 0; it < 200 && hi - lo > 1e-15 * hi; ++it) {
    const double mid = 0.5 * (lo + hi);
    (sum_at(mid) <= total ? lo : hi) = mid;
  }
  std::uint32_t assigned = 0;
  for (std::size_t i = 0; i < g; ++i) {
    const double ceiling = std::ceil(lo * weight[i]);
    draws[i] = weight[i] > 0.0 && ceiling < total ? static_cast<std::uint32_t>(ceiling)
               : weight[i] > 0.0                  ? total
                                                  : 0;
    draws[i] = std::max<std::uint32_t>(draws[i], group_sizes[i] > 0 ? 1 : 0);
    assigned += draws[i];
  }
  while (assigned < total) {
    // The group whose ceil steps up first as alpha grows: least draws / weight; ties higher.
    std::size_t next = g;
    double next_alpha = std::numeric_limits<double>::infinity();
    for (std::size_t i = g; i-- > 0;) {
      if (weight[i] <= 0.0) continue;
      const double alpha = draws[i] / weight[i];
      if (alpha < next_alpha) {
        next_alpha = alpha;
        next = i;
      }
    }
    if (next == g) next = top;  // every weight underflowed: the top group takes the rest
    ++draws[next];
    ++assigned;
  }
  while (assigned > total) {  // only if rounding pushed past (never in exact arithmetic)
    std::size_t most = 0;
    for (std::size_t i = 1; i < g; ++i) {
      if (draws[i] > draws[most]) most = i;
    }
    --draws[most];
    --assigned;
  }
  return draws;
}

double WilsonLowerBound(std::uint32_t s, std::uint32_t q, double z) {
  if (q == 0) return 0.0;
  const double n = q;
  const double p = s / n;
  const double z2 = z * z;
  const double centre = p + z2 / (2.0 * n);
  const double spread = z * std::sqrt(p * (1.0 - p) / n + z2 / (4.0 * n * n));
  return std::max(0.0, (centre - spread) / (1.0 + z2 / n));
}

double ChanceSurprise(std::uint32_t s, std::uint32_t q, double p0) {
  if (q == 0 || !(p0 > 0.0 && p0 < 1.0)) return 0.0;
  const double p = static_cast<double>(s) / q;
  if (p <= p0) return 0.0;
  // q KL(p || p0), with 0 log 0 = 0.
  double kl = p * std::log(p / p0);
  if (p < 1.0) kl += (1.0 - p) * std::log((1.0 - p) / (1.0 - p0));
  return q * kl;
}

double IncrementalRansac::Preference(std::uint32_t s, std::uint32_t q) const {
  if (q == 0) return 0.0;
  switch (options_.preference()) {
    case config::Relocator::RATIO:
      return static_cast<double>(s) / q;
    case config::Relocator::SIGNIFICANCE:
      return ChanceSurprise(s, q, index_->chance_rate);
    case config::Relocator::WILSON:
      break;
  }
  return WilsonLowerBound(s, q, options_.wilson_z());
}

int IncrementalRansac::GroupOf(double ratio) const {
  const int g = static_cast<int>(groups_.size());
  return std::clamp(static_cast<int>(std::floor(g * ratio)), 0, g - 1);
}

void IncrementalRansac::Regroup() {
  for (const std::uint32_t index : touched_) {
    Hypothesis& h = hyps_[index];
    is_touched_[index] = false;
    h.preference = Preference(h.inliers, h.scorings);
    // The paper's groups: floor(k r_h) of the raw ratio, whatever the preference rule.
    const int group = GroupOf(static_cast<double>(h.inliers) / h.scorings);
    if (group == h.group) continue;
    auto& from = groups_[h.group];
    from[h.group_pos] = from.back();
    hyps_[from[h.group_pos]].group_pos = h.group_pos;
    from.pop_back();
    h.group = group;
    h.group_pos = static_cast<std::uint32_t>(groups_[group].size());
    groups_[group].push_back(index);
  }
  touched_.clear();
}

}  // namespace reloc::relocator
