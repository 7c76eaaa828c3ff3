#pragma once
// Hypothesis generation's index over the global map by triangle shape (geometric hashing),
// built once when the map arrives: every landmark triangle whose three sides lie between the
// min and max side (widened by the tolerance), filed under its sorted side lengths in cubic cells
// at least twice the tolerance wide. A local triangle (a, b, c) is matched by reading the cells
// (at most 8) that its sorted sides +- the tolerance overlap and keeping each triangle whose
// vertices, in some order, give all three distances within the tolerance with the local
// triangle's orientation (a mirror image is no rigid transform). It finds every match of
// TriangleIndex and those that index's search radius for the third vertex misses (a thin
// triangle's errors can carry the vertex further; with 2 cm of noise on 8 cm of tolerance about a
// fifth more matches, tests/unit/relocator_geometry_test.cpp). A lookup reads about the
// triangles of those cells instead of a distance band of the whole map: generation on the
// default scenario 0.06-0.08 ms per viewpoint against 0.55-0.62 ms (relocator_bench). What it
// costs instead: every triangle is held, 12 bytes each, and built in two passes (the paper's map:
// 910 000 triangles, 11.7 MB, 90 ms, against the pair index's 97 000 pairs, 1.1 MB, 24 ms); a
// map 100 times as large, 1.4 GB and about 20 s.

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <vector>

#include "reloc/relocator/landmark_grid.h"
#include "reloc/relocator/triangle_index.h"

namespace reloc::relocator {

class TriangleHash {
 public:
  // Cells per side-length axis at most (a tolerance finer than range / kMaxCellsPerAxis / 2 gets
  // wider cells: correct, with more candidates per cell).
  static constexpr int kMaxCellsPerAxis = 256;

  TriangleHash() = default;
  // `grid` must outlive the index.
  TriangleHash(const LandmarkGrid& grid, double min_side_m, double max_side_m, double tolerance_m);

  // Appends the map triangles congruent to (a, b, c) within the tolerance, same orientation;
  // returns the number appended.
  std::size_t Match(const std::array<Eigen::Vector2d, 3>& triangle,
                    std::vector<TriangleMatch>* out) const;

  std::size_t triangle_count() const { return triangles_.size(); }
  std::size_t memory_bytes() const {
    return triangles_.size() * sizeof(triangles_[0]) + offsets_.size() * sizeof(offsets_[0]);
  }

 private:
  // Cells (i1 <= i2 <= i3) of sorted side lengths, numbered in order.
  static std::size_t CellNumber(int i1, int i2, int i3);
  int Axis(double side) const;
  template <class Fn>
  void ForEachTriangle(Fn&& fn) const;

  const LandmarkGrid* grid_ = nullptr;
  double lo_ = 0.0, hi_ = 0.0, tolerance_ = 0.0, cell_ = 1.0;
  int cells_per_axis_ = 0;
  std::vector<std::uint32_t> offsets_;  // cell -> its first triangle; one past the last at the end
  std::vector<std::array<std::uint32_t, 3>> triangles_;
};

}  // namespace reloc::relocator
