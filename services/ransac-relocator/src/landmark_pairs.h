#pragma once
// The global map's near landmark pairs, for building generation's indexes (triangle_index.cpp,
// triangle_hash.cpp; private to the relocator's sources).

#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "reloc/relocator/landmark_grid.h"

namespace reloc::relocator::internal {

struct Neighbour {
  std::uint32_t id;
  double x, y;
  double d;  // from the landmark whose neighbour it is
};

// Calls fn(i, later) for every landmark i of the grid, `later` being its partners j > i whose
// distance lies in [lo, hi], in ascending j; the landmarks i come cell by cell. The landmarks are
// bucketed in square cells of side >= hi (a partner lies in its landmark's cell or one of the 8
// around it) and read from a copy in that order: a map's landmarks lie in no spatial order, and
// a k-d tree's radius search per landmark and the reads of each partner where it lies cost most
// of a build on a map of millions.
template <class Fn>
void ForEachLandmarkWithLaterNeighbours(const LandmarkGrid& grid, double lo, double hi, Fn&& fn) {
  const std::vector<Eigen::Vector2d>& landmarks = grid.points();
  const Box2& box = grid.bounds();
  constexpr double kMaxCells = 1 << 24;
  double side = hi;
  while (std::ceil(box.Width() / side) * std::ceil(box.Height() / side) > kMaxCells) side *= 2.0;
  const int nx = std::max(1, static_cast<int>(std::ceil(box.Width() / side)));
  const int ny = std::max(1, static_cast<int>(std::ceil(box.Height() / side)));
  const auto cell_of = [&](const Eigen::Vector2d& p) {
    const int cx = std::min(nx - 1, static_cast<int>((p.x() - box.min_x_m) / side));
    const int cy = std::min(ny - 1, static_cast<int>((p.y() - box.min_y_m) / side));
    return static_cast<std::size_t>(cy) * nx + cx;
  };
  std::vector<std::uint32_t> start(static_cast<std::size_t>(nx) * ny + 1, 0);
  for (const auto& p : landmarks) {
    if (box.Contains(p)) ++start[cell_of(p) + 1];
  }
  for (std::size_t c = 1; c < start.size(); ++c) start[c] += start[c - 1];
  std::vector<Neighbour> sorted(start.back());
  {
    std::vector<std::uint32_t> next(start.begin(), start.end() - 1);
    for (std::size_t i = 0; i < landmarks.size(); ++i) {
      const auto& p = landmarks[i];
      if (box.Contains(p)) {
        sorted[next[cell_of(p)]++] = {static_cast<std::uint32_t>(i), p.x(), p.y(), 0.0};
      }
    }
  }
  std::vector<Neighbour> later;
  for (int cy = 0; cy < ny; ++cy) {
    for (int cx = 0; cx < nx; ++cx) {
      const std::size_t c = static_cast<std::size_t>(cy) * nx + cx;
      for (std::uint32_t a = start[c]; a < start[c + 1]; ++a) {
        const Neighbour& u = sorted[a];
        later.clear();
        for (int oy = std::max(0, cy - 1); oy <= std::min(ny - 1, cy + 1); ++oy) {
          for (int ox = std::max(0, cx - 1); ox <= std::min(nx - 1, cx + 1); ++ox) {
            const std::size_t o = static_cast<std::size_t>(oy) * nx + ox;
            for (std::uint32_t b = start[o]; b < start[o + 1]; ++b) {
              const Neighbour& v = sorted[b];
              if (v.id <= u.id) continue;
              const double d = (Eigen::Vector2d(v.x, v.y) - Eigen::Vector2d(u.x, u.y)).norm();
              if (d < lo || d > hi) continue;
              later.push_back({v.id, v.x, v.y, d});
            }
          }
        }
        std::sort(later.begin(), later.end(), [](const Neighbour& p, const Neighbour& q) {
          return p.id < q.id;
        });
        fn(u.id, later);
      }
    }
  }
}

}  // namespace reloc::relocator::internal
