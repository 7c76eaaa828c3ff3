#pragma once
// The global map's landmarks in a uniform grid, for the inlier test of incremental RANSAC: "is
// there a landmark within r of this point?" is asked once per scored pair, millions of times a
// second. Cells are r wide, so the r-disk around a point lies in the 3 x 3 cells around its cell;
// landmarks are stored cell by cell (CSR: one offsets array, contiguous float coordinates), and an
// occupancy bitset (one bit per cell, small enough for the L2 cache) skips the empty cells, which
// at the paper's density (0.125 landmarks per m^2, r = 0.3 m) are 99 % of them. A k-d tree
// (nanoflann, reloc::PointIndex2d) answers the same question; bench/relocator_bench measures both.

#include <Eigen/Core>
#include <algorithm>
#include <cstdint>
#include <vector>

#include "reloc/common/se2.h"

namespace reloc::relocator {

class LandmarkGrid {
 public:
  LandmarkGrid() = default;
  // `bounds`: the region the grid covers (the mapped area); landmarks outside it are dropped.
  LandmarkGrid(const std::vector<Eigen::Vector2d>& landmarks, const Box2& bounds, double radius_m);

  bool empty() const { return count_ == 0; }
  std::size_t size() const { return count_; }
  double radius() const { return radius_; }
  const Box2& bounds() const { return bounds_; }

  // True iff some landmark lies within radius() of (x, y).
  bool AnyWithin(double x, double y) const {
    int cx, cy;
    if (!CellOf(x, y, &cx, &cy)) return false;
    const float px = static_cast<float>(x - bounds_.min_x_m);
    const float py = static_cast<float>(y - bounds_.min_y_m);
    for (int j = cy - 1; j <= cy + 1; ++j) {
      if (j < 0 || j >= ny_) continue;
      for (int i = cx - 1; i <= cx + 1; ++i) {
        if (i < 0 || i >= nx_) continue;
        const std::uint32_t cell = static_cast<std::uint32_t>(j) * nx_ + i;
        if (!((occupied_[cell >> 6] >> (cell & 63)) & 1u)) continue;
        for (std::uint32_t k = start_[cell]; k < start_[cell + 1]; ++k) {
          const float dx = xy_[2 * k] - px;
          const float dy = xy_[2 * k + 1] - py;
          if (dx * dx + dy * dy <= radius2_) return true;
        }
      }
    }
    return false;
  }

  // The landmark nearest to (x, y) within `max_distance_m` (at most radius()): its index in the
  // constructor's vector, or -1.
  int Nearest(double x, double y, double max_distance_m) const;

  // Calls fn(index) for every landmark within `distance_m` of (x, y). Only the cells the
  // distance-disk touches are visited (at most 2 x 2 when distance_m < r / 2).
  template <typename Fn>
  void ForEachWithin(double x, double y, double distance_m, Fn&& fn) const {
    const double fx = (x - bounds_.min_x_m) * inverse_cell_;
    const double fy = (y - bounds_.min_y_m) * inverse_cell_;
    const double reach = distance_m * inverse_cell_;
    if (!(fx + reach >= 0.0 && fy + reach >= 0.0 && fx - reach < nx_ && fy - reach < ny_)) return;
    const int i0 = std::max(0, static_cast<int>(fx - reach));
    const int i1 = std::min(nx_ - 1, static_cast<int>(fx + reach));
    const int j0 = std::max(0, static_cast<int>(fy - reach));
    const int j1 = std::min(ny_ - 1, static_cast<int>(fy + reach));
    const double d2 = distance_m * distance_m;
    for (int j = j0; j <= j1; ++j) {
      for (int i = i0; i <= i1; ++i) {
        const std::uint32_t cell = static_cast<std::uint32_t>(j) * nx_ + i;
        if (!((occupied_[cell >> 6] >> (cell & 63)) & 1u)) continue;
        for (std::uint32_t k = start_[cell]; k < start_[cell + 1]; ++k) {
          const Eigen::Vector2d& p = points_[index_[k]];
          if ((p - Eigen::Vector2d(x, y)).squaredNorm() <= d2) fn(static_cast<int>(index_[k]));
        }
      }
    }
  }

  const std::vector<Eigen::Vector2d>& points() const { return points_; }
  std::size_t memory_bytes() const;

 private:
  bool CellOf(double x, double y, int* cx, int* cy) const {
    // A point more than one cell outside the bounds has no landmark within r.
    const double fx = (x - bounds_.min_x_m) * inverse_cell_;
    const double fy = (y - bounds_.min_y_m) * inverse_cell_;
    if (!(fx >= -1.0 && fy >= -1.0 && fx < nx_ + 1.0 && fy < ny_ + 1.0)) return false;
    *cx = static_cast<int>(fx + 1.0) - 1;  // floor for fx >= -1
    *cy = static_cast<int>(fy + 1.0) - 1;
    return true;
  }

  Box2 bounds_;
  double radius_ = 0.0;
  float radius2_ = 0.0f;
  double inverse_cell_ = 0.0;
  int nx_ = 0, ny_ = 0;
  std::size_t count_ = 0;
  std::vector<std::uint32_t> start_;     // nx * ny + 1 offsets into xy_ / index_
  std::vector<float> xy_;                // per stored landmark, relative to bounds' min corner
  std::vector<std::uint32_t> index_;     // per stored landmark: its index in points_
  std::vector<std::uint64_t> occupied_;  // one bit per cell
  std::vector<Eigen::Vector2d> points_;  // the constructor's landmarks
};

}  // namespace reloc::relocator
