#pragma once
// Hypothesis generation's index over the global map, built once when the map arrives: every
// landmark pair whose distance could be a side of a local triangle (between min and max side,
// widened by the tolerance), sorted by distance. A local triangle (a, b, c) is matched by taking
// the map pairs whose distance agrees with its shortest side (the fewest candidates), placing
// the third vertex where the triangle's shape puts it (same orientation: a mirror image is no
// rigid transform), and asking the landmark grid for landmarks near there (as far as errors of
// the tolerance on the short side can move it); all three distances must agree within the
// tolerance. Cost per triangle: the pairs in one distance
// band (about 0.16 x 1570 x d for the paper's map and a d-metre side), each one grid lookup.

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <vector>

#include "reloc/relocator/landmark_grid.h"

namespace reloc::relocator {

struct TriangleMatch {
  std::array<int, 3> landmarks;  // the map landmarks of the triangle's vertices a, b, c
};

class TriangleIndex {
 public:
  TriangleIndex() = default;
  // `grid` must outlive the index.
  TriangleIndex(const LandmarkGrid& grid, double min_side_m, double max_side_m, double tolerance_m);

  // Appends the map triangles congruent to (a, b, c) within the tolerance, same orientation.
  // Returns the number appended.
  std::size_t Match(const std::array<Eigen::Vector2d, 3>& triangle,
                    std::vector<TriangleMatch>* out) const;

  std::size_t pair_count() const { return distance_.size(); }
  std::size_t memory_bytes() const {
    return distance_.size() * (sizeof(float) + 2 * sizeof(std::uint32_t));
  }

 private:
  const LandmarkGrid* grid_ = nullptr;
  double tolerance_ = 0.0;
  std::vector<float> distance_;  // ascending
  std::vector<std::uint32_t> first_, second_;
};

}  // namespace reloc::relocator
