#include "reloc/relocator/triangle_hash.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "landmark_pairs.h"

namespace reloc::relocator {
namespace {

double Cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return a.x() * b.y() - a.y() * b.x();
}

constexpr int kPermutations[6][3] = {
    {0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};

}  // namespace

std::size_t TriangleHash::CellNumber(int i1, int i2, int i3) {
  // Cells with a third index below i3, then those with i3 and a second below i2, then i1.
  const auto c3 = static_cast<std::size_t>(i3);
  const auto c2 = static_cast<std::size_t>(i2);
  return c3 * (c3 + 1) * (c3 + 2) / 6 + c2 * (c2 + 1) / 2 + static_cast<std::size_t>(i1);
}

int TriangleHash::Axis(double side) const {
  const int i = static_cast<int>(std::floor((side - lo_) / cell_));
  return std::clamp(i, 0, cells_per_axis_ - 1);
}

// Every map triangle with all sides in [lo, hi] and its vertices in the grid, once, as
// fn(i, j, k, sorted sides) with i < j < k.
template <class Fn>
void TriangleHash::ForEachTriangle(Fn&& fn) const {
  const double lo2 = lo_ * lo_, hi2 = hi_ * hi_;
  internal::ForEachLandmarkWithLaterNeighbours(
      *grid_, lo_, hi_, [&](std::uint32_t i, const std::vector<internal::Neighbour>& later) {
        for (std::size_t a = 0; a < later.size(); ++a) {
          const internal::Neighbour& j = later[a];
          for (std::size_t b = a + 1; b < later.size(); ++b) {
            const internal::Neighbour& k = later[b];
            const double dx = k.x - j.x, dy = k.y - j.y;
            const double d2 = dx * dx + dy * dy;
            if (d2 < lo2 || d2 > hi2) continue;
            std::array<double, 3> sides = {j.d, k.d, std::sqrt(d2)};
            if (sides[0] > sides[1]) std::swap(sides[0], sides[1]);
            if (sides[1] > sides[2]) std::swap(sides[1], sides[2]);
            if (sides[0] > sides[1]) std::swap(sides[0], sides[1]);
            fn(i, j.id, k.id, sides);
          }
        }
      });
}

TriangleHash::TriangleHash(const LandmarkGrid& grid,
                           double min_side_m,
                           double max_side_m,
                           double tolerance_m)
    : grid_(&grid), tolerance_(tolerance_m) {
  if (!(tolerance_m > 0.0)) throw std::invalid_argument("TriangleHash: tolerance must be > 0");
  lo_ = std::max(0.0, min_side_m - tolerance_m);
  hi_ = max_side_m + tolerance_m;
  cell_ = std::max(2.0 * tolerance_m, (hi_ - lo_) / kMaxCellsPerAxis);
  cells_per_axis_ = std::max(1, static_cast<int>(std::ceil((hi_ - lo_) / cell_)));
  const std::size_t cells = CellNumber(0, 0, cells_per_axis_);
  // Two passes over the triangles (count per cell, then file): no list of all of them besides
  // the index itself.
  offsets_.assign(cells + 1, 0);
  const auto cell_of = [this](const std::array<double, 3>& s) {
    return CellNumber(Axis(s[0]), Axis(s[1]), Axis(s[2]));
  };
  ForEachTriangle([&](std::uint32_t, std::uint32_t, std::uint32_t, const std::array<double, 3>& s) {
    ++offsets_[cell_of(s) + 1];
  });
  std::uint64_t total = 0;
  for (std::size_t c = 0; c < cells; ++c) {
    total += offsets_[c + 1];
    if (total > std::numeric_limits<std::uint32_t>::max()) {
      throw std::length_error("TriangleHash: more than 2^32 triangles");
    }
    offsets_[c + 1] = static_cast<std::uint32_t>(total);
  }
  triangles_.resize(offsets_[cells]);
  std::vector<std::uint32_t> next(offsets_.begin(), offsets_.end() - 1);
  ForEachTriangle(
      [&](std::uint32_t i, std::uint32_t j, std::uint32_t k, const std::array<double, 3>& s) {
        triangles_[next[cell_of(s)]++] = {i, j, k};
      });
  // Each cell in the order (i, j, k), whatever order the landmarks were visited in.
  for (std::size_t c = 0; c < cells; ++c) {
    std::sort(triangles_.begin() + offsets_[c], triangles_.begin() + offsets_[c + 1]);
  }
}

std::size_t TriangleHash::Match(const std::array<Eigen::Vector2d, 3>& t,
                                std::vector<TriangleMatch>* out) const {
  if (grid_ == nullptr) return 0;
  const double local[3] = {(t[1] - t[0]).norm(), (t[2] - t[1]).norm(), (t[0] - t[2]).norm()};
  std::array<double, 3> sorted = {local[0], local[1], local[2]};
  std::sort(sorted.begin(), sorted.end());
  const double orientation = Cross(t[1] - t[0], t[2] - t[0]);
  const double tol = tolerance_;
  // Sorting is 1-Lipschitz in the max norm: a congruent triangle's sorted sides are within tol
  // of these, so the cells of the box sorted +- tol hold every match.
  int first[3], last[3];
  for (int a = 0; a < 3; ++a) {
    if (sorted[a] + tol < lo_ || sorted[a] - tol > hi_) return 0;
    first[a] = Axis(sorted[a] - tol);
    last[a] = Axis(sorted[a] + tol);
  }
  const std::vector<Eigen::Vector2d>& p = grid_->points();
  std::size_t added = 0;
  for (int i3 = first[2]; i3 <= last[2]; ++i3) {
    for (int i2 = first[1]; i2 <= std::min(last[1], i3); ++i2) {
      for (int i1 = first[0]; i1 <= std::min(last[0], i2); ++i1) {
        const std::size_t c = CellNumber(i1, i2, i3);
        for (std::uint32_t k = offsets_[c]; k < offsets_[c + 1]; ++k) {
          const auto& v = triangles_[k];
          for (const auto& perm : kPermutations) {
            // Local vertex n is map vertex v[perm[n]].
            const Eigen::Vector2d& a = p[v[perm[0]]];
            const Eigen::Vector2d& b = p[v[perm[1]]];
            const Eigen::Vector2d& w = p[v[perm[2]]];
            if (std::abs((b - a).norm() - local[0]) > tol ||
                std::abs((w - b).norm() - local[1]) > tol ||
                std::abs((a - w).norm() - local[2]) > tol) {
              continue;
            }
            if ((Cross(b - a, w - a) > 0.0) != (orientation > 0.0)) continue;
            TriangleMatch match;
            match.landmarks = {static_cast<int>(v[perm[0]]),
                               static_cast<int>(v[perm[1]]),
                               static_cast<int>(v[perm[2]])};
            out->push_back(match);
            ++added;
          }
        }
      }
    }
  }
  return added;
}

}  // namespace reloc::relocator
