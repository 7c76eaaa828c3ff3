#include "reloc/relocator/triangle_index.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include "reloc/common/point_index.h"

namespace reloc::relocator {
namespace {

Eigen::Vector2d Perp(const Eigen::Vector2d& v) { return Eigen::Vector2d(-v.y(), v.x()); }

}  // namespace

TriangleIndex::TriangleIndex(const LandmarkGrid& grid,
                             double min_side_m,
                             double max_side_m,
                             double tolerance_m)
    : grid_(&grid), tolerance_(tolerance_m) {
  if (!(tolerance_m > 0.0)) throw std::invalid_argument("TriangleIndex: tolerance must be > 0");
  const std::vector<Eigen::Vector2d>& landmarks = grid.points();
  PointIndex2d tree(landmarks);
  const double lo = std::max(0.0, min_side_m - tolerance_m);
  const double hi = max_side_m + tolerance_m;
  std::vector<std::size_t> near;
  std::vector<std::pair<float, std::pair<std::uint32_t, std::uint32_t>>> pairs;
  for (std::size_t i = 0; i < landmarks.size(); ++i) {
    if (!grid.bounds().Contains(landmarks[i])) continue;  // not in the grid: never an inlier
    tree.RadiusSearch(landmarks[i], hi, &near);
    for (const std::size_t j : near) {
      if (j <= i || !grid.bounds().Contains(landmarks[j])) continue;
      const double d = (landmarks[j] - landmarks[i]).norm();
      if (d < lo || d > hi) continue;
      pairs.push_back(
          {static_cast<float>(d), {static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(j)}});
    }
  }
  std::sort(pairs.begin(), pairs.end());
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
