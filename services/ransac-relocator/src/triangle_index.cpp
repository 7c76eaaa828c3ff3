#include "reloc/relocator/triangle_index.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include "landmark_pairs.h"

namespace reloc::relocator {
namespace {

Eigen::Vector2d Perp(const Eigen::Vector2d& v) { return Eigen::Vector2d(-v.y(), v.x()); }

using Pair = std::pair<float, std::pair<std::uint32_t, std::uint32_t>>;

// Every pair (i < j) of grid landmarks whose distance lies in [lo, hi].
std::vector<Pair> PairsInRange(const LandmarkGrid& grid, double lo, double hi) {
  std::vector<Pair> pairs;
  internal::ForEachLandmarkWithLaterNeighbours(
      grid, lo, hi, [&](std::uint32_t i, const std::vector<internal::Neighbour>& later) {
        for (const auto& j : later) pairs.push_back({static_cast<float>(j.d), {i, j.id}});
      });
  return pairs;
}

// Sorts pairs by (distance, first, second), a total order: by buckets of distance (counting
// sort), then each bucket by std::sort. The order std::sort of the whole gives, in a fraction of
// its time on tens of millions of pairs.
void SortPairs(std::vector<Pair>* pairs, double lo, double hi) {
  constexpr int kBuckets = 1 << 16;
  const double scale = kBuckets / std::max(hi - lo, 1e-9);
  const auto bucket_of = [&](float d) {
    return std::clamp(static_cast<int>((static_cast<double>(d) - lo) * scale), 0, kBuckets - 1);
  };
  std::vector<std::size_t> start(kBuckets + 1, 0);
  for (const Pair& pair : *pairs) ++start[bucket_of(pair.first) + 1];
  for (int b = 0; b < kBuckets; ++b) start[b + 1] += start[b];
  std::vector<Pair> out(pairs->size());
  {
    std::vector<std::size_t> next(start.begin(), start.end() - 1);
    for (const Pair& pair : *pairs) out[next[bucket_of(pair.first)]++] = pair;
  }
  std::vector<Pair>().swap(*pairs);
  for (int b = 0; b < kBuckets; ++b) std::sort(out.begin() + start[b], out.begin() + start[b + 1]);
  pairs->swap(out);
}

}  // namespace

TriangleIndex::TriangleIndex(const LandmarkGrid& grid,
                             double min_side_m,
                             double max_side_m,
                             double tolerance_m)
    : grid_(&grid), tolerance_(tolerance_m) {
  if (!(tolerance_m > 0.0)) throw std::invalid_argument("TriangleIndex: tolerance must be > 0");
  const double lo = std::max(0.0, min_side_m - tolerance_m);
  const double hi = max_side_m + tolerance_m;
  std::vector<Pair> pairs = PairsInRange(grid, lo, hi);
  SortPairs(&pairs, lo, hi);
  distance_.reserve(pairs.size());
  first_.reserve(pairs.size());
  second_.reserve(pairs.size());
  for (const auto& [d, ij] : pairs) {
    distance_.push_back(d);
    first_.push_back(ij.first);
    second_.push_back(ij.second);
  }
}

std::size_t TriangleIndex::Match(const std::array<Eigen::Vector2d, 3>& t,
                                 std::vector<TriangleMatch>* out) const {
  // The shortest side (u, v) picks the candidates; w is the third vertex, placed in the frame of
  // (u, v): w = u + alpha (v - u) + beta perp(v - u).
  const double sides[3] = {(t[1] - t[0]).norm(), (t[2] - t[1]).norm(), (t[0] - t[2]).norm()};
  const int shortest = static_cast<int>(std::min_element(sides, sides + 3) - sides);
  const int u = shortest, v = (shortest + 1) % 3, w = (shortest + 2) % 3;
  const Eigen::Vector2d uv = t[v] - t[u];
  const double d_uv2 = uv.squaredNorm();
  if (!(d_uv2 > 0.0)) return 0;
  const Eigen::Vector2d uw = t[w] - t[u];
  const double alpha = uw.dot(uv) / d_uv2;
  const double beta = uw.dot(Perp(uv)) / d_uv2;
  const double d_uv = std::sqrt(d_uv2);
  const double d_uw = uw.norm();
  const double d_vw = (t[w] - t[v]).norm();
  const double tol = tolerance_;
  // Where (u, v) puts w is off by the sides' errors, and by their rotation of the short side (u,
  // v) carried out to w: up to tol (1 + max(|uw|, |vw|) / |uv|) for sides within tol. Search that
  // far; the three distances decide.
  const double search = tol * (1.0 + std::max(d_uw, d_vw) / d_uv);
  const std::vector<Eigen::Vector2d>& landmarks = grid_->points();

  const auto begin =
      std::lower_bound(distance_.begin(), distance_.end(), static_cast<float>(d_uv - tol));
  const auto end =
      std::upper_bound(distance_.begin(), distance_.end(), static_cast<float>(d_uv + tol));
  std::size_t added = 0;
  for (auto it = begin; it != end; ++it) {
    const std::size_t k = static_cast<std::size_t>(it - distance_.begin());
    for (int flip = 0; flip < 2; ++flip) {
      const int lu = static_cast<int>(flip == 0 ? first_[k] : second_[k]);
      const int lv = static_cast<int>(flip == 0 ? second_[k] : first_[k]);
      const Eigen::Vector2d& pu = landmarks[lu];
      const Eigen::Vector2d& pv = landmarks[lv];
      const Eigen::Vector2d m_uv = pv - pu;
      const Eigen::Vector2d predicted = pu + alpha * m_uv + beta * Perp(m_uv);
      grid_->ForEachWithin(predicted.x(), predicted.y(), search, [&](int lw) {
        if (lw == lu || lw == lv) return;
        const Eigen::Vector2d& pw = landmarks[lw];
        if (std::abs((pw - pu).norm() - d_uw) > tol || std::abs((pw - pv).norm() - d_vw) > tol) {
          return;
        }
        TriangleMatch match;
        match.landmarks[u] = lu;
        match.landmarks[v] = lv;
        match.landmarks[w] = lw;
        out->push_back(match);
        ++added;
      });
    }
  }
  return added;
}

}  // namespace reloc::relocator
